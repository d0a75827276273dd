"""Self-intersections of closed polygons, counted per frame.

Two edges i < j cross when each one's endpoints lie on opposite sides of (or
on) the other's line and their bounding boxes overlap. Adjacent edges (which
share a vertex, including edge n-1 and edge 0) are never counted. For
collinear edges the orientation tests are all zero and the bounding-box test
alone decides, which is exact: collinear segments overlap iff their boxes do.

The work is done in numpy row blocks: bounding boxes prune the n^2/2 pairs
first, then the orientation tests run only on the surviving pairs. A frame of
n = 500 edges costs a few milliseconds.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ORIENTATION_TOL", "crossing_pairs", "self_intersections"]

#: An orientation (a cross product) smaller than this fraction of the squared
#: frame size counts as zero: the point is on the line.
ORIENTATION_TOL = 1e-12
#: Pairs tested per block (rows x n), to bound memory.
_BLOCK_PAIRS = 1 << 20


def _orient(ax, ay, bx, by, px, py):
    """Cross product (b - a) x (p - a): > 0 when p is left of a -> b."""
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


def crossing_pairs(P: np.ndarray) -> np.ndarray:
    """Index pairs (i, j), i < j, of non-adjacent edges of polygon ``P`` that meet.

    Parameters
    ----------
    P : (n, 2) array
        Vertices, closed implicitly.

    Returns
    -------
    (m, 2) int array

    Examples
    --------
    >>> bowtie = np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float)
    >>> crossing_pairs(bowtie).tolist()
    [[0, 2]]
    """
    P = np.asarray(P, dtype=np.float64)
    n = len(P)
    if n < 4:
        return np.empty((0, 2), dtype=np.int64)
    A = P
    B = np.roll(P, -1, axis=0)
    x0, x1 = np.minimum(A[:, 0], B[:, 0]), np.maximum(A[:, 0], B[:, 0])
    y0, y1 = np.minimum(A[:, 1], B[:, 1]), np.maximum(A[:, 1], B[:, 1])
    size = max(float(np.ptp(P[:, 0])), float(np.ptp(P[:, 1])), 1e-300)
    tol = ORIENTATION_TOL * size * size
    rows = max(1, _BLOCK_PAIRS // n)
    found = []
    for lo in range(0, n, rows):
        i = np.arange(lo, min(n, lo + rows))[:, None]
        j = np.arange(n)[None, :]
        # Non-adjacent pairs with i < j: j >= i + 2, and not (0, n-1).
        mask = (j >= i + 2) & ~((i == 0) & (j == n - 1))
        mask &= (x0[i] <= x1[j]) & (x0[j] <= x1[i]) & (y0[i] <= y1[j]) & (y0[j] <= y1[i])
        ii, jj = np.nonzero(mask)
        if ii.size == 0:
            continue
        ii = ii + lo
        ax, ay, bx, by = A[ii, 0], A[ii, 1], B[ii, 0], B[ii, 1]
        cx, cy, dx, dy = A[jj, 0], A[jj, 1], B[jj, 0], B[jj, 1]
        o1 = _orient(ax, ay, bx, by, cx, cy)
        o2 = _orient(ax, ay, bx, by, dx, dy)
        o3 = _orient(cx, cy, dx, dy, ax, ay)
        o4 = _orient(cx, cy, dx, dy, bx, by)
        # Snap near-zero orientations to zero (a point on the other edge's line).
        s1, s2, s3, s4 = (np.where(np.abs(o) <= tol, 0.0, np.sign(o)) for o in (o1, o2, o3, o4))
        hit = (s1 * s2 <= 0) & (s3 * s4 <= 0)
        found.append(np.stack([ii[hit], jj[hit]], axis=1))
    if not found:
        return np.empty((0, 2), dtype=np.int64)
    return np.concatenate(found).astype(np.int64)


def self_intersections(frames: np.ndarray) -> np.ndarray:
    """Number of meeting pairs of non-adjacent edges in each frame.

    Parameters
    ----------
    frames : (T, n, 2) or (n, 2) array

    Returns
    -------
    (T,) int array (a 0-d count for a single polygon is returned as shape (1,))

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> self_intersections(np.stack([sq, sq[[0, 2, 1, 3]]])).tolist()
    [0, 1]
    """
    frames = np.asarray(frames, dtype=np.float64)
    if frames.ndim == 2:
        frames = frames[None]
    out = np.zeros(len(frames), dtype=np.int64)
    for f, P in enumerate(frames):
        if np.all(np.isfinite(P)):
            out[f] = len(crossing_pairs(P))
        else:
            out[f] = -1  # a frame that could not be computed
    return out
