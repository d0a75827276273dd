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
from .polygon import arc_lengths, arc_places, edge_vectors, nearest_vertices, next_vertices

__all__ = ["COARSE", "MAX_THINNESS", "FAT_FACE", "MAX_DIAGONALS", "RELAXED", "THIN_TIE", "spread_by_arc",
           "candidate_diagonals", "auto_diagonals", "DiagonalSearch"]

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


#: Shewchuk's bound for orient2d in floating point: when |det| exceeds this times
#: |left| + |right| (its two products), the sign of the computed det is the exact one.
_CCW_BOUND = (3.0 + 16.0 * 2.0 ** -53) * 2.0 ** -53
#: Below this |left| + |right| a product may have underflowed: the bound does not hold.
_TINY = 1e-290


def _orientation(ax, ay, bx, by, px, py) -> tuple[np.ndarray, np.ndarray]:
    """Sign of (a - p) x (b - p), and whether floating point certifies it (then it is
    the exact sign; an uncertified one is decided exactly by GEOS)."""
    left = (ax - px) * (by - py)
    right = (ay - py) * (bx - px)
    det = left - right
    size = np.abs(left) + np.abs(right)
    return np.sign(det), (np.abs(det) > _CCW_BOUND * size) & (size > _TINY)


def _meeting(P: np.ndarray, i: np.ndarray, j: np.ndarray, e: np.ndarray, exact):
    """Which chords P_i P_j meet edge e of P (closed segments: touching counts), exactly,
    for the pairs whose e is not one of the four edges at the chord's ends.

    Orientation signs that floating point certifies (:func:`_orientation`) decide
    most pairs in numpy: the edge's ends strictly on one side of the chord's line,
    or the chord's on one side of the edge's, apart; all four certified and opposite
    in both, crossing. The rest (touching, collinear, nearly so) go to
    ``exact(rows)``, GEOS's predicate, so every answer is GEOS's. Returns the rows
    looked at (the pairs that are not end edges and not apart on the first test)
    and their answers."""
    n = len(P)
    X, Y = P[:, 0], P[:, 1]
    f = np.where(e + 1 < n, e + 1, 0)
    px, py, qx, qy = X[i], Y[i], X[j], Y[j]
    rx, ry, sx, sy = X[e], Y[e], X[f], Y[f]
    o1, s1 = _orientation(px, py, qx, qy, rx, ry)
    o2, s2 = _orientation(px, py, qx, qy, sx, sy)
    rows = np.flatnonzero(~(s1 & s2 & (o1 == o2)))
    ends = (e[rows] == i[rows]) | (f[rows] == i[rows]) | (e[rows] == j[rows]) | (f[rows] == j[rows])
    rows = rows[~ends]
    px, py, qx, qy, rx, ry, sx, sy = (v[rows] for v in (px, py, qx, qy, rx, ry, sx, sy))
    o3, s3 = _orientation(rx, ry, sx, sy, px, py)
    o4, s4 = _orientation(rx, ry, sx, sy, qx, qy)
    s1, s2, o1, o2 = s1[rows], s2[rows], o1[rows], o2[rows]
    apart = s3 & s4 & (o3 == o4)
    meet = s1 & s2 & s3 & s4 & (o1 != o2) & (o3 != o4)
    open_ = np.flatnonzero(~apart & ~meet)
    if open_.size:
        meet[open_] = exact(rows[open_])
    return rows, meet


class _Polygon:
    """One polygon's edges in GEOS's STRtree (shapely), built once, and the
    insideness of the chords asked so far (by their sorted vertex pair)."""

    def __init__(self, P: np.ndarray):
        self.P = P
        self.tree = None
        self.known: dict[int, bool] = {}

    def inside(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """(k,) bool: :meth:`_inside` of the chords (i, j), each computed once."""
        n = len(self.P)
        key = np.minimum(i, j) * n + np.maximum(i, j)
        out = np.fromiter((self.known.get(k, False) for k in key.tolist()), dtype=bool, count=len(key))
        new = np.fromiter((k not in self.known for k in key.tolist()), dtype=bool, count=len(key))
        if new.any():
            rows = np.flatnonzero(new)
            got = self._inside(i[rows], j[rows])  # a chord asked twice in one call is tested twice
            self.known.update(zip(key[rows].tolist(), got.tolist()))
            out[new] = np.fromiter((self.known[k] for k in key[new].tolist()), dtype=bool, count=int(new.sum()))
        return out

    def _inside(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """(k,) bool: segment P_i P_j meets no edge of P but the four at its ends, and
        its midpoint is inside P (non-zero winding). Edges a segment may meet come from
        GEOS's STRtree (shapely), so the cost is O((k + n) log n) plus the answers; the
        meeting test is exact (:func:`_meeting`)."""
        import shapely  # GEOS, as morphcore.intersections uses it

        P = self.P
        if self.tree is None:
            self.edges = shapely.linestrings(np.stack([P, next_vertices(P)], axis=1))
            self.tree = shapely.STRtree(self.edges)
        chords = shapely.linestrings(np.stack([P[i], P[j]], axis=1))
        c, e = self.tree.query(chords)  # boxes that meet: every chord-edge pair that may
        def exact(r):  # with the chords prepared, as the query's predicate has them (the same answers
            shapely.prepare(chords)  # on degenerate edges too)
            with np.errstate(all="ignore"):  # GEOS's own floating point flags (subnormal coordinates)
                return shapely.intersects(chords[c[r]], self.edges[e[r]])

        rows, hit = _meeting(P, i[c], j[c], e, exact)
        ok = np.ones(len(i), dtype=bool)
        ok[c[rows[hit]]] = False
        ok[ok] = _winding(P, 0.5 * (P[i[ok]] + P[j[ok]])) != 0  # only for the chords that cross nothing
        return ok


def _winding(P: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Winding numbers of polygon P around points q (k, 2): the signed crossings of
    each point's rightward ray by the edges (upward edges with the point on their
    left count +1, downward ones with it on their right -1)."""
    A, B = P[None], next_vertices(P)[None]
    qx, qy = q[:, :1], q[:, 1:]
    side = (B[..., 0] - A[..., 0]) * (qy - A[..., 1]) - (qx - A[..., 0]) * (B[..., 1] - A[..., 1])
    up = (A[..., 1] <= qy) & (B[..., 1] > qy) & (side > 0)
    down = (A[..., 1] > qy) & (B[..., 1] <= qy) & (side < 0)
    return up.sum(axis=1) - down.sum(axis=1)


def _arc_points(P: np.ndarray, edge: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Points at fraction ``t`` along edges ``edge`` of P, their arc length from vertex 0,
    and P's perimeter."""
    s, e = arc_lengths(P)
    return P[edge] + t[:, None] * edge_vectors(P)[edge], s[edge] + t * e[edge], float(e.sum())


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
    edge, t = arc_places(P0, P1, np.arange(k) / k)
    return nearest_vertices(edge, t, len(P0)), _arc_points(P0, edge, t), _arc_points(P1, edge, t)


def spread_by_arc(P0: np.ndarray, P1: np.ndarray, k: int) -> np.ndarray:
    """At most ``k`` vertex indices evenly spread along both curves: the vertices
    nearest to k evenly spaced values of the mean normalised arc length of the two
    polygons (adaptive sampling puts many vertices on curves and none on straight
    runs, so evenly spread *indices* would crowd the curved parts); the candidate
    ends of :func:`candidate_diagonals` (:func:`_spread`'s), sorted."""
    n = len(P0)
    if n <= k:
        return np.arange(n)
    return distinct(nearest_vertices(*arc_places(P0, P1, np.arange(k) / k), n))


def _ranked(P0: np.ndarray, P1: np.ndarray, coarse: int, max_thinness: float):
    """The candidates before the insideness test: vertex pairs (i, j) at most
    ``max_thinness`` thin, in the order :func:`candidate_diagonals` takes them (one per
    vertex pair, the first), with their thinness."""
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
        return i, j, np.empty(0)
    thin = np.maximum(_thinness(*ends[0], a, b), _thinness(*ends[1], a, b))
    ok = thin <= max_thinness
    a, b, i, j, thin = a[ok], b[ok], i[ok], j[ok], thin[ok]
    tie = np.floor(np.log(np.maximum(thin, 1e-300)) / np.log1p(THIN_TIE))
    order = np.lexsort((b, a, tie))
    i, j, thin = i[order], j[order], thin[order]
    # Two positions near one vertex: the first. (Whether a chord is inside depends on
    # its vertex pair only, so keeping the first before the test is keeping it after.)
    key = i * n + j
    by = np.argsort(key, kind="stable")
    first = np.ones(len(key), dtype=bool)
    first[by[1:]] = key[by[1:]] != key[by[:-1]]
    return i[first], j[first], thin[first]


class DiagonalSearch:
    """The automatic diagonals of one pair at several start shifts of the target
    and both choices (the defaults and :data:`RELAXED`), as the crossing-free mode
    tries them: each polygon's STRtree is built once and each chord's insideness
    is tested once (a chord of the target rolled by ``shift`` is the same chord of
    the target at indices moved by ``shift``); :meth:`choose` gives what
    :func:`auto_diagonals` gives for ``P0`` and ``np.roll(P1, -shift, axis=0)``."""

    def __init__(self, P0, P1):
        self.P0 = np.asarray(P0, dtype=np.float64)
        self.P1 = np.asarray(P1, dtype=np.float64)
        self._polys = (_Polygon(self.P0), _Polygon(self.P1))
        self._setups: dict = {}
        self._pairs: dict = {}  # shift -> network_pair of P0 and the rolled target

    def setup(self, shift: int, diagonals):
        """The :func:`morphcore.network.prepare_network` of the diagonals :meth:`choose`
        chose at ``shift`` (the network morph's setup: not computed twice), else None."""
        return self._setups.get((shift, tuple(map(tuple, diagonals))))

    def inside(self, i: np.ndarray, j: np.ndarray, shift: int = 0) -> np.ndarray:
        """(k,) bool: chords (i, j) inside P0 and inside the target rolled by ``shift``."""
        n = len(self.P0)
        ok = self._polys[0].inside(i, j)
        ok[ok] = self._polys[1].inside((i[ok] + shift) % n, (j[ok] + shift) % n)
        return ok

    def candidates(self, shift: int = 0, coarse: int = COARSE, max_thinness: float = MAX_THINNESS):
        """:func:`candidate_diagonals` at ``shift``, lazily: (i, j, thinness) in
        order, insideness tested in growing blocks as they are asked for."""
        P1 = np.roll(self.P1, -shift, axis=0) if shift else self.P1
        i, j, thin = _ranked(self.P0, P1, coarse, max_thinness)
        lo, step = 0, _BLOCK
        while lo < len(i):
            hi = min(lo + step, len(i))
            ok = np.flatnonzero(self.inside(i[lo:hi], j[lo:hi], shift)) + lo
            yield from zip(i[ok].tolist(), j[ok].tolist(), thin[ok].tolist())
            lo, step = hi, 2 * step

    def choose(self, shift: int = 0, *, coarse: int = COARSE, max_diagonals: int = MAX_DIAGONALS,
               max_thinness: float = MAX_THINNESS, fat_face: float = FAT_FACE) -> list[tuple[int, int]]:
        """:func:`auto_diagonals` of P0 and the target rolled by ``shift``."""
        from .network import network_pair, prepare_network

        P0 = self.P0
        P1 = np.roll(self.P1, -shift, axis=0) if shift else self.P1
        n = len(P0)
        chosen: list[tuple[int, int]] = []
        setup = None  # prepare_network of chosen: kept for the network morph (search.setup)
        faces = [list(range(n))]  # the faces of chosen, as build_network makes them
        for i, j, _ in self.candidates(shift, coarse, max_thinness):
            if len(chosen) >= max_diagonals:
                break
            if any(_interleaved((i, j), d) or {i, j} == set(d) for d in chosen):
                continue
            # The new diagonal splits one face of chosen in two, as build_network splits
            # it; every other face was fat when chosen was taken.
            f = next((f for f, cyc in enumerate(faces) if i in cyc and j in cyc), None)
            if f is None:  # pragma: no cover - impossible for non-crossing chords
                continue
            cyc = faces[f]
            pi, pj = sorted((cyc.index(i), cyc.index(j)))
            split = (cyc[pi:pj + 1], cyc[pj:] + cyc[:pi + 1])
            if any(min(_quotient(P0[g]), _quotient(P1[g])) < fat_face for g in split):
                continue
            trial = chosen + [(i, j)]
            try:
                if shift not in self._pairs:  # the polygons' own checks: once per shift, not per trial
                    self._pairs[shift] = network_pair(P0, P1)
                setup = prepare_network(P0, P1, trial, pair=self._pairs[shift])
            except RegmorphError:
                continue
            chosen = trial
            faces[f] = split[0]
            faces.append(split[1])
        if chosen:
            self._setups[(shift, tuple(chosen))] = setup
        return chosen


#: Candidates tested for insideness in the first block (then twice as many each time):
#: the greedy choice stops at MAX_DIAGONALS, so the end of a long list is rarely tested.
_BLOCK = 256


def candidate_diagonals(P0, P1, coarse: int = COARSE, max_thinness: float = MAX_THINNESS
                        ) -> list[tuple[int, int, float]]:
    """Diagonals (i, j, thinness) inside both polygons, thinnest first.

    ``thinness`` is the larger of the two polygons' (length / shorter arc),
    measured at the candidates' arc-length positions; ties (:data:`THIN_TIE`) in
    order along the curve. The ends i, j are the vertices nearest to those
    positions (:func:`spread_by_arc`).
    """
    return list(DiagonalSearch(P0, P1).candidates(0, coarse, max_thinness))


def _quotient(P: np.ndarray) -> float:
    Q = next_vertices(P)
    x, y = P[:, 0], P[:, 1]
    area = 0.5 * abs(float(np.dot(x, Q[:, 1]) - np.dot(y, Q[:, 0])))
    per = float(np.hypot(*(Q - P).T).sum())
    return 4 * np.pi * area / max(per * per, 1e-300)


def _interleaved(d1, d2) -> bool:
    (a, b), (c, d) = sorted(d1), sorted(d2)
    return (a < c < b) != (a < d < b) and len({a, b, c, d}) == 4


def auto_diagonals(P0, P1, *, coarse: int = COARSE, max_diagonals: int = MAX_DIAGONALS,
                   max_thinness: float = MAX_THINNESS, fat_face: float = FAT_FACE) -> list[tuple[int, int]]:
    """Diagonals for :func:`morphcore.network.morph_network` that hold the
    thin parts of both polygons open (module docstring); may be empty.

    ``max_thinness`` and ``fat_face`` relax the choice (the crossing-free mode
    tries :data:`RELAXED` after the defaults, through one :class:`DiagonalSearch`).

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    >>> bone = np.c_[3 * np.cos(t), np.sin(t) * (0.2 + np.cos(t) ** 2)]  # a neck in the middle
    >>> [tuple(sorted(d)) for d in auto_diagonals(bone, bone)][:1]
    [(16, 48)]
    """
    return DiagonalSearch(P0, P1).choose(0, coarse=coarse, max_diagonals=max_diagonals,
                                         max_thinness=max_thinness, fat_face=fat_face)
