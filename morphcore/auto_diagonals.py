"""Automatic diagonals for the network morph (section 8.1): keep thin parts from collapsing.

The paper's networks let a user join corresponding vertices by diagonals; the
morph then interpolates each diagonal's length like an edge's, so the part it
spans keeps its width (Figure 11, the snake). Here the diagonals are chosen
automatically, on a coarse polygon:

1. Candidate endpoints are ``COARSE`` vertices spread evenly along both
   curves (:func:`spread_by_arc`: index i is the same place on both, and
   adaptive sampling puts many vertices on curves and few on straight runs,
   so evenly spread *indices* would leave a straight shaft without any).
2. A candidate diagonal (i, j) must lie inside *both* polygons: it crosses no
   edge and its midpoint is inside (non-zero winding).
3. Its *thinness* in a polygon is its length over the shorter of the two
   boundary arcs it cuts off; a diagonal is worth adding where that is small
   in both polygons (the shaft of an arrow, the stem of a glyph): a neck that
   the plain morph, which only controls edges, may squeeze. It is measured
   between the points of the curves at the candidate's two arc-length
   positions (not at the vertices nearest to them), so that it is a function
   of the curves: a denser sampling of the same curves gives the same values
   up to the sampling tolerance.
4. Candidates are taken thinnest first, greedily, while they do not cross the
   ones already taken, and every face they make stays *fat* (isoperimetric
   quotient 4 pi A / P^2 at least :data:`FAT_FACE`) in both polygons and has
   matching turning numbers (checked by :func:`morphcore.network.prepare_network`).
   Thinness within :data:`THIN_TIE` counts as equal, and equals are taken in
   order along the curve (by their arc-length positions, not vertex indices):
   a part of even width has many equally thin necks, and which of them is
   taken must not depend on how densely the curves are sampled.

A greedy pass over the candidates sorted by thinness replaces the dynamic
programme over all compatible diagonal sets: the sets wanted are small
(at most :data:`MAX_DIAGONALS`), and the greedy choice of the thinnest necks
first is what protects the parts that collapse.
"""

from __future__ import annotations

import numpy as np

from .distinct import distinct
from .errors import RegmorphError
from .polygon import mean_arc_fractions

__all__ = ["COARSE", "MAX_THINNESS", "FAT_FACE", "MAX_DIAGONALS", "RELAXED", "THIN_TIE", "spread_by_arc",
           "candidate_diagonals", "auto_diagonals"]

#: Candidate endpoints per polygon (spread along the curves: 48 left the spiral of
#: Simple Icons dreamstime -> marvelapp with 22 crossing frames of 30, 96 with 2).
COARSE = 96
#: A diagonal is a candidate when its length is at most this fraction of the
#: shorter boundary arc it cuts off, in both polygons.
MAX_THINNESS = 0.5
#: Smallest isoperimetric quotient 4 pi A / P^2 of a face (1 for a disc, ~0.6
#: for a 3:1 rectangle, ~0.2 for a 20:1 one).
FAT_FACE = 0.15
#: Most diagonals chosen.
MAX_DIAGONALS = 8
#: The second, relaxed choice: (max_thinness, fat_face). Between shapes of
#: different designs few necks are thin in both; longer diagonals and thinner
#: faces then still hold the shape together.
RELAXED = (1.0, 0.08)
#: Thinness values in one bin of this relative width (a log scale) are ties, taken in
#: order along the curve. The snake's body (samples/snake-a.svg, even width) has necks
#: whose thinness differs by 1-5 %: default sampling and --samples 4000 ranked them in
#: another order and took different diagonals.
THIN_TIE = 0.05


def _inside(P: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """(k,) bool: segment P_i P_j meets no edge of P but the four at its ends, and
    its midpoint is inside P (non-zero winding). Edges a segment may meet come from
    GEOS's STRtree (shapely), so the cost is O((k + n) log n) plus the answers."""
    import shapely  # GEOS, as morphcore.intersections uses it

    n = len(P)
    edges = shapely.linestrings(np.stack([P, np.roll(P, -1, axis=0)], axis=1))
    chords = shapely.linestrings(np.stack([P[i], P[j]], axis=1))
    c, e = shapely.STRtree(edges).query(chords, predicate="intersects")
    ends = (e == i[c]) | (e == (i[c] - 1) % n) | (e == j[c]) | (e == (j[c] - 1) % n)
    ok = np.ones(len(i), dtype=bool)
    ok[c[~ends]] = False
    ok[ok] = _winding(P, 0.5 * (P[i[ok]] + P[j[ok]])) != 0  # only for the chords that cross nothing
    return ok


def _winding(P: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Winding numbers of polygon P around points q (k, 2): the signed crossings of
    each point's rightward ray by the edges (upward edges with the point on their
    left count +1, downward ones with it on their right -1)."""
    A, B = P[None], np.roll(P, -1, axis=0)[None]
    qx, qy = q[:, :1], q[:, 1:]
    side = (B[..., 0] - A[..., 0]) * (qy - A[..., 1]) - (qx - A[..., 0]) * (B[..., 1] - A[..., 1])
    up = (A[..., 1] <= qy) & (B[..., 1] > qy) & (side > 0)
    down = (A[..., 1] > qy) & (B[..., 1] <= qy) & (side < 0)
    return up.sum(axis=1) - down.sum(axis=1)


def _arc_points(P: np.ndarray, edge: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points at fraction ``t`` along edges ``edge`` of P, and their arc length from vertex 0."""
    E = np.roll(P, -1, axis=0) - P
    e = np.hypot(*E.T)
    s = np.cumsum(e) - e
    return P[edge] + t[:, None] * E[edge], s[edge] + t * e[edge], float(e.sum())


def _thinness(Q: np.ndarray, arc: np.ndarray, length: float, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Length over the shorter boundary arc between the points ``Q[a]`` and ``Q[b]`` at arc lengths ``arc``."""
    cut = np.abs(arc[b] - arc[a])
    short = np.minimum(cut, length - cut)
    return np.hypot(*(Q[b] - Q[a]).T) / np.maximum(short, 1e-300)


def _spread(P0: np.ndarray, P1: np.ndarray, k: int):
    """For k evenly spaced values of the mean normalised arc length: the nearest vertex
    (:func:`spread_by_arc`'s choice) and, on each polygon, the point at that value
    exactly (the same fraction of the same edge on both: corresponding points) with
    its arc length from vertex 0. Returns ``(idx, (Q0, arc0, L0), (Q1, arc1, L1))``."""
    n = len(P0)
    s = mean_arc_fractions(P0, P1)
    want = np.arange(k) / k
    edge = np.clip(np.searchsorted(s, want, side="right") - 1, 0, n - 1)
    nxt = np.where(edge + 1 < n, s[np.minimum(edge + 1, n - 1)], 1.0)
    t = np.clip((want - s[edge]) / np.maximum(nxt - s[edge], 1e-300), 0.0, 1.0)
    right = np.where(edge + 1 < n, edge + 1, 0)
    idx = np.where(t <= 0.5, edge, right)
    return idx, _arc_points(P0, edge, t), _arc_points(P1, edge, t)


def spread_by_arc(P0: np.ndarray, P1: np.ndarray, k: int) -> np.ndarray:
    """At most ``k`` vertex indices evenly spread along both curves: the vertices
    nearest to k evenly spaced values of the mean normalised arc length of the two
    polygons (adaptive sampling puts many vertices on curves and none on straight
    runs, so evenly spread *indices* would crowd the curved parts)."""
    n = len(P0)
    if n <= k:
        return np.arange(n)
    s = mean_arc_fractions(P0, P1)
    want = np.arange(k) / k
    right = np.clip(np.searchsorted(s, want), 1, n - 1)
    nearer = np.where(want - s[right - 1] <= s[right] - want, right - 1, right)
    return distinct(nearer)


def candidate_diagonals(P0, P1, coarse: int = COARSE, max_thinness: float = MAX_THINNESS
                        ) -> list[tuple[int, int, float]]:
    """Diagonals (i, j, thinness) inside both polygons, thinnest first.

    ``thinness`` is the larger of the two polygons' (length / shorter arc),
    measured at the candidates' arc-length positions; ties (:data:`THIN_TIE`) in
    order along the curve. The ends i, j are the vertices nearest to those
    positions (:func:`spread_by_arc`).
    """
    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    n = len(P0)
    m = min(coarse, n)
    if n <= coarse:  # every vertex is a candidate end, at its own place
        idx = np.arange(n)
        ends = [_arc_points(P, idx, np.zeros(n)) for P in (P0, P1)]
    else:
        idx, *ends = _spread(P0, P1, m)
    a, b = np.triu_indices(m, 1)
    i, j = idx[a], idx[b]
    keep = ((j - i) % n > 1) & ((i - j) % n > 1)
    a, b, i, j = a[keep], b[keep], i[keep], j[keep]
    if i.size == 0:
        return []
    thin = np.maximum(_thinness(*ends[0], a, b), _thinness(*ends[1], a, b))
    ok = thin <= max_thinness
    a, b, i, j, thin = a[ok], b[ok], i[ok], j[ok], thin[ok]
    ok = _inside(P0, i, j)
    ok[ok] = _inside(P1, i[ok], j[ok])
    a, b, i, j, thin = a[ok], b[ok], i[ok], j[ok], thin[ok]
    tie = np.floor(np.log(np.maximum(thin, 1e-300)) / np.log1p(THIN_TIE))
    out, seen = [], set()
    for k in np.lexsort((b, a, tie)):
        if (i[k], j[k]) not in seen:  # two positions near one vertex: the first
            seen.add((i[k], j[k]))
            out.append((int(i[k]), int(j[k]), float(thin[k])))
    return out


def _quotient(P: np.ndarray) -> float:
    x, y = P[:, 0], P[:, 1]
    area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))
    per = float(np.hypot(*(np.roll(P, -1, axis=0) - P).T).sum())
    return 4 * np.pi * area / max(per * per, 1e-300)


def _interleaved(d1, d2) -> bool:
    (a, b), (c, d) = sorted(d1), sorted(d2)
    return (a < c < b) != (a < d < b) and len({a, b, c, d}) == 4


def auto_diagonals(P0, P1, *, coarse: int = COARSE, max_diagonals: int = MAX_DIAGONALS,
                   max_thinness: float = MAX_THINNESS, fat_face: float = FAT_FACE) -> list[tuple[int, int]]:
    """Diagonals for :func:`morphcore.network.morph_network` that hold the
    thin parts of both polygons open (module docstring); may be empty.

    ``max_thinness`` and ``fat_face`` relax the choice (the crossing-free mode
    tries :data:`RELAXED` after the defaults).

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    >>> bone = np.c_[3 * np.cos(t), np.sin(t) * (0.2 + np.cos(t) ** 2)]  # a neck in the middle
    >>> [tuple(sorted(d)) for d in auto_diagonals(bone, bone)][:1]
    [(16, 48)]
    """
    from .network import build_network, prepare_network

    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    chosen: list[tuple[int, int]] = []
    for i, j, _ in candidate_diagonals(P0, P1, coarse, max_thinness):
        if len(chosen) >= max_diagonals:
            break
        if any(_interleaved((i, j), d) or {i, j} == set(d) for d in chosen):
            continue
        trial = chosen + [(i, j)]
        try:
            net = build_network(len(P0), trial)
        except RegmorphError:
            continue
        if any(min(_quotient(P0[f]), _quotient(P1[f])) < fat_face for f in net.faces):
            continue
        try:
            prepare_network(P0, P1, trial)
        except RegmorphError:
            continue
        chosen = trial
    return chosen
