"""Where the adaptive refinement starts: a predicted subdivision (SPEC 3).

:func:`io_svg.refine.refine_groups` bisects edges, in rounds, until each passes its
checks (:mod:`io_svg.chord_bounds`); started from the corners alone that takes about ten
rounds of a few hundred small numpy calls each. This module predicts, before any check,
which edges the refinement will split and splits them: the same bisection at the same
midpoints, driven by an estimate instead of the bounds, in a dozen numpy calls a level.
The prediction decides nothing: every guarantee is still the refinement's checks, and only
where it starts changes. The predicted vertices are nodes of the tree the refinement
builds, so where the prediction is short of what the checks need the refinement splits
on (a round more), and where it overshoots the polygon has the vertices it split for.

The estimate, per block of a curve (BLOCK per segment, ends on its arc-length table of
:class:`io_svg.sample.Curve`): the curvature kappa, the turn between neighbouring block
chords over their mean length (at joints, where the corners are, the turn is the
corner's and is left out). An edge of length L over a stretch of curvature kappa has a
Hausdorff bound of about kappa L^2 / 6 (a cubic piece: the hull of its control points;
an arc's own offset is kappa L^2 / 8) and a chord angle bound D of about kappa L / 2, so
it needs about L max(sqrt(kappa / (6 eps)), kappa / (2 MAX_CHORD_ANGLE)) edges: the
density times L. An edge is split when that is above SEED_MARGIN for the largest density
of a group's tracks over it (a split in u splits every curve of the group), or when it
is longer than a corner at its end allows (:func:`_corners`). Tracks without a tolerance
(a fixed ``--samples`` count) are not seeded.
"""

from __future__ import annotations

import numpy as np

from morphcore.polygon import ring_neighbours
from morphcore.tolerances import CORNER_SHARE, CORNER_TOL, MAX_CHORD_ANGLE, MIN_PIECE

from .chord_bounds import phase
from .curve_turning import KIND_ARC

__all__ = ["SEED_MARGIN", "seed_tables", "seeded_parameters"]

#: An edge is split in the prediction when its length times the largest density over it
#: (predicted edges per unit of u) is above this: above 1 leaves more to the verified
#: refinement (a round more), below 1 splits edges the refinement might keep (vertices more).
SEED_MARGIN = 1.3
#: Levels of the predicted bisection at most (the refinement goes on where it stops).
MAX_LEVELS = 40
#: Blocks per segment: the density is predicted per block.
BLOCK = 8
#: A turn between table chords below this (radians) is straight (rounding of a line's points).
STRAIGHT = 1e-9
#: Most predicted vertices in all: beyond this the prediction stops and leaves the rest to
#: the refinement, which bounds its own work (MAX_SAMPLED_VERTICES).
MAX_SEEDS = 100_000


def seed_tables(curves) -> tuple:
    """Per block of every curve (BLOCK per segment, laid end to end): its length, the
    Hausdorff factor kappa / 8 (arcs: their own offset) or kappa / 6 (cubics: their control
    points' hull), its curvature kappa, the sign of the curve's bend after its start, and
    its start's and end's normalised arc length; and each curve's first block and every
    segment's first block.

    The blocks' ends are points of the arc-length table (every ``per / BLOCK``-th), the
    curvature at each the turn between the neighbouring block chords over their mean
    length (none at joints: a corner's turn is no curvature), a block's the larger of its
    ends'."""
    pick = [np.arange(0, len(c.table_points), max(len(c.table_points) // (c.m * BLOCK), 1)) for c in curves]
    Z = np.concatenate([c.table_points[p] for c, p in zip(curves, pick)])
    s0 = np.concatenate([c.F[p] / c.length for c, p in zip(curves, pick)])
    sizes = np.array([len(p) for p in pick], dtype=np.int64)
    per = np.repeat(sizes // np.array([c.m for c in curves], dtype=np.int64), sizes)  # blocks per segment
    ends = np.cumsum(sizes)
    starts = ends - sizes
    nxt, prv = ring_neighbours(sizes)
    s1 = s0[nxt]
    s1[ends - 1] = 1.0
    d = Z[nxt] - Z
    ell = np.abs(d)
    local = np.arange(len(Z)) - np.repeat(starts, sizes)
    with np.errstate(invalid="ignore", divide="ignore"):
        bend = phase(d / d[prv])
        kappa = np.abs(bend) / (0.5 * (ell + ell[prv]))  # at block end i
    joint = local % per == 0  # block i starts a segment
    kappa = np.where(np.isfinite(kappa) & (np.abs(bend) > STRAIGHT) & ~joint, kappa, 0.0)
    bend = np.sign(bend[nxt])  # which way the curve bends after the start of block i
    kappa = np.maximum(kappa, kappa[nxt])
    length = np.repeat(np.array([c.length for c in curves]), sizes)
    arc = np.repeat(np.concatenate([c.kind for c in curves]) == KIND_ARC, per[joint])
    seg_first = np.flatnonzero(joint)
    return (s1 - s0) * length, kappa / np.where(arc, 8.0, 6.0), kappa, bend, s0, s1, starts, sizes, seg_first


def seeded_parameters(groups, C) -> list:
    """The groups' initial parameters with the predicted vertices added (sorted, in [0, 1)).

    ``groups`` as :func:`io_svg.refine.refine_groups` takes them; ``C`` the CurveSet
    holding their curves (``C.curves``, in its index order). Each group's result is what
    it would be alone.
    """
    K = len(groups[0][0])
    tracks = [tr for trs, _ in groups for tr in trs]
    t_eps = np.array([tr.eps for tr in tracks])
    seeded = np.isfinite(t_eps) & (t_eps > 0)
    if not seeded.any():
        return [u for _, u in groups]
    ell, hull, kappa, _, s0, s1, c_start, c_size, seg_first = C.seed_tables
    tid = np.flatnonzero(seeded)
    cid = np.array([C.index[id(tracks[t].curve)] for t in tid], dtype=np.int64)
    n = c_size[cid]
    rows = np.repeat(np.arange(len(tid)), n)
    idx = _spans(c_start[cid], n)
    need = ell[idx] * np.maximum(np.sqrt(hull[idx] / t_eps[tid][rows]), kappa[idx] / (2 * MAX_CHORD_ANGLE))
    off = np.array([tracks[t].off for t in tid])
    plain = np.array([len(tracks[t].ku) == 2 and tracks[t].ku[1] == 1 and tracks[t].kr[1] == 1 for t in tid])
    u0 = np.mod(s0[idx] - off[rows], 1.0)
    u1 = u0 + (s1[idx] - s0[idx])
    ok = u1 <= 1.0  # the block across the track's start is left out
    for i in np.flatnonzero(~plain).tolist():  # knots other than [0, 1]: the track's own map to u
        tr, sl = tracks[tid[i]], rows == i
        u1[sl] = np.interp(np.minimum(u1[sl], 1.0), tr.kr, tr.ku)
        u0[sl] = np.interp(u0[sl], tr.kr, tr.ku)
    ok &= (u1 > u0) & (need > 0)
    rows, u0, u1, dens = rows[ok], u0[ok], u1[ok], (need / (u1 - u0))[ok]
    if not rows.size:  # straight throughout: nothing to predict
        return [u for _, u in groups]
    order = np.lexsort((u0, rows))  # per track, by u
    rows, u0, u1, dens = rows[order], u0[order], u1[order], dens[order]
    c_rows, c_u, c_in, c_out = _corners(C, tid, cid, off, plain)
    # the pieces of u between the block ends of a group's tracks, and on each the largest
    # density of its tracks; keys group + 1j u (complex): numpy orders them by group, then
    # by u, and every comparison is exact, so each group's numbers are its own alone
    G = len(groups)
    track = tid[rows].astype(np.float64)  # group K + track of each block
    gr = tid[rows] // K
    g_all = np.concatenate([gr, gr, np.arange(G), np.arange(G)])
    u_all = np.concatenate([u0, u1, np.zeros(G), np.ones(G)])
    order = np.lexsort((u_all, g_all))
    g_all, u_all = g_all[order], u_all[order]
    first = np.append(True, (g_all[1:] != g_all[:-1]) | (u_all[1:] != u_all[:-1]))
    g_all, ku = g_all[first], u_all[first]
    keys = g_all + 1j * ku
    kg = g_all[:-1]
    mid = (ku[:-1] + ku[1:]) / 2
    t_key = track + 1j * u0  # sorted: rows run by track, then by u
    rho = np.zeros(len(mid))
    for k in range(K):  # the density of track k of each piece's group
        q = kg * K + k
        j = np.clip(np.searchsorted(t_key, q + 1j * mid, side="right") - 1, 0, len(t_key) - 1)
        hit = (track[j] == q) & (u0[j] <= mid) & (mid < u1[j])
        rho = np.maximum(rho, np.where(hit, dens[j], 0.0))
    rho = np.append(np.where(kg == g_all[1:], rho, 0.0), 0.0)  # (between groups: none)
    starts = keys[:-1]
    c_key = tid[c_rows] // K + 1j * c_u
    order = np.argsort(c_key)
    c_key, c_in, c_out = c_key[order], c_in[order], c_out[order]
    # the predicted bisection: from the initial edges, split (at the midpoint, as the
    # refinement does) every edge the density or a corner beside it says is too long
    sizes = np.array([len(u) for _, u in groups], dtype=np.int64)
    xa = np.concatenate([np.asarray(u, dtype=np.float64) for _, u in groups])
    eg = np.repeat(np.arange(G), sizes)
    last = np.cumsum(sizes) - 1
    xb = np.append(xa[1:], 1.0)
    xb[last] = 1.0
    la = _limit(c_key, c_out, eg + 1j * xa)  # the longest the edge may be for the corner at its start
    lb = _limit(c_key, c_in, eg + 1j * np.where(xb == 1.0, 0.0, xb))  # at its end
    done_a, done_g = [], []
    total = 0
    i0 = np.searchsorted(starts, eg + 1j * xa, side="right") - 1  # the pieces under each edge: i0 to i1
    i1 = np.searchsorted(starts, eg + 1j * xb, side="left") - 1
    for _ in range(MAX_LEVELS):
        top = np.maximum.reduceat(rho, np.stack([i0, np.maximum(i1, i0) + 1], axis=1).ravel())[::2]
        L = xb - xa
        split = ((L * top > SEED_MARGIN) | (L > la) | (L > lb)) & (L > MIN_PIECE)
        n = int(split.sum())
        if n < len(xa):  # the edges kept
            done_a.append(xa[~split])
            done_g.append(eg[~split])
            total += len(xa) - n
            xa, xb, eg, la, lb, i0, i1 = (x[split] for x in (xa, xb, eg, la, lb, i0, i1))
        if not n or total + 2 * n > MAX_SEEDS:
            break
        m = (xa + xb) / 2
        key = eg + 1j * m
        p = np.searchsorted(starts, key, side="right") - 1  # the piece m is in: the right half's first
        q = p - (starts[p] == key)  # the last piece starting before m: the left half's last
        inf = np.full(n, np.inf)
        xa, xb, eg = np.concatenate([xa, m]), np.concatenate([m, xb]), np.concatenate([eg, eg])
        la, lb = np.concatenate([la, inf]), np.concatenate([inf, lb])
        i0, i1 = np.concatenate([i0, p]), np.concatenate([q, i1])
    done_a.append(xa)
    done_g.append(eg)
    xa, eg = np.concatenate(done_a), np.concatenate(done_g)
    order = np.lexsort((xa, eg))
    return np.split(xa[order], np.cumsum(np.bincount(eg, minlength=G))[:-1])


def _spans(first: np.ndarray, size: np.ndarray) -> np.ndarray:
    """The indices ``first[i]`` to ``first[i] + size[i] - 1`` of every i, laid end to end."""
    return np.repeat(first - np.cumsum(size) + size, size) + np.arange(size.sum())


def _limit(keys: np.ndarray, limit: np.ndarray, at: np.ndarray) -> np.ndarray:
    """``limit`` of the corner at each ``at`` (keys sorted), inf where none is."""
    if not keys.size:
        return np.full(len(at), np.inf)
    j = np.minimum(np.searchsorted(keys, at), len(keys) - 1)
    return np.where(keys[j] == at, limit[j], np.inf)


def _corners(C, tid, cid, off, plain):
    """The corners of the seeded tracks (arclength tracks only), by track: its row, u and,
    before and after, the longest edge in u the corner's margin allows (inf: straight there).

    At a corner theta the polygon's turn is theta + d_in + d_out, each d about kappa L / 2
    for the edge of length L beside it, of the sign of the curve's bend there. It must keep
    its sign and CORNER_SHARE of min(|theta|, pi - |theta|): the sides bending as theta
    does share pi - |theta| less that, the others |theta| less that.
    """
    ell, _, kappa, bend, s0, _, c_start, c_size, seg_first = C.seed_tables
    m = C.m[cid]
    rows = np.repeat(np.arange(len(tid)), m)
    j = _spans(C.base[cid], m)
    theta = C.turns[j]
    corner = (np.abs(theta) > CORNER_TOL) & plain[rows]
    rows, j, theta = rows[corner], j[corner], theta[corner]
    c = cid[rows]
    after = seg_first[j]
    before = np.where(j == C.base[c], c_start[c] + c_size[c], after) - 1
    k_in, k_out = kappa[before], kappa[after]
    keep = CORNER_SHARE * np.minimum(np.abs(theta), np.pi - np.abs(theta))
    up_in, up_out = bend[before] * np.sign(theta) > 0, bend[after] * np.sign(theta) > 0  # towards +-pi
    n_up = (up_in & (k_in > 0)).astype(np.int64) + (up_out & (k_out > 0))
    n_down = (~up_in & (k_in > 0)).astype(np.int64) + (~up_out & (k_out > 0))
    b_up = (np.pi - np.abs(theta) - keep) / np.maximum(n_up, 1)
    b_down = (np.abs(theta) - keep) / np.maximum(n_down, 1)
    with np.errstate(divide="ignore"):
        d_in = 2 * np.where(up_in, b_up, b_down) / k_in / C.length[c]
        d_out = 2 * np.where(up_out, b_up, b_down) / k_out / C.length[c]
    return rows, np.mod(s0[after] - off[rows], 1.0), d_in, d_out
