"""How far a frame's vertices keep from its edges, bounded in O(n) array passes.

:func:`io_svg.write.safe_decimals` asks, per frame and per rounding step, whether
some vertex is within a distance r of an edge that does not end at it (in all
the frame's closed polygons together). Its exact answer (a grid of every
frame's edges, :func:`io_svg.write._least_gaps`) costs a few microseconds per vertex.
:func:`block_clearance` answers most frames for every r at once from two
numbers per frame (and, for the rest, tells which blocks of vertices the grid
still has to look at):

- ``safe``: a lower bound on the distance from every vertex to every edge not
  ending at it. Three kinds of (vertex, edge) pairs cover all of them:

  1. vertex k and edge k+1, vertex k+2 and edge k (the nearest non-incident
     pairs): with the turn at k+1 at most 90 degrees the nearest point is the
     shared vertex (distance |e_k|, |e_{k+1}|), otherwise at least the
     distance to the edge's line, |e_k x e_{k+1}| / max(|e_k|, |e_{k+1}|);
  2. pairs two or more steps apart inside a chain of two consecutive blocks
     of a polygon (about sqrt(n) vertices each), by either of two arguments.
     If the chain's total turning w (bounded per vertex: |theta| <= |c| / d
     for a turn below 90 degrees, pi - |c| / (|a||b|) above, c and d the cross
     and dot products) is below pi, every edge direction is within w / 2 of
     one direction u, so along the chain the projection on u grows by at
     least (|e_i| + |e_{i+1}|) cos(w / 2) over any two edges. Otherwise with u
     the sum of the blocks' unit chords and D_k = e_k . u, it grows by at
     least D_i + D_{i+1} less the chain's negative D's (this one is blind to
     very short edges, the first to a sharp corner inside a block);
  3. blocks farther apart (or of different polygons): the gap between their
     bounding octagons (boxes in x, y, x + y and x - y).

- ``unsafe``: the squared distance of an actual pair, computed as the exact
  test computes it: vertex k and edge k+1 where the turn at k+1 is at most 90
  degrees, whose distance is the length of e_k (the test's parameter clips to
  the shared vertex, so its gap is -e_k, bit for bit). A frame with
  ``unsafe < r**2`` fails the exact test for r.

A frame with ``safe >= r`` passes it (the bound carries margins far above the
rounding of either computation); the frames in between go to the exact test.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["block_clearance"]

#: Total turning of a chain accepted by kind 2 (below pi, with room for rounding).
_TURN_LIMIT = math.pi - 1e-6
#: Fewest blocks of a polygon of more than 4 vertices.
_MIN_BLOCKS = 8
#: Relative and absolute (times the largest coordinate) margins taken off ``safe``.
_REL_MARGIN = 1e-9
_ABS_MARGIN = 1e-12
#: Coordinates up to which squares of differences stay far from overflow.
_MAX_COORDINATE = 1e150
#: Block-pair tests allowed per vertex before the bounds give up (``safe`` = 0).
_MAX_PAIRS_PER_VERTEX = 4


def block_clearance(arrays):
    """``(safe, unsafe, block_safe, block_sizes)``: per frame of the closed polygons ``arrays``
    (each ``(T, n_i, 2)``, finite) ``safe`` and ``unsafe`` as the module notes define them
    (``safe = 0`` and ``unsafe = inf`` for frames the bounds cannot help with) and, per frame and
    block of consecutive vertices (``block_sizes`` vertices each, in the order of the
    vertices of ``arrays`` one polygon after another), the least of the bounds of
    the three kinds over every (vertex, edge) pair whose vertex or edge (edge k
    from vertex k) is in the block. ``safe`` is the least over the blocks.

    A pair of a vertex and an edge not ending at it, one of them in a block
    whose ``block_safe`` is at least r, is at least r apart: an exact test for
    r needs only the vertices and edges of the other blocks. When the bounds
    cannot help, ``block_safe`` is 0 (one block per polygon)."""
    T = arrays[0].shape[0]
    sizes = [F.shape[1] for F in arrays]
    N = sum(sizes)
    safe = np.zeros(T)
    unsafe = np.full(T, np.inf)
    none = (safe, unsafe, np.zeros((T, len(sizes))), np.asarray(sizes))
    if T == 0 or N == 0:
        return none
    lay = _blocks(tuple(sizes))
    if lay.far[0].size > _MAX_PAIRS_PER_VERTEX * N:
        return none
    x, y, big = _planes(arrays)
    if not big < _MAX_COORDINATE:
        return none
    step = max(1, _CHUNK_VALUES // N)  # frames at a time: the temporaries stay in cache
    with np.errstate(all="ignore"):  # a zero or subnormal edge: inf and nan, which bound nothing
        if T <= step:
            return _bounds(x, y, lay, sizes, big)
        parts = [_bounds(x[lo:lo + step], y[lo:lo + step], lay, sizes, big) for lo in range(0, T, step)]
    return (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]),
            np.concatenate([p[2] for p in parts]), parts[0][3])


def _planes(arrays):
    """The x and y planes (T, N) of the polygons ``arrays`` side by side, and the largest |coordinate|."""
    if len(arrays) > 1:
        x = np.concatenate([F[:, :, 0] for F in arrays], axis=1)
        y = np.concatenate([F[:, :, 1] for F in arrays], axis=1)
    else:
        x, y = np.ascontiguousarray(arrays[0][:, :, 0]), np.ascontiguousarray(arrays[0][:, :, 1])
    return x, y, max(float(np.abs(x).max()), float(np.abs(y).max()))


#: Vertices (frames x vertices) that :func:`_bounds` works on at a time.
_CHUNK_VALUES = 1 << 15


def _turns(dot, cross, L, Ln):
    """An upper bound on the turn at each corner from its edges' dot and absolute cross products
    (and their lengths ``L``, ``Ln``): at most the angle, capped at pi / 2 where it is acute."""
    return np.where(dot > 0, np.minimum(cross / dot, 0.5 * np.pi), np.pi - cross / (L * Ln))


def _with_margin(v, big):
    """Clearances ``v`` less the rounding margins (:data:`_REL_MARGIN`, :data:`_ABS_MARGIN`
    times the largest coordinate ``big``), never below zero."""
    return np.maximum(v * (1.0 - _REL_MARGIN) - _ABS_MARGIN * big, 0.0)


def _corners(x, y, offs, sizes):
    """The edges (``ex``, ``ey``, lengths ``L``, the next edge's ``Ln``), the dot and absolute
    cross products of each edge and the next (``dot``, ``cross``), ``unsafe`` (module notes)
    and kind 1 per corner k + 1 (its pairs: vertex k and edge k + 1, vertex k + 2 and edge k)
    of the vertex planes ``x``, ``y`` (T, N) of polygons of ``sizes`` vertices (``offs``)."""
    ex, ey = _shifted_minus(x, offs), _shifted_minus(y, offs)  # edge k = p_{k+1} - p_k
    L2 = ex * ex
    L2 += ey * ey
    L = np.sqrt(L2)
    exn, eyn, Ln = _shifted(ex, offs), _shifted(ey, offs), _shifted(L, offs)  # edge k+1
    dot = ex * exn
    dot += ey * eyn
    acute = dot >= 0
    # The exact test's value for vertex k and edge k+1 where the turn at k+1 is at most 90 degrees.
    if min(sizes) < 3:  # in a polygon of 1 or 2 vertices, edge k+1 ends at vertex k
        acute[:, np.repeat(np.asarray(sizes) < 3, sizes)] = False
    unsafe = np.where(acute, L2, np.inf).min(axis=1)
    # 1. The nearest non-incident pairs.
    cross = ex * eyn
    cross -= ey * exn
    np.abs(cross, out=cross)
    local = np.where(acute, np.minimum(L, Ln), cross / np.maximum(L, Ln))  # per corner k + 1
    return ex, ey, L, Ln, dot, cross, unsafe, local


def _bounds(x, y, lay, sizes, big):
    """:func:`block_clearance` of the vertex planes ``x``, ``y`` (T, N)."""
    ex, ey, L, Ln, dot, cross, unsafe, local = _corners(x, y, lay.offs, sizes)
    bound = local.min(axis=1)
    # Its pairs (vertex k, edge k + 1; vertex k + 2, edge k) touch the blocks of k, k + 1 and k + 2.
    local = np.minimum(local, _shifted(local, lay.offs, -1))
    local = np.minimum(local, _shifted(local, lay.offs, -1))
    per_block = np.minimum.reduceat(local, lay.starts, axis=1)
    del local
    # 2. Chains of two blocks: each edge direction within w / 2 of one direction u,
    # w the chain's turning, or else monotone along the blocks' chords.
    if lay.union_first.size:
        turn = _turns(dot, cross, L, Ln)
        del cross, dot
        L += Ln  # |e_k| + |e_{k+1}|
        chain = _turn_bounds(turn, L, lay)
        del turn, L
        redo = np.flatnonzero((chain == 0).any(axis=1))  # frames with a chain the turning cannot bound
        if redo.size:
            f = redo if redo.size < x.shape[0] else slice(None)
            chain[f] = np.maximum(chain[f], _chord_bounds(x[f], y[f], ex[f], ey[f], lay))
        bound = np.minimum(bound, chain.min(axis=1))
        inf = np.full((chain.shape[0], 1), np.inf)
        chain = np.concatenate([chain, inf], axis=1)  # column -1: no chain
        per_block = np.minimum(per_block, np.minimum(chain[:, lay.chain_as_first], chain[:, lay.chain_as_second]))
        del chain
    # 3. Far blocks: the gap between their bounding octagons.
    if lay.far[0].size:
        ends = _octagon_gaps(x, y, lay)  # per block: the least gap to a block far from it
        bound = np.minimum(bound, ends.min(axis=1))
        per_block = np.minimum(per_block, ends)
    bound[np.isnan(bound)] = 0.0
    per_block[np.isnan(per_block)] = 0.0
    safe = _with_margin(bound, big)
    block_safe = _with_margin(per_block, big)
    return safe, unsafe, block_safe, lay.block_sizes


def _turn_bounds(turn, pair_length, lay) -> np.ndarray:
    """Kind 2 by turning, per frame and chain: ``turn`` bounds |theta| at the vertex after
    each edge, ``pair_length`` is |e_k| + |e_{k+1}|."""
    a, b = lay.union_first, lay.union_second
    block_turn = np.add.reduceat(turn, lay.starts, axis=1)
    block_pair = np.minimum.reduceat(pair_length, lay.starts, axis=1)
    w = block_turn[:, a] + block_turn[:, b]  # includes the turn after b's last edge: no less
    out = np.cos(0.5 * np.minimum(w, np.pi)) * np.minimum(block_pair[:, a], block_pair[:, b])
    out[~((w < _TURN_LIMIT) & (out < np.inf))] = 0.0  # also nan (a zero edge)
    return out


def _chord_bounds(x, y, ex, ey, lay) -> np.ndarray:
    """Kind 2 along the chords, per frame and chain of two consecutive blocks (a, b).

    With u the sum of the unit chords of a and b and D_k = e_k . u, the projection
    on u grows from vertex i to any point of an edge j >= i + 2 of the chain by at
    least D_i + D_{i+1} less the chain's negative D's (and likewise backwards), so
    that distance is at least (min_k (D_k + D_{k+1}) + sum_k min(D_k, 0)) / |u|
    over the chain's consecutive edges k, k + 1.
    """
    a, b = lay.union_first, lay.union_second  # the blocks of every chain
    cx = x[:, lay.after] - x[:, lay.starts]  # the blocks' chords
    cy = y[:, lay.after] - y[:, lay.starts]
    c = np.hypot(cx, cy)
    cx /= c
    cy /= c
    ux = cx[:, a] + cx[:, b]  # per chain
    uy = cy[:, a] + cy[:, b]
    total = np.zeros_like(ux)  # sum of min(D, 0) over the chain
    least = None  # least D_k + D_{k+1} over the chain
    ends = []
    for chain_of, own in ((lay.chain_as_first, a), (lay.chain_as_second, b)):
        # Every edge against the chain in which its block is first (then: second).
        k = np.maximum(chain_of, 0)
        D = np.repeat(ux[:, k], lay.block_sizes, axis=1)
        D *= ex
        D += np.repeat(uy[:, k], lay.block_sizes, axis=1) * ey
        total += np.add.reduceat(np.minimum(D, 0.0), lay.starts, axis=1)[:, own]
        P = _shifted(D, lay.offs)
        P += D
        P[:, lay.lasts] = np.inf  # the pair across the junction: below
        pmin = np.minimum.reduceat(P, lay.starts, axis=1)[:, own]
        least = pmin if least is None else np.minimum(least, pmin)
        ends.append(D)
    # The pair across the junction: the last edge of a and the first of b.
    least = np.minimum(least, ends[0][:, lay.lasts[a]] + ends[1][:, lay.starts[b]])
    out = (least + total) / np.hypot(ux, uy)
    out[~((out > 0) & (out < np.inf))] = 0.0  # also nan: a block whose chord is zero
    return out


def _shifted(a: np.ndarray, offs, step: int = 1) -> np.ndarray:
    """``a`` at the next vertex of each polygon (cyclic; ``step = -1``: the one before), as a new array."""
    out = np.empty_like(a)
    for lo, hi in zip(offs[:-1], offs[1:]):
        if step == 1:
            out[:, lo:hi - 1] = a[:, lo + 1:hi]
            out[:, hi - 1] = a[:, lo]
        else:
            out[:, lo + 1:hi] = a[:, lo:hi - 1]
            out[:, lo] = a[:, hi - 1]
    return out


def _shifted_minus(a: np.ndarray, offs) -> np.ndarray:
    """``a`` at the next vertex of each polygon minus ``a`` (the edges' components)."""
    out = np.empty_like(a)
    for lo, hi in zip(offs[:-1], offs[1:]):
        np.subtract(a[:, lo + 1:hi], a[:, lo:hi - 1], out=out[:, lo:hi - 1])
        np.subtract(a[:, lo], a[:, hi - 1], out=out[:, hi - 1])
    return out


@dataclass(frozen=True)
class _Layout:
    """Blocks of consecutive vertices of the polygons of one frame (global vertex indices)."""

    offs: np.ndarray  # polygon starts, and N
    starts: np.ndarray  # first vertex (and edge) of each block
    after: np.ndarray  # the vertex after its last one (cyclic in its polygon)
    lasts: np.ndarray  # its last edge
    block_sizes: np.ndarray
    union_first: np.ndarray  # the chains of two consecutive blocks (a, b)
    union_second: np.ndarray
    chain_as_first: np.ndarray  # per block: the chain it starts, or -1
    chain_as_second: np.ndarray  # per block: the chain it ends, or -1
    far: tuple  # block pairs (b, c) neither in one chain nor the same block


@functools.lru_cache(maxsize=32)
def _blocks(sizes: tuple[int, ...]) -> _Layout:
    """The blocks of polygons of ``sizes`` vertices.

    A polygon of at most 4 vertices is one block: its non-incident pairs are all
    of kind 1. A larger one gets about sqrt(n) blocks of about sqrt(n) vertices,
    at least :data:`_MIN_BLOCKS` (a chain is then at most a quarter of it).
    """
    starts, poly, first_of_poly = [], [], []
    base = 0
    for i, n in enumerate(sizes):
        nb = 1 if n <= 4 else min(n, max(_MIN_BLOCKS, int(math.ceil(n / max(8.0, math.sqrt(n))))))
        first_of_poly.append(len(starts))
        starts.extend((base + (np.arange(nb) * n) // nb).tolist())
        poly.extend([i] * nb)
        base += n
    offs = np.cumsum([0] + list(sizes))
    starts = np.asarray(starts, dtype=np.intp)
    poly = np.asarray(poly, dtype=np.intp)
    B = starts.size
    nb = np.bincount(poly, minlength=len(sizes))[poly]  # blocks of each block's polygon
    local = np.arange(B) - np.asarray(first_of_poly)[poly]
    nxt = np.where(local + 1 < nb, np.arange(B) + 1, np.arange(B) - local)  # the next block, cyclic
    after = starts[nxt]
    ends = np.append(starts[1:], offs[-1])
    lasts = ends - 1
    chained = nb > 1
    a = np.flatnonzero(chained)
    b = nxt[a]
    as_first = np.full(B, -1, dtype=np.intp)
    as_first[a] = np.arange(a.size)
    as_second = np.full(B, -1, dtype=np.intp)
    as_second[b] = np.arange(a.size)
    p, q = np.triu_indices(B, 1)
    gap = np.abs(local[p] - local[q])
    gap = np.minimum(gap, nb[p] - gap)
    far = (poly[p] != poly[q]) | (gap >= 2)
    p, q = p[far], q[far]
    return _Layout(offs, starts, after, lasts, ends - starts, a, b, as_first, as_second, (p, q))


def _octagon_gaps(x, y, lay) -> np.ndarray:
    """Per frame and block: the least gap between its bounding octagon and that of a block
    far from it (inf for a block with none).

    Each block's octagon covers its vertices and the vertex after its last one
    (so its edges too). The gaps of all block pairs of a frame are one square
    array, max over the four directions of lo_c - hi_b and of its transpose
    (no gathers of pairs), the pairs that are not far masked out; frames a few at
    a time, so that the squares stay small."""
    T = x.shape[0]
    B = lay.starts.size
    b, c = lay.far
    near = np.full((B, B), np.inf)  # added to the gaps: the pairs that are not far never count
    near[b, c] = 0.0
    near[c, b] = 0.0
    out = np.empty((T, B))
    step = max(1, _SQUARE_VALUES // (B * B))
    for lo in range(0, T, step):
        xs, ys = x[lo:lo + step], y[lo:lo + step]
        top = None
        for plane, scale in ((xs, 1.0), (ys, 1.0), (xs + ys, math.sqrt(0.5)), (xs - ys, math.sqrt(0.5))):
            tail = plane[:, lay.after]
            low = np.minimum(np.minimum.reduceat(plane, lay.starts, axis=1), tail)
            high = np.maximum(np.maximum.reduceat(plane, lay.starts, axis=1), tail)
            g = low[:, None, :] - high[:, :, None]  # [b, c]: lo_c - hi_b
            if scale != 1.0:
                g *= scale
            top = g if top is None else np.maximum(top, g, out=top)
        gaps = np.maximum(top, top.transpose(0, 2, 1))
        gaps += near  # finite gaps (coordinates below _MAX_COORDINATE): inf where not far
        out[lo:lo + step] = gaps.min(axis=2)
    return out


#: Entries of the square arrays of :func:`_octagon_gaps` (frames x blocks x blocks) at a time.
_SQUARE_VALUES = 1 << 17
