"""Nesting of the parts of a compound shape: which part lies inside which, and
whether a frame keeps it.

A compound shape is a forest of closed polygons: every part has a ``parent``
(the smallest part containing it, or -1 for an outer part). A frame keeps the
nesting when

- no part crosses its parent, and one of its vertices lies inside the parent;
- no two parts with the same parent (two holes of one contour) cross, and
  neither lies inside the other.

Everything here is ``O(N log N)`` in the number of segments (or parts) plus the
number of boxes that really overlap: candidate pairs come from
:func:`box_pairs`, a sort-and-sweep over boxes cut into vertical slabs, so that
a thousand tiny squares cost a few thousand box tests, not half a million
point-in-polygon tests. Only the candidates get exact tests (orientation signs
for segments, even-odd ray casting for points).

Examples
--------
>>> import numpy as np
>>> outer = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
>>> hole = np.array([[3, 3], [3, 7], [7, 7], [7, 3]], float)
>>> containment([outer, hole]).parents.tolist()
[-1, 0]
>>> nesting_faults([outer, hole], [-1, 0])
[]
>>> nesting_faults([outer, hole + 5], [-1, 0])
[(1, 0, 'crosses its parent')]
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from .polygon import next_vertices

__all__ = ["Containment", "box_pairs", "containment", "points_in_polygon", "grid_in_polygon", "segments_cross",
           "nesting_faults", "fault_frames", "frame_faults", "nesting_ok_frames", "part_fits", "scaled_fit", "scaled_fits", "free_point",
           "edge_distances", "clear_point"]

#: Orientations (cross products) below this fraction of the squared size of
#: the segments' box count as zero, so that touching counts as crossing.
_ORIENT_TOL = 1e-12
#: Up to this many segment pairs, every pair's boxes are compared at once (one
#: vectorised test, fastest for the few hundred edges of an icon's parts);
#: beyond it, the candidates come from the sort-and-sweep :func:`box_pairs`.
#: Both give the same pairs, so the same answers.
BRUTE_PAIRS = 60_000


def box_pairs(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, int]:
    """Index pairs ``(i, j)``, ``i < j``, of boxes that overlap (closed boxes).

    Parameters
    ----------
    lo, hi : (m, 2) arrays
        Lower-left and upper-right corners.

    Returns
    -------
    pairs : (p, 2) int array
    tests : int
        Candidate pairs looked at (the work done beyond sorting).

    The plane is cut into about ``sqrt(m)`` vertical slabs; each box is entered
    in the slabs it spans and, within a slab, boxes are swept by their lower y
    (one ``searchsorted``). A pair is reported only in the slab holding the left
    edge of its overlap, so never twice.

    Examples
    --------
    >>> lo = np.array([[0, 0], [1, 1], [5, 5]], float)
    >>> box_pairs(lo, lo + 2)[0].tolist()
    [[0, 1]]
    """
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    m = len(lo)
    if m < 2:
        return np.empty((0, 2), dtype=np.int64), 0
    x0, y0 = lo.min(axis=0)
    x1, y1 = hi.max(axis=0)
    slabs = max(1, int(np.sqrt(m)))
    width = (x1 - x0) / slabs or 1.0
    s_lo = np.clip(((lo[:, 0] - x0) / width).astype(np.int64), 0, slabs - 1)
    s_hi = np.clip(((hi[:, 0] - x0) / width).astype(np.int64), 0, slabs - 1)
    span = s_hi - s_lo + 1
    box = np.repeat(np.arange(m), span)
    start = np.repeat(np.cumsum(span) - span, span)
    slab = s_lo[box] + (np.arange(len(box)) - start)
    # One sorted key per entry: slab first, then the lower y (the y range fits in a slab's stride).
    stride = 2.0 * (y1 - y0) + 1.0
    key_lo = slab * stride + (lo[box, 1] - y0)
    key_hi = slab * stride + (hi[box, 1] - y0)
    order = np.argsort(key_lo, kind="stable")
    box, slab, key_lo, key_hi = box[order], slab[order], key_lo[order], key_hi[order]
    end = np.searchsorted(key_lo, key_hi, side="right")
    count = end - np.arange(len(box)) - 1
    tests = int(count.sum())
    a = np.repeat(np.arange(len(box)), count)
    b = a + 1 + (np.arange(len(a)) - np.repeat(np.cumsum(count) - count, count))
    i, j = box[a], box[b]
    keep = (lo[i, 0] <= hi[j, 0]) & (lo[j, 0] <= hi[i, 0]) & (i != j)
    # Report each pair in the slab of the left edge of the overlap only.
    left = np.maximum(lo[i, 0], lo[j, 0])
    keep &= np.clip(((left - x0) / width).astype(np.int64), 0, slabs - 1) == slab[a]
    i, j = i[keep], j[keep]
    pairs = np.stack([np.minimum(i, j), np.maximum(i, j)], axis=1)
    return pairs, tests


def points_in_polygon(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd test of every point against one closed polygon (n, 2): (m,) bool; or, with
    polygons (T, n, 2), of point f (T, 2) against polygon f, every f at once: (T,) bool."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    x, y = points[:, 0:1], points[:, 1:2]
    ax, ay = poly[..., 0], poly[..., 1]
    nxt = next_vertices(poly)
    bx, by = nxt[..., 0], nxt[..., 1]
    straddle = (ay > y) != (by > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xint = ax + (y - ay) * (bx - ax) / (by - ay)
    return np.count_nonzero(straddle & (x < xint), axis=1) % 2 == 1


def grid_in_polygon(xs: np.ndarray, ys: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """(len(ys), len(xs)) bool: :func:`points_in_polygon` of the grid ``(xs[j], ys[i])``.

    The same crossings, found once per row: an edge's crossing of a row is
    computed once (not once per point), and each point counts the few
    crossings of its row to its right: ``O(rows n + crossings columns)``
    instead of ``O(points n)``.

    >>> sq = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    >>> grid_in_polygon(np.array([-1.0, 1, 3, 5]), np.array([2.0, 6]), sq).astype(int).tolist()
    [[0, 1, 1, 0], [0, 0, 0, 0]]
    """
    xs = np.asarray(xs, dtype=np.float64)
    ys = np.asarray(ys, dtype=np.float64)
    ax, ay = poly[:, 0], poly[:, 1]
    nxt = next_vertices(poly)
    bx, by = nxt[:, 0], nxt[:, 1]
    row, k = np.nonzero((ay > ys[:, None]) != (by > ys[:, None]))  # edges straddling each row
    y = ys[row]
    xint = ax[k] + (y - ay[k]) * (bx[k] - ax[k]) / (by[k] - ay[k])
    right = xs[None, :] < xint[:, None]  # (crossing, column): the crossing is right of the point
    cells = (row[:, None] * len(xs) + np.arange(len(xs))).reshape(-1)
    count = np.bincount(cells, weights=right.reshape(-1), minlength=len(ys) * len(xs))
    return (count.astype(np.int64) % 2 == 1).reshape(len(ys), len(xs))


def _segments(polys):
    """Ends and owner of the edges of every polygon."""
    A = np.concatenate(polys)
    B = np.concatenate([next_vertices(P) for P in polys])
    owner = np.repeat(np.arange(len(polys)), [len(P) for P in polys])
    return A, B, owner


def _orient(a, b, p):
    return (b[:, 0] - a[:, 0]) * (p[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (p[:, 0] - a[:, 0])


def _overlapping(lo0, hi0, lo1, hi1) -> np.ndarray:
    """(n0, n1) bool: whether closed box i of the first set meets box j of the second."""
    return ((lo0[:, None, 0] <= hi1[None, :, 0]) & (lo1[None, :, 0] <= hi0[:, None, 0])
            & (lo0[:, None, 1] <= hi1[None, :, 1]) & (lo1[None, :, 1] <= hi0[:, None, 1]))


def _meet(A, B, s, t, tol) -> np.ndarray:
    """Whether segments ``A_s B_s`` and ``A_t B_t`` meet (touching counts), per pair."""
    o = [_orient(A[s], B[s], A[t]), _orient(A[s], B[s], B[t]), _orient(A[t], B[t], A[s]),
         _orient(A[t], B[t], B[s])]
    sg = [np.where(np.abs(v) <= tol, 0.0, np.sign(v)) for v in o]
    return (sg[0] * sg[1] <= 0) & (sg[2] * sg[3] <= 0)


def _tolerance(lo, hi) -> float:
    size = float(np.ptp(np.concatenate([lo, hi]), axis=0).max()) or 1.0
    return _ORIENT_TOL * size * size


def _hits(A, B, owner, related) -> tuple[np.ndarray, np.ndarray]:
    """Owners of the segments ``A_k B_k`` that meet, for related owners (arrays)."""
    lo, hi = np.minimum(A, B), np.maximum(A, B)
    m = len(A)
    if m * (m - 1) // 2 <= BRUTE_PAIRS:
        s, t = np.nonzero(np.triu(_overlapping(lo, hi, lo, hi), 1))
    else:
        pairs, _ = box_pairs(lo, hi)
        s, t = pairs[:, 0], pairs[:, 1]
    if len(s) == 0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    oi, oj = owner[s], owner[t]
    keep = (oi != oj) & related(oi, oj)
    s, t, oi, oj = s[keep], t[keep], oi[keep], oj[keep]
    hit = _meet(A, B, s, t, _tolerance(lo, hi))
    return oi[hit], oj[hit]


def segments_cross(polys: list[np.ndarray], related) -> list[tuple[int, int]]:
    """Pairs of polygons ``(i, j)`` whose boundaries meet, among those for which
    ``related(i_array, j_array)`` (a vectorised predicate) is true."""
    if len(polys) < 2:
        return []
    oi, oj = _hits(*_segments(polys), related)
    return sorted({(int(min(a, b)), int(max(a, b))) for a, b in zip(oi, oj)})


def _boxes_overlap(lo, hi, P):
    return bool(np.all(lo <= P.max(axis=0)) and np.all(P.min(axis=0) <= hi))


def part_fits(P: np.ndarray, parent: np.ndarray, siblings: list[np.ndarray]) -> bool:
    """Whether polygon ``P`` lies inside ``parent`` without meeting it, and meets
    none of ``siblings`` nor lies inside one or holds one. Only the edges near
    ``P``'s box are tested."""
    return _fits(P, parent, siblings, [_edges(Q) for Q in [parent, *siblings]])


def scaled_fit(P: np.ndarray, a: np.ndarray, parent: np.ndarray, siblings: list[np.ndarray]):
    """``fits(sigma)``: :func:`part_fits` of ``a + sigma (P - a)``, for many ``sigma`` in [0, 1].

    Every such polygon lies in the box of ``P`` and ``a``: the others' edges and
    siblings away from that box are dropped once, not at every ``sigma`` (the
    answers are :func:`part_fits`'s own: the same edges are tested, in the same order).

    >>> sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    >>> fits = scaled_fit(sq / 2 + 6, np.array([7.0, 7.0]), sq, [])   # pokes out of sq
    >>> fits(1.0), fits(0.5)
    (False, True)
    """
    D = P - a
    lo0, hi0 = np.minimum(P.min(axis=0), a), np.maximum(P.max(axis=0), a)
    pad = 1e-9 * (float((hi0 - lo0).max()) or 1.0)  # rounding of a + sigma (P - a) stays inside
    lo0, hi0 = lo0 - pad, hi0 + pad
    keep = [k for k, S in enumerate(siblings) if _boxes_overlap(lo0, hi0, S)]
    sibs = [siblings[k] for k in keep]
    edges = [_edges(Q, lo0, hi0) for Q in [parent, *sibs]]

    def fits(sigma: float) -> bool:
        return _fits(a + sigma * D, parent, sibs, edges)

    return fits


def scaled_fits(P: np.ndarray, a: np.ndarray, parent: np.ndarray, siblings: list[np.ndarray]):
    """``fits(sigmas)``: :func:`scaled_fit`'s answers for G frames at once, frame g's
    part ``P[g]`` scaled about ``a[g]`` by ``sigmas[g]`` against ``parent[g]`` and
    ``siblings[k][g]``; (G, n, 2), (G, 2), (G, n_p, 2) and a list of (G, n_k, 2): (G,) bool.

    The same tests in the same arithmetic, so the same answers: the edges each frame
    tests are the ones :func:`scaled_fit` keeps (a mask per frame instead of a list),
    with the same orientation tolerance; a frame with more edge pairs than
    :data:`BRUTE_PAIRS` is answered by :func:`scaled_fit` itself.

    >>> sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    >>> fits = scaled_fits(np.stack([sq / 2 + 6, sq / 4 + 1]), np.array([[7.0, 7.0], [2.0, 2.0]]), np.stack([sq, sq]), [])
    >>> fits(np.array([1.0, 1.0])).tolist(), fits(np.array([0.5, 0.5])).tolist()
    ([False, True], [True, True])
    """
    G, n = P.shape[:2]
    D = P - a[:, None]
    lo0, hi0 = np.minimum(P.min(axis=1), a), np.maximum(P.max(axis=1), a)
    ext = (hi0 - lo0).max(axis=1)
    pad = (1e-9 * np.where(ext == 0, 1.0, ext))[:, None]  # as scaled_fit pads
    lo0, hi0 = lo0 - pad, hi0 + pad
    sib_lo = [S.min(axis=1) for S in siblings]
    sib_hi = [S.max(axis=1) for S in siblings]
    kept = [np.all(lo0 <= h, axis=1) & np.all(l <= hi0, axis=1) for l, h in zip(sib_lo, sib_hi)]
    Q = np.concatenate([parent, *siblings], axis=1)
    R = np.concatenate([next_vertices(X) for X in [parent, *siblings]], axis=1)
    elo, ehi = np.minimum(Q, R), np.maximum(Q, R)
    pre = np.concatenate([np.ones(parent.shape[:2], dtype=bool)]
                         + [np.repeat(k[:, None], S.shape[1], axis=1) for k, S in zip(kept, siblings)], axis=1)
    pre &= np.all(elo <= hi0[:, None], axis=2) & np.all(ehi >= lo0[:, None], axis=2)
    cols = np.flatnonzero(pre.any(axis=0))  # edges no frame keeps are never looked at
    Q, R, elo, ehi, pre = Q[:, cols], R[:, cols], elo[:, cols], ehi[:, cols], pre[:, cols]
    singles = {}

    def fits(sigmas: np.ndarray) -> np.ndarray:
        sigmas = np.asarray(sigmas, dtype=np.float64)
        Ps = a[:, None] + sigmas[:, None, None] * D
        lo, hi = Ps.min(axis=1), Ps.max(axis=1)
        e = pre & np.all(elo <= hi[:, None], axis=2) & np.all(ehi >= lo[:, None], axis=2)
        m = e.sum(axis=1)
        brute = (m > 0) & (n * m <= BRUTE_PAIRS)
        out = np.ones(G, dtype=bool)

        def _edge_hits(b):  # out[b] = False for the frames b whose part meets a near edge
            A = Ps[b]
            B = next_vertices(A)
            plo, phi = np.minimum(A, B), np.maximum(A, B)
            # Each frame's near edges first (its m of them), as many columns as the most.
            near = np.argsort(~e[b], axis=1, kind="stable")[:, :int(m[b].max())]
            eb = np.take_along_axis(e[b], near, axis=1)
            qlo, qhi = (np.take_along_axis(X[b], near[..., None], axis=1) for X in (elo, ehi))
            # _tolerance of the boxes tested: the part's edges and the near ones.
            low = np.minimum(plo.min(axis=1), np.where(eb[..., None], qlo, np.inf).min(axis=1))
            high = np.maximum(phi.max(axis=1), np.where(eb[..., None], qhi, -np.inf).max(axis=1))
            size = (high - low).max(axis=1)
            size = np.where(size == 0, 1.0, size)
            tol = _ORIENT_TOL * size * size
            g, s, t = np.nonzero(eb[:, None, :]
                                 & (plo[:, :, None, 0] <= qhi[:, None, :, 0]) & (qlo[:, None, :, 0] <= phi[:, :, None, 0])
                                 & (plo[:, :, None, 1] <= qhi[:, None, :, 1]) & (qlo[:, None, :, 1] <= phi[:, :, None, 1]))
            if len(g):
                Qb, Rb = (np.take_along_axis(X[b], near[..., None], axis=1) for X in (Q, R))
                a0, b0, a1, b1 = A[g, s], B[g, s], Qb[g, t], Rb[g, t]
                o = [_orient(a0, b0, a1), _orient(a0, b0, b1), _orient(a1, b1, a0), _orient(a1, b1, b0)]
                sg = [np.where(np.abs(v) <= tol[g], 0.0, np.sign(v)) for v in o]
                hit = (sg[0] * sg[1] <= 0) & (sg[2] * sg[3] <= 0)
                out[b[g[hit]]] = False

        if brute.any():
            todo = np.flatnonzero(brute)
            step = max(1, _FIT_BLOCK // (n * int(m[todo].max())))
            for lo_b in range(0, len(todo), step):
                _edge_hits(todo[lo_b:lo_b + step])
        out &= points_in_polygon(Ps[:, 0], parent)
        for S, k, l, h in zip(siblings, kept, sib_lo, sib_hi):  # a sibling near the part: inside one another
            near = np.flatnonzero(out & k & np.all(lo <= h, axis=1) & np.all(l <= hi, axis=1))
            if len(near):
                out[near] &= ~(points_in_polygon(Ps[near, 0], S[near]) | points_in_polygon(S[near, 0], Ps[near]))
        for g in np.flatnonzero((m > 0) & ~brute).tolist():  # many edge pairs: scaled_fit's own sweep
            if g not in singles:
                singles[g] = scaled_fit(P[g], a[g], parent[g], [S[g] for S in siblings])
            out[g] = singles[g](float(sigmas[g]))
        return out

    return fits


def _edges(Q: np.ndarray, lo=None, hi=None):
    """Q's edges (starts, ends, box corners), those whose box meets [lo, hi] if given."""
    R = next_vertices(Q)
    elo, ehi = np.minimum(Q, R), np.maximum(Q, R)
    if lo is None:
        return Q, R, elo, ehi
    e = np.all(elo <= hi, axis=1) & np.all(ehi >= lo, axis=1)
    return Q[e], R[e], elo[e], ehi[e]


def _fits(P, parent, siblings, edges) -> bool:
    """part_fits with ``edges[0]`` the parent's (candidate) edges, ``edges[1 + k]`` sibling k's."""
    lo, hi = P.min(axis=0), P.max(axis=0)
    near = [k for k, S in enumerate(siblings) if _boxes_overlap(lo, hi, S)]
    A = [P]
    Bs = [next_vertices(P)]
    for k in [0] + [k + 1 for k in near]:
        Q, R, elo, ehi = edges[k]
        e = np.all(elo <= hi, axis=1) & np.all(ehi >= lo, axis=1)
        A.append(Q[e])
        Bs.append(R[e])
    n, m = len(P), sum(len(x) for x in A[1:])
    if m and n * m <= BRUTE_PAIRS:  # P's edges against the others' near edges, all pairs at once
        A, B = np.concatenate(A), np.concatenate(Bs)
        elo, ehi = np.minimum(A, B), np.maximum(A, B)
        s, t = np.nonzero(_overlapping(elo[:n], ehi[:n], elo[n:], ehi[n:]))
        if len(s) and _meet(A, B, s, t + n, _tolerance(elo, ehi)).any():
            return False
    elif m:
        owner = np.concatenate([np.full(len(x), k) for k, x in enumerate(A)])
        oi, _ = _hits(np.concatenate(A), np.concatenate(Bs), owner, lambda i, j: (i == 0) | (j == 0))
        if len(oi):
            return False
    if not points_in_polygon(P[:1], parent)[0]:
        return False
    return not any(points_in_polygon(P[:1], siblings[k])[0] or points_in_polygon(siblings[k][:1], P)[0]
                   for k in near)


@dataclass(frozen=True)
class Containment:
    """Which part lies inside which.

    Attributes
    ----------
    parents : (k,) int array
        The smallest part containing each part's first vertex, or -1.
    depths : (k,) int array
        How many parts contain it (0: outer, 1: a hole, 2: an island in a hole).
    tests : int
        Point-in-polygon tests done (one per candidate whose box holds the point).
    """

    parents: np.ndarray
    depths: np.ndarray
    tests: int


def containment(polys: list[np.ndarray], signs=None) -> Containment:
    """Parents and depths of the closed polygons of one shape, in ``O(k log k)``
    plus the real nestings.

    A part lies inside another only when it does not cross it: overlapping
    pieces (a lid drawn over the body of a bin, two strokes of a letter) are
    siblings, never parent and child. ``signs`` (optional, one +1/-1 per part)
    are the parts' orientations under the nonzero rule (filled side on the
    left: outer contours +1, holes -1, as :mod:`io_svg.layers` orients them).
    With them a hole's parent is the smallest filled part around it, and a
    filled part inside a filled part is another outer piece (parent -1), not a
    hole; without them every contained part alternates hole / island by depth.

    >>> import numpy as np
    >>> sq = lambda x0, y0, s: np.array([[x0, y0], [x0 + s, y0], [x0 + s, y0 + s], [x0, y0 + s]], float)
    >>> containment([sq(0, 0, 10), sq(5, 5, 10)]).parents.tolist()  # overlapping: siblings
    [-1, -1]
    >>> containment([sq(0, 0, 10), sq(2, 2, 2), sq(6, 6, 2)[::-1]], signs=[1, 1, -1]).parents.tolist()
    [-1, -1, 0]
    """
    k = len(polys)
    if k == 0:
        return Containment(np.empty(0, np.int64), np.empty(0, np.int64), 0)
    probe = np.array([P[0] for P in polys])
    plo = np.array([P.min(axis=0) for P in polys])
    phi = np.array([P.max(axis=0) for P in polys])
    area = np.abs([_area(P) for P in polys])
    # Boxes 0..k-1 are the polygons, k..2k-1 the probe points (zero-size boxes).
    pairs, _ = box_pairs(np.concatenate([plo, probe]), np.concatenate([phi, probe]))
    a, b = pairs[:, 0], pairs[:, 1]
    sel = (a < k) & (b >= k) & (b - k != a)
    poly_of, point_of = a[sel], b[sel] - k
    inside = np.zeros(len(poly_of), dtype=bool)
    order = np.argsort(poly_of, kind="stable")
    poly_of, point_of = poly_of[order], point_of[order]
    cuts = np.flatnonzero(np.diff(poly_of)) + 1
    for grp in np.split(np.arange(len(poly_of)), cuts):
        if len(grp):
            inside[grp] = points_in_polygon(probe[point_of[grp]], polys[poly_of[grp[0]]])
    tests = int(len(inside))
    poly_of, point_of = poly_of[inside], point_of[inside]
    if len(poly_of):  # a container whose boundary meets the part's is no container
        codes = np.concatenate([poly_of * k + point_of, point_of * k + poly_of])
        crossing = segments_cross(polys, lambda i, j: np.isin(i * k + j, codes))
        if crossing:
            bad = np.array([i * k + j for i, j in crossing] + [j * k + i for i, j in crossing])
            keep = ~np.isin(poly_of * k + point_of, bad)
            poly_of, point_of = poly_of[keep], point_of[keep]
    parents = np.full(k, -1, dtype=np.int64)
    if signs is None:
        best = np.full(k, np.inf)
        for p, q in zip(poly_of, point_of):  # the real nestings only
            if area[p] < best[q]:
                best[q], parents[q] = area[p], p
        depths = np.bincount(point_of, minlength=k).astype(np.int64)
        return Containment(parents, depths, tests)
    signs = np.asarray(signs)
    smallest = np.full(k, -1, dtype=np.int64)  # smallest container of any sign
    filled = np.full(k, -1, dtype=np.int64)    # smallest filled (+1) container
    for p, q in zip(poly_of, point_of):
        if smallest[q] < 0 or area[p] < area[smallest[q]]:
            smallest[q] = p
        if signs[p] > 0 and (filled[q] < 0 or area[p] < area[filled[q]]):
            filled[q] = p
    for q in range(k):
        if signs[q] < 0:
            parents[q] = filled[q]  # a hole belongs to the filled part around it
        elif smallest[q] >= 0 and signs[smallest[q]] < 0:
            parents[q] = smallest[q]  # an island in a hole
    depths = np.zeros(k, dtype=np.int64)
    for q in np.argsort(-area, kind="stable"):  # containers are larger: their depth is known
        if parents[q] >= 0:
            depths[q] = depths[parents[q]] + 1
    return Containment(parents, depths, tests)


def _area(P: np.ndarray) -> float:
    x, y = P[:, 0], P[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def nesting_faults(polys: list[np.ndarray], parents) -> list[tuple[int, int, str]]:
    """What breaks the nesting ``parents`` in one frame: ``(part, other, why)``.

    ``why`` is "crosses its parent", "leaves its parent", "crosses a sibling"
    or "lies inside a sibling". Outer parts (parent -1) may overlap each other.
    """
    parents = np.asarray(parents, dtype=np.int64)
    if len(polys) < 2 or np.all(parents < 0):
        return []

    def related(i, j):
        return (parents[i] == j) | (parents[j] == i) | ((parents[i] == parents[j]) & (parents[i] >= 0))

    faults = []
    crossed = set()
    for i, j in segments_cross(polys, related):
        if parents[i] == j or parents[j] == i:
            child, par = (i, j) if parents[i] == j else (j, i)
            faults.append((child, par, "crosses its parent"))
        else:
            faults.append((i, j, "crosses a sibling"))
        crossed.update([(i, j), (j, i)])
    for c in np.flatnonzero(parents >= 0):
        p = int(parents[c])
        if (c, p) not in crossed and not points_in_polygon(polys[c][:1], polys[p])[0]:
            faults.append((int(c), p, "leaves its parent"))
    # Siblings that do not cross but sit one inside the other: only boxes that overlap.
    lo = np.array([P.min(axis=0) for P in polys])
    hi = np.array([P.max(axis=0) for P in polys])
    pairs, _ = box_pairs(lo, hi)
    for i, j in pairs:
        i, j = int(i), int(j)
        if parents[i] < 0 or parents[i] != parents[j] or (i, j) in crossed:
            continue
        if points_in_polygon(polys[i][:1], polys[j])[0]:
            faults.append((i, j, "lies inside a sibling"))
        elif points_in_polygon(polys[j][:1], polys[i])[0]:
            faults.append((j, i, "lies inside a sibling"))
    return faults


#: Most (frame, part edge, near edge) triples :func:`scaled_fits` holds at once.
_FIT_BLOCK = 1 << 20
#: The boxes :func:`fault_frames` compares are widened by this fraction of the frame's
#: size (plus as much absolute): a superset of the pairs whose boxes meet in
#: :func:`nesting_faults` by either of its candidate searches (the sort-and-sweep's
#: keys round by far less), so no pair it tests is missed.
_FRAME_PAD = 1e-9


def fault_frames(frames: list[np.ndarray], parents) -> np.ndarray:
    """(T,) bool: the frames in which :func:`nesting_faults` may find a fault, every
    frame tested at once; ``frames[p]`` is part p's (T, n_p, 2).

    Every frame with a fault is marked: the same tests (the same orientation
    tolerance per frame, the same point tests) run on a superset of the pairs
    :func:`nesting_faults` tests (boxes widened by :data:`_FRAME_PAD`), found by
    one sort-and-sweep over the edges of all frames, whose pairs are tested in
    runs of a bounded size (:func:`morphcore.intersections.box_pair_runs`),
    O(TN log(TN)) for N edges per frame, plus the pairs. A frame with two parts
    nearly touching where no fault is may be marked too; callers run
    :func:`nesting_faults` on the marked ones.
    """
    from .intersections import box_pair_runs, box_pairs_per_frame

    parents = np.asarray(parents, dtype=np.int64)
    T = len(frames[0]) if frames else 0
    out = np.zeros(T, dtype=bool)
    if len(frames) < 2 or np.all(parents < 0) or T == 0:
        return out
    k = len(frames)
    frames = [np.asarray(F, dtype=np.float64) for F in frames]
    # The size (and so the tolerance) of each frame, over all of its parts, as _tolerance has it.
    lo_all = np.min([F.min(axis=1) for F in frames], axis=0)
    hi_all = np.max([F.max(axis=1) for F in frames], axis=0)
    size = (hi_all - lo_all).max(axis=1)
    size = np.where(size == 0, 1.0, size)
    tol = _ORIENT_TOL * size * size
    pad = (_FRAME_PAD * (size + 1.0))[:, None, None]
    has_kids = np.zeros(k, dtype=bool)
    has_kids[parents[parents >= 0]] = True
    sibs = np.zeros(k, dtype=bool)
    for p in set(parents[parents >= 0].tolist()):
        sibs[parents == p] = np.count_nonzero(parents == p) > 1
    # Edges of the parts some relation involves (a parent, a child, a sibling).
    parts = [q for q in range(k) if parents[q] >= 0 or has_kids[q]]
    A = np.concatenate([frames[q] for q in parts], axis=1)
    B = np.concatenate([next_vertices(frames[q]) for q in parts], axis=1)
    owner = np.repeat(parts, [frames[q].shape[1] for q in parts])
    m = A.shape[1]
    A2, B2 = A.reshape(-1, 2), B.reshape(-1, 2)
    for a, b in box_pair_runs(np.minimum(A, B) - pad, np.maximum(A, B) + pad):  # bounded runs of pairs
        oi, oj = owner[a % m], owner[b % m]
        keep = (oi != oj) & ((parents[oi] == oj) | (parents[oj] == oi) | ((parents[oi] == parents[oj]) & (parents[oi] >= 0)))
        a, b = a[keep], b[keep]
        hit = _meet(A2, B2, a, b, tol[a // m])
        out[a[hit] // m] = True
    for c in np.flatnonzero(parents >= 0):  # a hole's first vertex outside its contour
        out |= ~points_in_polygon(frames[c][:, 0], frames[int(parents[c])])
    if sibs.any():  # two holes of one contour, one inside the other: only boxes that meet
        sib = np.flatnonzero(sibs)
        lo = np.stack([frames[q].min(axis=1) for q in sib], axis=1) - pad
        hi = np.stack([frames[q].max(axis=1) for q in sib], axis=1) + pad
        a, b = box_pairs_per_frame(lo, hi)
        f, i, j = a // len(sib), sib[a % len(sib)], sib[b % len(sib)]
        same = parents[i] == parents[j]
        f, i, j = f[same], i[same], j[same]
        for u, v in set(zip(i.tolist(), j.tolist())):
            g = f[(i == u) & (j == v)]
            g = g[~out[g]]
            if len(g):
                out[g] |= (points_in_polygon(frames[u][g, 0], frames[v][g])
                           | points_in_polygon(frames[v][g, 0], frames[u][g]))
    return out


def frame_faults(frames: list[np.ndarray], parents) -> dict[int, list[tuple[int, int, str]]]:
    """``{frame: faults}``: :func:`nesting_faults` of every frame that has some, in frame
    order; ``frames[p]`` is part p's (T, n_p, 2). Only the frames :func:`fault_frames`
    marks (every frame tested at once) are tested one by one."""
    out = {}
    for f in np.flatnonzero(fault_frames(frames, parents)).tolist():
        faults = nesting_faults([F[f] for F in frames], parents)
        if faults:
            out[f] = faults
    return out


def nesting_ok_frames(frames: list[np.ndarray], parents) -> np.ndarray:
    """(T,) bool: whether each frame keeps the nesting; ``frames[p]`` is part p's (T, n_p, 2)."""
    ok = np.ones(len(frames[0]) if frames else 0, dtype=bool)
    ok[list(frame_faults(frames, parents))] = False
    return ok


#: Grid per side on which :func:`free_point` looks for a point.
FREE_GRID = 24
#: :func:`free_point` keeps at least this fraction of the best room found.
FREE_ROOM = 0.25
#: Point-boundary pairs up to which :func:`_room` measures every pair directly (a grid
#: of FREE_GRID^2 points against about 3 600 boundary points), and the pairs per block.
_ROOM_PAIRS = 1 << 21
_ROOM_BLOCK = 1 << 16


def _room(points: np.ndarray, boundaries: list[np.ndarray]) -> np.ndarray:
    """Distance from each point to the nearest boundary point (vertices and edge
    midpoints of densely sampled polygons: within half an edge of the exact distance).

    scipy.spatial's k-d tree when it is loaded already (a batch worker, where it is 3-5
    times faster on a FREE_GRID grid) or the pairs are more than :data:`_ROOM_PAIRS`;
    else every pair directly, in blocks, without the 0.5 s that importing scipy.spatial
    adds to a ``regmorph morph`` of two compound icons. Both give the same distances to
    the bit (sqrt(dx^2 + dy^2) of the nearest; tests/morphcore/test_nesting.py), so the
    choice never changes a result.
    """
    V = _boundary_points(boundaries)
    if "scipy.spatial" in sys.modules or len(points) * len(V) > _ROOM_PAIRS:
        return _tree_room(points, V)
    return _direct_room(points, V)


def _boundary_points(boundaries: list[np.ndarray]) -> np.ndarray:
    """The vertices and edge midpoints of the polygons ``boundaries``, one (m, 2) array."""
    return np.concatenate([np.concatenate([Q, 0.5 * (Q + next_vertices(Q))]) for Q in boundaries])


def _tree_room(points: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Distance from each point to the nearest of ``V``, by scipy.spatial's k-d tree."""
    from scipy.spatial import cKDTree

    return cKDTree(V).query(points)[0]


def _direct_room(points: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Distance from each point to the nearest of ``V``, every pair measured (in blocks)."""
    out = np.empty(len(points))
    vx, vy = V[:, 0], V[:, 1]
    step = max(1, _ROOM_BLOCK // max(len(V), 1))
    for s in range(0, len(points), step):
        dx = points[s:s + step, 0, None] - vx
        dy = points[s:s + step, 1, None] - vy
        dx *= dx
        dy *= dy
        dx += dy
        out[s:s + step] = np.sqrt(dx.min(axis=1))
    return out


def _free_grid(region: np.ndarray, holes: list[np.ndarray], n: int) -> np.ndarray:
    """The points of an n x n grid over the region's box (cell centres) inside ``region``
    and outside every hole: (k, 2)."""
    lo, hi = region.min(axis=0), region.max(axis=0)
    g = (np.arange(n) + 0.5) / n
    xs, ys = lo[0] + g * (hi[0] - lo[0]), lo[1] + g * (hi[1] - lo[1])
    free = grid_in_polygon(xs, ys, region).reshape(-1)
    for h in holes:
        free &= ~grid_in_polygon(xs, ys, h).reshape(-1)
    return np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)[free]


def free_point(region: np.ndarray, holes: list[np.ndarray], want: np.ndarray) -> np.ndarray | None:
    """A point inside ``region`` and outside every hole, with room around it, near ``want``.

    Among the points of a :data:`FREE_GRID` grid over the region's box that are
    free, those with at least :data:`FREE_ROOM` of the largest distance to the
    boundary found; of those, the nearest to ``want``. None when no grid point
    is free (a region thinner than the grid).

    Examples
    --------
    >>> u = np.arange(40) / 40
    >>> sq = np.concatenate([np.c_[10 * u, 0 * u], np.c_[10 + 0 * u, 10 * u],
    ...                      np.c_[10 - 10 * u, 10 + 0 * u], np.c_[0 * u, 10 - 10 * u]])
    >>> p = free_point(sq, [sq / 2], np.array([2.0, 2.0]))
    >>> bool(p.min() > 0 and p.max() < 10 and p.max() > 5)   # in the square, outside the hole
    True
    """
    pts = _free_grid(region, holes, FREE_GRID)
    if not len(pts):
        return None
    return _roomiest_near(pts, _room(pts, [region, *holes]), want)[0]


#: Grid per side on which :func:`clear_point` looks for a point.
CLEAR_GRID = 64


def edge_distances(points: np.ndarray, boundaries: list[np.ndarray]) -> np.ndarray:
    """Exact distance from each point (m, 2) to the nearest edge of the closed polygons
    ``boundaries``: (m,). Unlike :func:`_room` (vertices and edge midpoints), a long
    straight edge passing near a point counts."""
    Q = np.concatenate(boundaries)
    D = np.concatenate([next_vertices(B) for B in boundaries]) - Q
    L2 = np.einsum("ij,ij->i", D, D)
    L2 = np.where(L2 == 0, 1.0, L2)
    out = np.empty(len(points))
    step = max(1, _ROOM_BLOCK // max(len(Q), 1))
    for s in range(0, len(points), step):
        W = points[s:s + step, None] - Q  # (k, m, 2)
        t = np.clip(np.einsum("kmj,mj->km", W, D) / L2, 0.0, 1.0)
        W -= t[..., None] * D
        out[s:s + step] = np.sqrt(np.einsum("kmj,kmj->km", W, W).min(axis=1))
    return out


def clear_point(region: np.ndarray, holes: list[np.ndarray], want: np.ndarray) -> tuple[np.ndarray, float] | None:
    """:func:`free_point` with exact room: a point of a :data:`CLEAR_GRID` grid over the
    region's box, inside ``region`` and outside every hole, with at least
    :data:`FREE_ROOM` of the largest distance to the edges found, the nearest such to
    ``want``; and its distance to the edges (:func:`edge_distances`). None when no grid
    point is free.

    A disc of that radius about the point lies in the free region, so any polygon
    within it fits there.

    >>> sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    >>> p, r = clear_point(sq, [sq / 2], np.array([9.0, 9.0]))
    >>> bool(r > 0.5 and p.min() > 5), bool(np.isclose(r, edge_distances(p[None], [sq, sq / 2])[0]))
    (True, True)
    """
    pts = _free_grid(region, holes, CLEAR_GRID)
    if not len(pts):
        return None
    return _roomiest_near(pts, edge_distances(pts, [region, *holes]), want)


def _roomiest_near(pts, room, want):
    """``(point, its room)``: of the points ``pts`` with at least :data:`FREE_ROOM` of the
    most ``room``, the one nearest ``want``."""
    keep = room >= FREE_ROOM * room.max()
    pts, room = pts[keep], room[keep]
    k = int(np.argmin(np.sum((pts - want) ** 2, axis=1)))
    return pts[k].copy(), float(room[k])
