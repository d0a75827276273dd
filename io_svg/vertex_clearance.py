"""How far each vertex of a frame keeps from the edges, bounded in O(n log n) array passes.

:func:`io_svg.write.safe_decimals` asks, per frame and per rounding step, whether
some vertex is within a distance r <= ``reach`` of an edge that does not end at it
(in all the frame's closed polygons together). Its exact answer (a grid of the
frame's edges, :func:`io_svg.write._least_gaps`) costs a few microseconds per vertex.
The block bounds (:func:`io_svg.clearance.block_clearance`) decide smooth frames
whole; on the frames they leave open (sharp corners, short edges: most frames of
a morph of two icons) :func:`vertex_clearance` tells which vertices the grid still
has to look at. The vertices are cut into small blocks of at most :data:`_SMALL`
consecutive vertices of a polygon (at least :data:`_MIN_SMALL` per polygon of
more than 4 vertices):

- per vertex, a lower bound on the distance between it (as a vertex, and as the
  start of edge k from vertex k) and every edge (vertex) not ending at (starting
  from) it. Three kinds of (vertex, edge) pairs cover all of them:

  1. vertex k and edge k+1, vertex k+2 and edge k (the nearest non-incident
     pairs): with the turn at k+1 at most 90 degrees the nearest point is the
     shared vertex (distance |e_k|, |e_{k+1}|), otherwise at least the
     distance to the edge's line, |e_k x e_{k+1}| / max(|e_k|, |e_{k+1}|);
  2. pairs two or more steps apart inside a chain of two consecutive small
     blocks of a polygon: if the chain's total turning w (bounded per vertex:
     |theta| <= |c| / d for a turn below 90 degrees, pi - |c| / (|a||b|) above,
     c and d the cross and dot products) is below pi, every edge direction is
     within w / 2 of one direction u, so along the chain the projection on u
     grows by at least |e| cos(w / 2) over each edge: a pair is at least
     cos(w / 2) times the two edges after the first of them apart
     (:func:`_near_pairs`);
  3. small blocks neither the same nor consecutive (or of different polygons):
     the gap between their bounding octagons (boxes in x, y, x + y and x - y),
     for the pairs whose boxes grown by ``reach`` overlap (one sort-and-sweep,
     :func:`morphcore.intersections.box_pairs_per_frame`); the others are more
     than 2 ``reach`` apart.

  ``safe``, the least over the frame's vertices.

- ``unsafe``: the squared distance of an actual pair, computed as the exact
  test computes it: vertex k and edge k+1 where the turn at k+1 is at most 90
  degrees, whose distance is the length of e_k (the test's parameter clips to
  the shared vertex, so its gap is -e_k, bit for bit). A frame with
  ``unsafe < r**2`` fails the exact test for r.

A frame with ``safe >= r`` passes it, and a vertex whose bound is at least r
needs no exact test (the bounds carry margins far above the rounding of either
computation); the other vertices of the other frames go to the exact test.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .clearance import (_CHUNK_VALUES, _MAX_COORDINATE, _TURN_LIMIT, _corners, _planes,
                        _shifted, _turns, _with_margin)

__all__ = ["vertex_clearance"]

#: Most vertices of a small block.
_SMALL = 4
#: Fewest small blocks of a polygon of more than 4 vertices (a chain is then at most
#: two fifths of it: it never closes on itself).
_MIN_SMALL = 5
#: Pairs of small blocks overlapping in x allowed per small block before the bounds give up.
_MAX_PAIRS_PER_BLOCK = 16


def vertex_clearance(arrays, reach: float):
    """``(safe, unsafe, vertex_safe)``: per frame of the closed polygons ``arrays`` (each
    ``(T, n_i, 2)``, finite) ``safe`` and ``unsafe`` as the module notes define them for
    distances up to ``reach`` and, per frame and vertex (in the order of the vertices of
    ``arrays`` one polygon after another), the bound of the module notes.

    A pair of a vertex and an edge not ending at it, one of them at (starting from) a
    vertex whose ``vertex_safe`` is at least r <= ``reach``, is at least r apart: an exact
    test for r needs only the other vertices and edges. Where the bounds cannot help,
    ``safe`` and ``vertex_safe`` are 0 and ``unsafe`` is inf."""
    T = arrays[0].shape[0]
    sizes = [F.shape[1] for F in arrays]
    N = sum(sizes)
    none = (np.zeros(T), np.full(T, np.inf), np.zeros((T, N)))
    if T == 0 or N == 0 or not reach > 0:
        return none
    lay = _small_blocks(tuple(sizes))
    x, y, big = _planes(arrays)
    if not (big < _MAX_COORDINATE and reach < _MAX_COORDINATE):
        return none
    step = max(1, _CHUNK_VALUES // N)  # frames at a time: the temporaries stay in cache
    with np.errstate(all="ignore"):  # a zero or subnormal edge: inf and nan, which bound nothing
        parts = [_bounds(x[lo:lo + step], y[lo:lo + step], lay, sizes, big, reach) for lo in range(0, T, step)]
    return tuple(np.concatenate([p[k] for p in parts]) for k in range(3))


def _bounds(x, y, lay, sizes, big, reach):
    """:func:`vertex_clearance` of the vertex planes ``x``, ``y`` (T, N)."""
    unsafe, nearest, chains, far = _kinds(x, y, lay, sizes, reach)
    local = np.minimum(nearest, chains, out=nearest)
    if far is None:  # too many boxes overlap: the bounds give up
        local[:] = 0.0
    else:
        np.minimum(local, far, out=local)
    local[np.isnan(local)] = 0.0
    vertex_safe = _with_margin(local, big)
    return vertex_safe.min(axis=1), unsafe, vertex_safe


def _kinds(x, y, lay, sizes, reach):
    """``unsafe`` and, per frame and vertex, the bounds of the three kinds of the module notes
    on the pairs of each kind it is in (inf: none; kind 3 None when the bounds give up)."""
    offs = lay.offs
    _, _, L, Ln, dot, cross, unsafe, nearest = _corners(x, y, offs, sizes)  # kind 1 per corner
    # Its pairs (vertex k, edge k + 1; vertex k + 2, edge k) touch vertices k, k + 1 and k + 2.
    nearest = np.minimum(nearest, _shifted(nearest, offs, -1))
    nearest = np.minimum(nearest, _shifted(nearest, offs, -1))
    # 2. Chains of two small blocks: each edge direction within w / 2 of one direction u.
    chains = np.full_like(nearest, np.inf)
    if lay.first.size:
        turn = _turns(dot, cross, L, Ln)
        del cross, dot
        L += Ln  # |e_k| + |e_{k+1}|
        near = _near_pairs(L, offs)
        del L
        w = np.add.reduceat(turn, lay.starts, axis=1)
        w = w[:, lay.first] + w[:, lay.second]  # includes the turn after the chain's last edge: no less
        cosine = np.cos(0.5 * np.minimum(w, np.pi))
        cosine[~(w < _TURN_LIMIT)] = 0.0  # also nan (a zero edge)
        for chain_of in (lay.vertex_first_chain, lay.vertex_second_chain):
            bound = cosine[:, np.maximum(chain_of, 0)] * near
            bound[:, chain_of < 0] = np.inf  # no chain: no pairs
            np.minimum(chains, bound, out=chains)
    # 3. Small blocks apart: their bounding octagons, or their boxes more than 2 reach apart.
    far = _far_bounds(x, y, lay, reach)
    return unsafe, nearest, chains, None if far is None else np.repeat(far, lay.sizes, axis=1)


def _near_pairs(pair_length, offs) -> np.ndarray:
    """Per vertex k, the least of |e_k| + |e_{k+1}|, |e_{k+1}| + |e_{k+2}| and |e_{k-2}| + |e_{k-1}|
    (``pair_length`` is |e_k| + |e_{k+1}|): in a chain along which the projection on u
    grows by at least |e| cos(w / 2) over each edge, vertex k and an edge j >= k + 2 are
    at least (|e_k| + |e_{k+1}|) cos(w / 2) apart, vertex k and an edge j <= k - 3 by
    (|e_{k-2}| + |e_{k-1}|) cos(w / 2), edge k and a vertex v >= k + 3 by
    (|e_{k+1}| + |e_{k+2}|) cos(w / 2), edge k and a vertex v <= k - 2 by
    (|e_{k-2}| + |e_{k-1}|) cos(w / 2): the edges between them."""
    near = np.minimum(pair_length, _shifted(pair_length, offs))  # k, k + 1
    back = _shifted(pair_length, offs, -1)
    return np.minimum(near, _shifted(back, offs, -1))  # k - 2


def _far_bounds(x, y, lay, reach) -> np.ndarray | None:
    """Per frame and small block: a bound on its pairs with small blocks neither the same
    nor consecutive (kind 3 of the module notes), or None when more than
    :data:`_MAX_PAIRS_PER_BLOCK` pairs per small block overlap in x."""
    from morphcore.intersections import box_pairs_per_frame

    T, S = x.shape[0], lay.starts.size
    h = math.sqrt(0.5)
    low, high = [], []
    for plane in (x, y, (x + y) * h, (x - y) * h):  # the octagons' four directions
        lo = plane[:, lay.members[:, 0]]  # (T, S): each small block's extent, column by column
        hi = lo.copy()
        for j in range(1, lay.members.shape[1]):
            column = plane[:, lay.members[:, j]]
            np.minimum(lo, column, out=lo)
            np.maximum(hi, column, out=hi)
        low.append(lo)
        high.append(hi)
    boxes = box_pairs_per_frame(np.stack([low[0] - reach, low[1] - reach], axis=2),
                                np.stack([high[0] + reach, high[1] + reach], axis=2),
                                limit=_MAX_PAIRS_PER_BLOCK * T * S)
    if boxes is None:
        return None
    a, b = boxes
    s, t = a % S, b % S
    apart = (lay.next_small[s] != t) & (lay.next_small[t] != s)  # consecutive ones: kind 2
    a, b, s, t = a[apart], b[apart], s[apart], t[apart]
    out = np.full(T * S, 2.0 * reach)  # boxes grown by reach that do not overlap
    if a.size:
        gap = None
        for lo, hi in zip(low, high):
            lo, hi = lo.reshape(-1), hi.reshape(-1)
            g = np.maximum(lo[b] - hi[a], lo[a] - hi[b])
            gap = g if gap is None else np.maximum(gap, g, out=gap)
        np.minimum.at(out, a, gap)
        np.minimum.at(out, b, gap)
    return out.reshape(T, S)


@dataclass(frozen=True)
class _Layout:
    """Small blocks of consecutive vertices of the polygons of one frame (global vertex indices)."""

    offs: np.ndarray  # polygon starts, and N
    starts: np.ndarray  # first vertex (and edge) of each small block
    sizes: np.ndarray
    next_small: np.ndarray  # the next small block of its polygon (cyclic; itself when alone)
    members: np.ndarray  # (S, _SMALL + 1): its vertices and the one after, padded with that one
    first: np.ndarray  # the chains of two consecutive small blocks (s, next s)
    second: np.ndarray
    vertex_first_chain: np.ndarray  # per vertex: the chain its small block starts, or -1
    vertex_second_chain: np.ndarray  # per vertex: the chain its small block ends, or -1


@functools.lru_cache(maxsize=32)
def _small_blocks(sizes: tuple[int, ...]) -> _Layout:
    """The small blocks of polygons of ``sizes`` vertices.

    A polygon of at most 4 vertices is one small block: its non-incident pairs
    are all of kind 1. A larger one gets ceil(n / 4), at least :data:`_MIN_SMALL`.
    """
    starts = []
    base = 0
    for n in sizes:
        cut = 1 if n <= _SMALL else min(n, max(_MIN_SMALL, -(-n // _SMALL)))
        starts.extend((base + (np.arange(cut) * n) // cut).tolist())
        base += n
    offs = np.cumsum([0] + list(sizes))
    starts = np.asarray(starts, dtype=np.intp)
    S = starts.size
    ends = np.append(starts[1:], offs[-1])
    sizes_ = ends - starts
    poly = np.searchsorted(offs, starts, side="right") - 1
    last_of_poly = np.append(poly[1:] != poly[:-1], True)
    nxt = np.where(last_of_poly, np.searchsorted(poly, poly), np.arange(S) + 1)  # cyclic in its polygon
    after = starts[nxt]
    col = np.arange(_SMALL + 1)
    members = np.where(col < sizes_[:, None], starts[:, None] + col, after[:, None])
    first = np.flatnonzero(nxt != np.arange(S))  # polygons of several small blocks
    second = nxt[first]
    as_first = np.full(S, -1, dtype=np.intp)
    as_first[first] = np.arange(first.size)
    as_second = np.full(S, -1, dtype=np.intp)
    as_second[second] = np.arange(first.size)
    return _Layout(offs, starts, sizes_, nxt, members, first, second, np.repeat(as_first, sizes_),
                   np.repeat(as_second, sizes_))
