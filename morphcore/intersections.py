"""Self-intersections of closed polygons, counted per frame, in O(n log n).

Two edges i < j meet when each one's endpoints lie on opposite sides of (or
on) the other's line and their bounding boxes overlap. Adjacent edges (which
share a vertex, including edge n-1 and edge 0) are never counted. For
collinear edges the orientation tests are all zero and the bounding-box test
alone decides, which is exact: collinear segments overlap iff their boxes do.

Candidates first, then the exact test. The pairs whose bounding boxes overlap
are reported by a sort-tile-recursive R-tree (GEOS's STRtree, through shapely):
building it is O(n log n) and a query costs O(log n + answers). On a sampled
curve each edge's box meets a bounded number of others (its neighbours and
whatever it crosses), so the whole detection is O(n log n) per frame instead of
the n^2 / 2 pairs of the plain double loop: a 10 000-vertex frame costs about
15 ms instead of half a second. The orientation tests then run on the
candidates of all frames at once, in numpy, with the same tolerance as before
(:data:`ORIENTATION_TOL`), so the answer is the one of the brute-force test.

:func:`edge_crossings` does the same between two different polygons (used for
the nesting of compound shapes).
"""

from __future__ import annotations

import numpy as np

from .polygon import next_vertices
from .tolerances import SWEEP_RUN_PAIRS

__all__ = ["ORIENTATION_TOL", "crossing_pairs", "self_intersections", "simple_frames", "crossing_frames",
           "edge_crossings", "box_pairs_per_frame", "box_pair_runs"]

#: An orientation (a cross product) smaller than this fraction of the squared
#: frame size counts as zero: the point is on the line.
ORIENTATION_TOL = 1e-12
#: A frame whose edges' x-intervals overlap more than this many times per edge
#: gets its candidates from the R-tree instead of the sweep (see
#: :func:`self_intersections`); sampled curves have about 5.
SWEEP_PAIRS_PER_EDGE = 32
#: Relative padding of the candidate boxes: the R-tree's envelopes are float
#: boxes like ours, the padding only guards against any rounding in between
#: (a candidate too many is removed by the exact test, one too few never happens).
_BOX_PAD = 1e-9


def _orient(ax, ay, bx, by, px, py):
    """Cross product (b - a) x (p - a): > 0 when p is left of a -> b."""
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


def _boxes(A, B, pad):
    import shapely  # GEOS: imported only when a frame is tested

    lo = np.minimum(A, B) - pad
    hi = np.maximum(A, B) + pad
    return shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1])


def _box_pairs(A, B, C=None, D=None):
    """Index pairs (i, j) whose boxes of segments A_i B_i and C_j D_j overlap
    (C, D default to A, B: pairs within one set, each once with i < j)."""
    import shapely

    pts = np.concatenate([A, B] if C is None else [A, B, C, D])
    size = max(float(np.ptp(pts[:, 0])), float(np.ptp(pts[:, 1])), 1e-300)
    pad = _BOX_PAD * size + 4 * np.finfo(float).eps * float(np.abs(pts).max())
    mine = _boxes(A, B, pad)
    other = mine if C is None else _boxes(C, D, pad)
    tree = shapely.STRtree(other)
    i, j = tree.query(mine)
    if C is None:
        keep = i < j
        i, j = i[keep], j[keep]
    return i.astype(np.int64), j.astype(np.int64), size


def _meet(A, B, C, D, ii, jj, tol):
    """Mask over candidate pairs: segment A_i B_i meets C_j D_j (boxes included)."""
    ax, ay, bx, by = A[ii, 0], A[ii, 1], B[ii, 0], B[ii, 1]
    cx, cy, dx, dy = C[jj, 0], C[jj, 1], D[jj, 0], D[jj, 1]
    box = ((np.minimum(ax, bx) <= np.maximum(cx, dx)) & (np.minimum(cx, dx) <= np.maximum(ax, bx))
           & (np.minimum(ay, by) <= np.maximum(cy, dy)) & (np.minimum(cy, dy) <= np.maximum(ay, by)))
    # Snap near-zero orientations to zero (a point on the other edge's line).
    s1, s2, s3, s4 = (np.where(np.abs(o) <= tol, 0.0, np.sign(o)) for o in (
        _orient(ax, ay, bx, by, cx, cy), _orient(ax, ay, bx, by, dx, dy),
        _orient(cx, cy, dx, dy, ax, ay), _orient(cx, cy, dx, dy, bx, by)))
    return box & (s1 * s2 <= 0) & (s3 * s4 <= 0)


def _sorted(i, j):
    out = np.stack([i, j], axis=1)
    return out[np.lexsort((out[:, 1], out[:, 0]))]


def crossing_pairs(P: np.ndarray) -> np.ndarray:
    """Index pairs (i, j), i < j, of non-adjacent edges of polygon ``P`` that meet.

    Parameters
    ----------
    P : (n, 2) array
        Vertices, closed implicitly.

    Returns
    -------
    (m, 2) int array, sorted by i then j

    Examples
    --------
    >>> bowtie = np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float)
    >>> crossing_pairs(bowtie).tolist()
    [[0, 2]]
    """
    P = np.asarray(P, dtype=np.float64)
    if len(P) < 4 or not np.all(np.isfinite(P)):
        return np.empty((0, 2), dtype=np.int64)
    _, i, j = _meeting(P[None])
    return _sorted(i, j)


def _sweep_pairs(frames: np.ndarray):
    """Sort-and-sweep over x for every frame at once: candidate pairs (flat edge
    indices f * n + i, i < j within a frame) whose boxes overlap, and each
    frame's number of x-overlapping pairs (before the y test).

    The edges' x-intervals of all frames are put on one line (frame f's in
    [3f, 3f + 1], so frames never overlap), sorted by their left ends; the
    intervals overlapping interval p and starting after it are the next ones
    up to the first left end beyond p's right end (a binary search). Cost:
    the sort, O(Tn log(Tn)), plus the x-overlapping pairs.
    """
    B = next_vertices(frames)
    return _sweep(np.minimum(frames[..., 0], B[..., 0]), np.maximum(frames[..., 0], B[..., 0]))


def _sweep(x0: np.ndarray, x1: np.ndarray):
    """:func:`_sweep_pairs` of the intervals [x0, x1] (T, n) of T separate sets."""
    T, n = x0.shape
    lo = x0.min(axis=1, keepdims=True)
    w = np.maximum(x1.max(axis=1, keepdims=True) - lo, 1e-300)
    off = 3.0 * np.arange(T)[:, None]
    k0 = ((x0 - lo) / w + off).ravel()  # monotone in x: touching intervals still touch
    k1 = ((x1 - lo) / w + off).ravel()
    order = np.argsort(k0, kind="stable")
    pos = np.arange(T * n)
    cnt = np.searchsorted(k0[order], k1[order], side="right") - pos - 1
    per_frame = np.bincount(order // n, weights=cnt, minlength=T)
    return order, cnt, per_frame


def _y_overlapping(order, cnt, y0, y1, frames_wanted, start: int = 0, stop: int | None = None):
    """The sweep's candidates (flat indices a < b) of the wanted sets whose [y0, y1] (T, n) overlap too;
    with ``start``, ``stop``: those of the sorted positions start to stop only."""
    T, n = y0.shape
    stop = T * n if stop is None else stop
    cnt = np.where(frames_wanted[order[start:stop] // n], cnt[start:stop], 0)
    total = int(cnt.sum())
    first = np.cumsum(cnt) - cnt
    pos = np.repeat(np.arange(start, stop) - first + 1, cnt)
    a = order[np.repeat(np.arange(start, stop), cnt)]
    b = order[np.arange(total) + pos]
    y0, y1 = y0.ravel(), y1.ravel()
    keep = (y0[a] <= y1[b]) & (y0[b] <= y1[a])
    a, b = a[keep], b[keep]
    return np.minimum(a, b), np.maximum(a, b)


def box_pairs_per_frame(lo: np.ndarray, hi: np.ndarray, limit: int | None = None):
    """Pairs of boxes that overlap (closed) within each of T sets of n boxes, all sets in
    one sort-and-sweep: flat indices ``a < b`` (set ``a // n``, boxes ``a % n`` and
    ``b % n``). ``lo``, ``hi`` (T, n, 2): the corners. Every overlapping pair is
    reported; a pair whose x-intervals miss by a rounding of the sweep's key may be
    too (a caller that needs exact overlaps tests them). O(Tn log(Tn)) plus the pairs.
    With ``limit``: None instead when more than ``limit`` pairs overlap in x (counted
    before any is made).

    >>> lo = np.array([[[0, 0], [1, 1], [5, 5]]], float)
    >>> [v.tolist() for v in box_pairs_per_frame(lo, lo + 2)]
    [[0], [1]]
    """
    T, n = lo.shape[:2]
    if n < 2:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    order, cnt, per_frame = _sweep(lo[..., 0], hi[..., 0])
    if limit is not None and float(per_frame.sum()) > limit:
        return None
    return _y_overlapping(order, cnt, lo[..., 1], hi[..., 1], np.ones(T, dtype=bool))


def box_pair_runs(lo: np.ndarray, hi: np.ndarray, pairs: int | None = None):
    """:func:`box_pairs_per_frame`'s pairs (``a``, ``b``), in runs of about ``pairs`` (default
    :data:`~morphcore.tolerances.SWEEP_RUN_PAIRS`) x-overlapping candidates each: the same
    pairs in the same order, laid end to end, with bounded temporaries (the edges of a
    subpath shrunk to a point all overlap: their pairs are quadratic).

    >>> lo = np.array([[[0, 0], [1, 1], [5, 5]]], float)
    >>> [[v.tolist() for v in run] for run in box_pair_runs(lo, lo + 2, pairs=1)]
    [[[0], [1]], [[], []]]
    """
    T, n = lo.shape[:2]
    if n < 2:
        return
    order, cnt, _ = _sweep(lo[..., 0], hi[..., 0])
    run = (np.cumsum(cnt) - cnt) // (SWEEP_RUN_PAIRS if pairs is None else pairs)
    cuts = np.concatenate([[0], np.flatnonzero(np.diff(run)) + 1, [T * n]]).tolist()
    wanted = np.ones(T, dtype=bool)
    y0, y1 = np.ascontiguousarray(lo[..., 1]), np.ascontiguousarray(hi[..., 1])  # raveled per run: once
    for start, stop in zip(cuts[:-1], cuts[1:]):
        yield _y_overlapping(order, cnt, y0, y1, wanted, start, stop)


def _meeting(work: np.ndarray):
    """Meeting non-adjacent edge pairs of finite frames (T, n, 2): arrays
    (frame, i, j) with i < j."""
    T, n = work.shape[:2]
    Bw = next_vertices(work)
    lo, hi = np.minimum(work, Bw), np.maximum(work, Bw)  # every edge's box, once
    order, cnt, per_frame = _sweep(lo[..., 0], hi[..., 0])
    dense = (per_frame > SWEEP_PAIRS_PER_EDGE * n)
    i, j = _y_overlapping(order, cnt, lo[..., 1], hi[..., 1], ~dense)
    for f in np.flatnonzero(dense):
        fi, fj, _ = _box_pairs(work[f], Bw[f])
        i, j = np.concatenate([i, f * n + np.minimum(fi, fj)]), np.concatenate([j, f * n + np.maximum(fi, fj)])
    ei, ej = i % n, j % n
    keep = (ej >= ei + 2) & ~((ei == 0) & (ej == n - 1))  # non-adjacent pairs only
    i, j = i[keep], j[keep]
    size = np.maximum(np.ptp(work[..., 0], axis=1), np.ptp(work[..., 1], axis=1))
    tol = ORIENTATION_TOL * np.maximum(size, 1e-300) ** 2
    flat = work.reshape(-1, 2)
    B = Bw.reshape(-1, 2)
    hit = _meet(flat, B, flat, B, i, j, tol[i // n])
    i, j = i[hit], j[hit]
    return i // n, i % n, j % n


def self_intersections(frames: np.ndarray) -> np.ndarray:
    """Number of meeting pairs of non-adjacent edges in each frame.

    Candidates come from one sort-and-sweep over the edges of all frames
    (:func:`_sweep_pairs`); a frame where that would report more than
    :data:`SWEEP_PAIRS_PER_EDGE` x-overlapping pairs per edge (long edges
    stacked over each other) gets its candidates from an R-tree instead, so the
    work stays O(n log n) plus the answers whatever the shape. The exact test
    runs once on the candidates of all frames together. Each frame's count is its
    own: the same whichever frames come with it.

    Parameters
    ----------
    frames : (T, n, 2) or (n, 2) array

    Returns
    -------
    (T,) int array (a single polygon gives shape (1,)); -1 marks a frame with
    non-finite vertices (one that could not be computed).

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> self_intersections(np.stack([sq, sq[[0, 2, 1, 3]]])).tolist()
    [0, 1]
    """
    frames = np.asarray(frames, dtype=np.float64)
    if frames.ndim == 2:
        frames = frames[None]
    T, n = frames.shape[:2]
    out = np.zeros(T, dtype=np.int64)
    finite = np.isfinite(frames).all(axis=(1, 2))
    out[~finite] = -1
    if n < 4 or not finite.any():
        return out
    work = np.where(finite[:, None, None], frames, 0.0)
    f, _, _ = _meeting(work)
    out[finite] = np.bincount(f, minlength=T)[finite]
    return out


def simple_frames(frames: np.ndarray) -> np.ndarray:
    """(T,) bool: frames that are simple polygons, no two edges meeting but
    neighbours at their shared vertex (GEOS's ``is_simple``, through shapely: a
    monotone-chain sweep in C, several times faster than counting); non-finite
    frames and frames with a (nearly) zero-length edge are not called simple. :func:`self_intersections` counts the meeting pairs
    of the others.

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> simple_frames(np.stack([sq, sq[[0, 2, 1, 3]]])).tolist()
    [True, False]
    """
    import shapely  # GEOS: imported only when a frame is tested

    frames = np.asarray(frames, dtype=np.float64)
    if frames.ndim == 2:
        frames = frames[None]
    out = np.zeros(len(frames), dtype=bool)
    # Non-finite frames and frames with an edge shorter than 1e-9 of their size (GEOS
    # may call those simple where the count, with ORIENTATION_TOL, sees a vanished
    # edge's neighbours meet) are left to the count.
    ok = np.isfinite(frames).all(axis=(1, 2))
    size = np.ptp(np.where(ok[:, None, None], frames, 0.0), axis=1).max(axis=1)
    ok &= (np.abs(next_vertices(frames) - frames).max(axis=2) > 1e-9 * size[:, None]).all(axis=1)
    if frames.shape[1] >= 3 and ok.any():
        out[ok] = shapely.is_simple(shapely.linearrings(frames[ok]))
    return out


def crossing_frames(frames: np.ndarray, base: int = 0) -> np.ndarray:
    """(T,) bool: frames with more meeting edge pairs than ``base`` (the
    inputs' own count), i.e. frames with new self-crossings; non-finite frames
    count as crossing."""
    counts = self_intersections(frames)
    return (counts > base) | (counts < 0)


def edge_crossings(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Index pairs (i, j): edge i of closed polygon ``P`` meets edge j of ``Q``.

    Same test (and tolerance, relative to the two polygons' joint size) as
    :func:`crossing_pairs`; O((n + m) log(n + m)) plus the answers.

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> edge_crossings(sq, sq + 0.5).tolist()
    [[1, 0], [2, 3]]
    >>> edge_crossings(sq, 0.5 * sq + 0.25).tolist()
    []
    """
    P = np.asarray(P, dtype=np.float64)
    Q = np.asarray(Q, dtype=np.float64)
    if len(P) < 2 or len(Q) < 2:
        return np.empty((0, 2), dtype=np.int64)
    A, B = P, next_vertices(P)
    C, D = Q, next_vertices(Q)
    i, j, size = _box_pairs(A, B, C, D)
    hit = _meet(A, B, C, D, i, j, ORIENTATION_TOL * size * size)
    return _sorted(i[hit], j[hit])
