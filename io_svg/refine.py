"""Adaptive refinement of corresponding polygons, every group of curves at once (SPEC 3).

A *group* is a set of K curves sampled at common parameters u in [0, 1) (a
source and its target; the inputs of a blend), each through its own
piecewise-linear map from u to its normalised arc length (a track,
:class:`io_svg.sample.Track`). Round after round, every edge (ua, ub) of a
group that misses a guarantee on one of its curves is split at its midpoint in
u, on all of them at once. An edge misses a guarantee when, on one curve,

- the angle D between the chord and the tangents under it is above
  MAX_CHORD_ANGLE or has no bound below pi/2, or the chord strays from its piece
  of curve by more than the curve's tolerance (:mod:`io_svg.chord_bounds`);
- it is next to a corner (a joint turning by theta, |theta| > CORNER_TOL) where
  the polygon's turn theta + d_in + d_out, d_in from the incoming chord to the
  arriving tangent and d_out from the leaving tangent to the outgoing chord,
  changes sign or keeps less than CORNER_SHARE of |theta| or of pi - |theta|:
  the side that strays more is split.

Each bound shrinks when its edge is split, so the refinement ends; pieces
shorter than MIN_PIECE are not split, a group is refused after REFINE_ROUNDS
rounds or beyond MAX_SAMPLED_VERTICES vertices.

Every edge of every curve of every group lives in one set of arrays: an edge
is its group, (ua, ub) and, per curve of its group, the global parameters and
points of its two ends; the new vertices and edges of all groups are evaluated
in a fixed number of numpy operations. Only split edges are bounded again (the
bounds depend on an edge's own ends), the corner checks are redone every round.
Edges are nodes of binary trees (a split edge's halves are its children), and
the evaluation runs ahead of the rounds: when few edges are to be split, the
subtrees of several levels below them are evaluated at once (each numpy call
costs about as much for a few values as for hundreds), and the rounds that
follow split what they need from them, in the same order as one level at a
time. The result is, bit for bit, that of refining each group
alone with the curves' own methods (:meth:`io_svg.sample.Curve.global_params`,
:meth:`~io_svg.sample.Curve.at`): the same formulas on the same numbers; the
interpolations are numpy.interp's arithmetic on tables of several curves laid
end to end (:func:`_interp`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from morphcore.errors import InputError, LimitError, RegmorphError
from morphcore.polygon import ring_neighbours
from morphcore.tolerances import (CORNER_SHARE, CORNER_TOL, JOINT_SNAP_TOL, MAX_CHORD_ANGLE, MAX_SAMPLED_VERTICES,
                                  MIN_PIECE, REFINE_ROUNDS)

from .chord_bounds import bezier_bounds, chord_deviation, hausdorff_bound, phase, sub_pieces, tent_bound, tent_tests
from .curve_turning import concatenated, segment_points
from .seeding import seed_tables, seeded_parameters

__all__ = ["CurveSet", "refine_groups"]

#: Rounds whose edges are evaluated at once, ahead of the rounds that split them: up to
#: this many levels of every edge to split, while they number at most LOOKAHEAD_VALUES.
LOOKAHEAD_LEVELS = 5
LOOKAHEAD_VALUES = 512


@dataclass(frozen=True)
class _Tables:
    """Piecewise-linear functions x -> f of several groups laid end to end.

    ``key``: group + 1j x of every table point (numpy orders complex numbers by
    real part, then imaginary part, so one searchsorted finds x in its own
    group's table); ``lo[g]``, ``hi[g]``: the slice of group g.
    """

    key: np.ndarray
    x: np.ndarray
    f: np.ndarray
    slope: np.ndarray
    lo: np.ndarray
    hi: np.ndarray


def _tables(pairs) -> _Tables:
    """:class:`_Tables` of the (x, f) pairs of arrays, x increasing, at least two points each."""
    x = np.concatenate([np.asarray(a, dtype=np.float64) for a, _ in pairs])
    f = np.concatenate([np.asarray(b, dtype=np.float64) for _, b in pairs])
    sizes = np.array([len(a) for a, _ in pairs], dtype=np.int64)
    hi = np.cumsum(sizes)
    lo = hi - sizes
    group = np.repeat(np.arange(len(pairs), dtype=np.float64), sizes)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.append(np.diff(f) / np.diff(x), 0.0)  # across two groups: never used
    return _Tables(group + 1j * x, x, f, slope, lo, hi)


def _interp(T: _Tables, group: np.ndarray, x: np.ndarray) -> np.ndarray:
    """np.interp(x, xp, fp) with (xp, fp) the table of each value's group, bit for bit.

    numpy.interp finds j with xp[j] <= x < xp[j + 1] and returns fp[j] where
    x == xp[j], else slope[j] (x - xp[j]) + fp[j]; below the table fp[0], at or
    above its end fp[-1].
    """
    j = np.searchsorted(T.key, group + 1j * x, side="right") - 1
    lo, hi = T.lo[group], T.hi[group]
    jc = np.clip(j, lo, hi - 2)
    xj = T.x[jc]
    out = T.slope[jc] * (x - xj) + T.f[jc]
    out = np.where(xj == x, T.f[jc], out)
    return np.where(j < lo, T.f[lo], np.where(j >= hi - 1, T.f[hi - 1], out))


class CurveSet:
    """Every curve of a batch (:class:`io_svg.sample.Curve` objects): segments,
    hodographs, tangents, corner turns and arc-length tables laid end to end; curve
    ``index[id(c)]`` of the batch is ``c``."""

    def __init__(self, curves) -> None:
        self.index: dict[int, int] = {}
        unique = []
        for c in curves:
            if id(c) not in self.index:
                self.index[id(c)] = len(unique)
                unique.append(c)
        curves = unique
        self.curves = curves
        self.m = np.array([c.m for c in curves], dtype=np.int64)
        self.base = np.cumsum(self.m) - self.m
        self.S = concatenated([c.segments for c in curves])
        self.hodograph = np.concatenate([c.hodograph for c in curves])
        ends = [c.tangents() for c in curves]
        self.start = np.concatenate([a for a, _ in ends])
        self.end = np.concatenate([b for _, b in ends])
        self.turns = np.concatenate([c.turning.turns for c in curves])
        self.length = np.array([c.length for c in curves])
        self.arclength = _tables([(c.F, c.G) for c in curves])

    @cached_property
    def seed_tables(self) -> tuple:
        """io_svg.seeding's curvature tables of the curves, made when first asked for."""
        return seed_tables(self.curves)

    def global_params(self, cid: np.ndarray, s: np.ndarray) -> np.ndarray:
        """:meth:`io_svg.sample.Curve.global_params` of curves ``cid`` at ``s``."""
        laps = np.floor(s)
        g = _interp(self.arclength, cid, (s - laps) * self.length[cid])
        gr = np.rint(g)
        g = np.where(np.abs(g - gr) < JOINT_SNAP_TOL, gr, g)
        return g + laps * self.m[cid]

    def points(self, cid: np.ndarray, s: np.ndarray) -> np.ndarray:
        """:meth:`io_svg.sample.Curve.points` of curves ``cid`` at ``s`` (complex)."""
        return self.at(cid, self.global_params(cid, np.mod(s, 1.0)))

    def at(self, cid: np.ndarray, g: np.ndarray) -> np.ndarray:
        """:meth:`io_svg.sample.Curve.at` of curves ``cid`` at ``g``."""
        m = self.m[cid]
        g = np.mod(g, m)
        seg = np.minimum(np.floor(g).astype(np.int64), m - 1)
        return segment_points(self.S, self.base[cid] + seg, np.clip(g - seg, 0.0, 1.0))

    def corners(self, cid: np.ndarray, g: np.ndarray):
        """Which of the points at ``g`` are corners, and the joint (global index) of each."""
        m = self.m[cid]
        gm = np.mod(g, m)
        joint = np.flatnonzero(gm == np.rint(gm))
        j = self.base[cid[joint]] + np.rint(gm[joint]).astype(np.int64) % m[joint]
        corner = np.abs(self.turns[j]) > CORNER_TOL
        return joint[corner], j[corner]


def refine_groups(groups, curves: CurveSet | None = None) -> list:
    """Refine every group; per group the sorted parameters u, or the error that refuses it.

    Parameters
    ----------
    groups : list of (tracks, u)
        ``tracks``: the group's :class:`io_svg.sample.Track` objects (the same number in
        every group); ``u``: its initial parameters, sorted, in [0, 1).
    curves : CurveSet, optional
        Holding every track's curve (made from them when not given).

    Returns
    -------
    list
        Per group, the final parameters (sorted array) or a RegmorphError (LimitError:
        too many vertices; InputError: no convergence in REFINE_ROUNDS rounds).
    """
    K = len(groups[0][0])
    tracks = [tr for trs, _ in groups for tr in trs]
    C = CurveSet([tr.curve for tr in tracks]) if curves is None else curves
    groups = [(trs, u) for (trs, _), u in zip(groups, seeded_parameters(groups, C))]
    t_cid = np.array([C.index[id(tr.curve)] for tr in tracks], dtype=np.int64)
    t_off = np.array([tr.off for tr in tracks])
    t_eps = np.array([tr.eps for tr in tracks])
    knots = _tables([(tr.ku, tr.kr) for tr in tracks])
    # interp(u, [0, 1], [0, 1]) is u itself (slope 1): no table to look up
    plain = all(len(tr.ku) == 2 and tr.ku[0] == 0 and tr.kr[0] == 0 and tr.ku[1] == 1 and tr.kr[1] == 1
                for tr in tracks)
    kk = np.arange(K)

    # A track equal to an earlier one of its group (a part that is born or dies is sampled
    # with itself) is evaluated once: its cells copy those of the earlier track (``t_rep``).
    t_rep = _representatives(groups, K)
    t_dup = t_rep != np.arange(len(tracks))
    dups = bool(t_dup.any())

    def cells(tid: np.ndarray):
        """Flat indices of the cells of (n, K) track ids ``tid`` that are evaluated, of those
        that copy, and of the cell each of them copies."""
        t = tid.ravel()
        d = t_dup[t]
        copy = np.flatnonzero(d)
        return np.flatnonzero(~d), copy, copy + (t_rep[t[copy]] - t[copy])

    def vertices(grp: np.ndarray, u: np.ndarray):
        """(len(u), K) track ids, global parameters and points of the groups' curves at ``u``."""
        tid = grp[:, None] * K + kk
        if not dups:
            s = t_off[tid] + (u[:, None] if plain else _interp(knots, tid, u[:, None]))
            cid = t_cid[tid]
            g = C.global_params(cid, s)
            return tid, g, C.at(cid, g)
        own, copy, src = cells(tid)
        t = tid.ravel()[own]
        uo = u[own // K]
        s = t_off[t] + (uo if plain else _interp(knots, t, uo))
        cid = t_cid[t]
        g = np.empty(tid.size)
        z = np.empty(tid.size, dtype=np.complex128)
        g[own] = go = C.global_params(cid, s)
        z[own] = C.at(cid, go)
        g[copy], z[copy] = g[src], z[src]
        return tid, g.reshape(tid.shape), z.reshape(tid.shape)

    def bounds(grp, ga, gb, za, chord):
        """D and the bound failures of edges (arrays (k, K))."""
        tid = grp[:, None] * K + kk
        if not dups:
            D, bad = edge_bounds(t_cid[tid].ravel(), t_eps[tid].ravel(), ga.ravel(), gb.ravel(), za.ravel(),
                                 chord.ravel())
            return D.reshape(-1, K), bad.reshape(-1, K)
        own, copy, src = cells(tid)
        t = tid.ravel()[own]
        D = np.empty(tid.size)
        bad = np.empty(tid.size, dtype=bool)
        D[own], bad[own] = edge_bounds(t_cid[t], t_eps[t], ga.ravel()[own], gb.ravel()[own], za.ravel()[own],
                                       chord.ravel()[own])
        D[copy], bad[copy] = D[src], bad[src]
        return D.reshape(-1, K), bad.reshape(-1, K)

    def edge_bounds(cid, eps, ga, gb, za, chord):
        """D and the bound failures of edge-curves (flat arrays)."""
        pieces = sub_pieces(C.m[cid], ga, gb, C.base[cid])
        if C.S.beziers:  # no arcs: chord_bounds.bezier_bounds
            return bezier_bounds(C.S, C.hodograph, pieces, za, chord, eps, MAX_CHORD_ANGLE)
        D = chord_deviation(C.S, C.hodograph, ga, gb, chord, pieces=pieces)
        norm = np.abs(chord)
        bad, test = tent_tests(D, norm, tent_bound(norm, D), eps, MAX_CHORD_ANGLE)
        if test.any():
            near = np.flatnonzero(test)
            piece, seg, ta, tb = pieces
            keep = test[piece]
            renum = np.cumsum(test) - 1
            H = hausdorff_bound(C.S, ga[near], gb[near], za[near], chord[near], D[near],
                                pieces=(renum[piece[keep]], seg[keep], ta[keep], tb[keep]))
            bad[near] = H > eps[near]
        return D, bad

    def corners(tid: np.ndarray, g: np.ndarray):
        """C.corners of the cells, leaving out those that copy another track's (the same corners)."""
        v, j = C.corners(t_cid[tid].ravel(), g.ravel())
        if dups and v.size:
            keep = ~t_dup[tid.ravel()[v]]
            v, j = v[keep], j[keep]
        return v, j

    # Edges are nodes of binary trees (a split edge's halves are its children): (N,) group,
    # ua, ub, child (the first half; the second half follows it; -1 while not evaluated),
    # whether it may be split (longer than MIN_PIECE); (N, K), per curve of the group: ga,
    # gb, za, zb (ends), chord, D, ebad (misses a bound). The polygons are the nodes in
    # ``front``. First the initial polygons:
    sizes = np.array([len(u) for _, u in groups], dtype=np.int64)
    u = np.concatenate([np.asarray(u, dtype=np.float64) for _, u in groups])
    grp = np.repeat(np.arange(len(groups)), sizes)
    tid, g, z = vertices(grp, u)
    last = np.cumsum(sizes) - 1
    first = last + 1 - sizes
    nxt, prev = ring_neighbours(sizes)  # the vertex after each, and the edge into each
    ua, ub = u, u[nxt]
    ub[last] = 1.0
    ga, gb, za, zb = g, g[nxt], z, z[nxt]
    gb[last] = g[first] + C.m[t_cid[tid[last]]]
    chord = zb - za
    D, ebad = bounds(grp, ga, gb, za, chord)
    splittable = (ub - ua) > MIN_PIECE
    child = np.full(len(u), -1)
    front = np.arange(len(u))
    # corners: vertex v (track k) has edge v out and edge prev[v] in
    v, j = corners(tid, g)
    cv_out, cv_k = np.divmod(v, K)
    cv_in = prev[cv_out]
    cv_j = j
    # corners at midpoints not split yet: the node whose midpoint it is, its track, its joint
    pc_node, pc_k, pc_j = np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0, np.int64)

    def expand(X: np.ndarray, L: int) -> None:
        """Evaluate the subtrees of depth L under nodes ``X``: every vertex at once, then
        every edge at once; the rounds then take what they split from them."""
        nonlocal ua, ub, grp, ga, gb, za, zb, chord, D, ebad, splittable, child, pc_node, pc_k, pc_j
        n, w = len(X), 2 ** L
        U = np.empty((n, w + 1))
        U[:, 0], U[:, w] = ua[X], ub[X]
        h = w // 2
        while h:  # each midpoint from the two ends of its edge, as a round computes it
            U[:, h::2 * h] = (U[:, 0:w:2 * h] + U[:, 2 * h::2 * h]) / 2
            h //= 2
        gX = grp[X]
        tid_m, gm, zm = vertices(np.repeat(gX, w - 1), U[:, 1:w].ravel())
        Gv = np.empty((n, w + 1, K))
        Zv = np.empty((n, w + 1, K), dtype=np.complex128)
        Gv[:, 0], Gv[:, w], Gv[:, 1:w] = ga[X], gb[X], gm.reshape(n, w - 1, K)
        Zv[:, 0], Zv[:, w], Zv[:, 1:w] = za[X], zb[X], zm.reshape(n, w - 1, K)
        base = len(ua)
        starts, sizes_d = [], []
        for d in range(1, L + 1):  # level d: 2**d edges per subtree, node-major
            starts.append(base)
            sizes_d.append(n << d)
            base += n << d
        lv = lambda A, d: A[:, 0:w:w >> d].reshape((n << d,) + A.shape[2:])  # noqa: E731
        rv = lambda A, d: A[:, w >> d::w >> d].reshape((n << d,) + A.shape[2:])  # noqa: E731
        levels = range(1, L + 1)
        n_ua = np.concatenate([lv(U, d) for d in levels])
        n_ub = np.concatenate([rv(U, d) for d in levels])
        n_ga = np.concatenate([lv(Gv, d) for d in levels])
        n_gb = np.concatenate([rv(Gv, d) for d in levels])
        n_za = np.concatenate([lv(Zv, d) for d in levels])
        n_zb = np.concatenate([rv(Zv, d) for d in levels])
        n_grp = np.concatenate([np.repeat(gX, 1 << d) for d in levels])
        n_chord = n_zb - n_za
        n_D, n_bad = bounds(n_grp, n_ga, n_gb, n_za, n_chord)
        total = sum(sizes_d)
        n_child = np.full(total, -1)
        for d in range(1, L):
            o = starts[d - 1] - len(ua)
            n_child[o:o + sizes_d[d - 1]] = starts[d] + 2 * np.arange(sizes_d[d - 1])
        child[X] = starts[0] + 2 * np.arange(n)
        # corners among the new vertices: position p of subtree x is the midpoint of the
        # node at level d(p) (p's lowest set bit is 2**(L - 1 - d)), number (p - h) / 2h there
        v, j = corners(tid_m, gm)
        if v.size:
            q, k = np.divmod(v, K)
            x, p = np.divmod(q, w - 1)
            p = p + 1
            low = p & -p
            d = L - 1 - np.log2(low).astype(np.int64)
            start = np.array([0] + starts)[d]
            node = np.where(d == 0, X[x], start + (x << d) + (p - low) // (2 * low))
            pc_node, pc_k, pc_j = (np.concatenate([pc_node, node]), np.concatenate([pc_k, k]),
                                   np.concatenate([pc_j, j]))
        ua, ub = np.concatenate([ua, n_ua]), np.concatenate([ub, n_ub])
        grp = np.concatenate([grp, n_grp])
        ga, gb = np.concatenate([ga, n_ga]), np.concatenate([gb, n_gb])
        za, zb = np.concatenate([za, n_za]), np.concatenate([zb, n_zb])
        chord = np.concatenate([chord, n_chord])
        D, ebad = np.concatenate([D, n_D]), np.concatenate([ebad, n_bad])
        splittable = np.concatenate([splittable, (n_ub - n_ua) > MIN_PIECE])
        child = np.concatenate([child, n_child])

    out: list = [None] * len(groups)
    live = np.ones(len(groups), dtype=bool)
    corner_constants = None
    for _ in range(REFINE_ROUNDS):
        bad = ebad[front].any(axis=1)
        if cv_j.size:
            if corner_constants is None:
                corner_constants = _corner_constants(C, cv_j)
            mark = np.zeros(len(ua), dtype=bool)
            _corner_faults(corner_constants, chord[cv_in, cv_k], chord[cv_out, cv_k], D[cv_in, cv_k],
                           D[cv_out, cv_k], cv_in, cv_out, mark)
            bad |= mark[front]
        bad &= splittable[front]
        fgrp = grp[front]
        bad &= live[fgrp]
        counts = np.bincount(fgrp[bad], minlength=len(groups))
        live &= counts > 0  # the others are done
        if not live.any():
            break
        edges = np.bincount(fgrp, minlength=len(groups))
        for gi in np.flatnonzero(live & (edges + counts > MAX_SAMPLED_VERTICES)):
            live[gi] = False
            out[gi] = LimitError(f"sampling within the tolerance needs more than {MAX_SAMPLED_VERTICES} "
                                 f"vertices; give a coarser tolerance or --samples")
            bad &= fgrp != gi
        at = front[bad]
        if not at.size:
            continue
        need = at[child[at] < 0]
        if need.size:
            expand(need, _depth(need.size * K))
        left = child[at]
        front = np.concatenate([front[~bad], left, left + 1])
        split = np.zeros(len(ua), dtype=bool)
        split[at] = True
        o = split[cv_out]
        cv_out[o] = child[cv_out[o]]  # the first half starts where its edge did
        i = split[cv_in]
        cv_in[i] = child[cv_in[i]] + 1  # the second half ends where its edge did
        if pc_node.size:
            hit = split[pc_node]
            if hit.any():  # a midpoint on a corner (rounding): the two halves are its edges
                c = child[pc_node[hit]]
                cv_in, cv_out = np.concatenate([cv_in, c]), np.concatenate([cv_out, c + 1])
                cv_k, cv_j = np.concatenate([cv_k, pc_k[hit]]), np.concatenate([cv_j, pc_j[hit]])
                corner_constants = None
                pc_node, pc_k, pc_j = pc_node[~hit], pc_k[~hit], pc_j[~hit]
    else:
        for gi in np.flatnonzero(live):
            out[gi] = InputError(f"the curve could not be sampled in {REFINE_ROUNDS} rounds of refinement "
                                 f"(a corner or a bend too sharp to resolve); smooth it")
    fgrp = grp[front]
    order = np.lexsort((ua[front], fgrp))
    ends = np.cumsum(np.bincount(fgrp, minlength=len(groups)))
    for gi, part in enumerate(np.split(ua[front][order], ends[:-1])):
        if out[gi] is None:
            out[gi] = part
    return out


def _representatives(groups, K: int) -> np.ndarray:
    """Per track (group-major), the first track of its group that equals it (the same curve,
    start offset, tolerance and knots), else itself."""
    rep = np.arange(len(groups) * K)
    for gi, (trs, _) in enumerate(groups):
        for k in range(1, K):
            for k0 in range(k):
                a, b = trs[k], trs[k0]
                if (a.curve is b.curve and a.off == b.off and a.eps == b.eps and np.array_equal(a.ku, b.ku)
                        and np.array_equal(a.kr, b.kr)):
                    rep[gi * K + k] = rep[gi * K + k0]
                    break
    return rep


def _depth(n: int) -> int:
    """Levels to evaluate at once below ``n`` edge-curves to split: more when they are few
    (each numpy call costs the same for a few values as for hundreds)."""
    return int(np.clip(np.log2(LOOKAHEAD_VALUES / max(n, 1)), 1, LOOKAHEAD_LEVELS))


def _corner_constants(C: CurveSet, j: np.ndarray):
    """Per corner (joint ``j``): its turn theta, the arriving and the leaving tangent, and
    the share of |theta| and of pi - |theta| the polygon must keep (:func:`_corner_faults`)."""
    theta = C.turns[j]
    prev = j - 1  # the segment arriving at joint j: the curve's last one for its joint 0
    first = np.searchsorted(C.base, j, side="right") - 1
    prev = np.where(j == C.base[first], j + C.m[first] - 1, prev)
    keep = CORNER_SHARE * np.minimum(np.abs(theta), np.pi - np.abs(theta))
    return theta, C.end[prev], C.start[j], keep


def _corner_faults(constants, chord_in, chord_out, D_in, D_out, e_in, e_out, bad: np.ndarray) -> None:
    """Marks in ``bad`` the edges to split next to corners whose polygon turn lost its sign
    or its margin.

    At corner theta the polygon turns by theta + d_in + d_out exactly, d_in the angle
    from the incoming chord to the arriving tangent and d_out from the leaving tangent to
    the outgoing chord (both below pi/2 when D is bounded). It must keep the corner's
    sign and stay away from +-pi: at least CORNER_SHARE of |theta| and of pi - |theta|
    are kept. The side that strays more is split (both when they stray alike; the
    outgoing one when a bound is missing). ``constants``: :func:`_corner_constants`.
    """
    theta, arriving, leaving, keep = constants
    with np.errstate(invalid="ignore", divide="ignore"):
        d_in = phase(arriving / chord_in)
        d_out = phase(chord_out / leaving)
    turn = theta + d_in + d_out
    lost = ~(np.sign(turn) == np.sign(theta)) | ~(np.abs(turn) >= keep) | ~(np.abs(turn) <= np.pi - keep)
    lost |= ~np.isfinite(D_out) | ~np.isfinite(D_in)
    side_in = np.abs(d_in) >= 0.5 * (np.abs(d_in) + np.abs(d_out))
    side_out = np.abs(d_out) >= 0.5 * (np.abs(d_in) + np.abs(d_out))
    bad[e_out[lost & (side_out | ~side_in)]] = True
    bad[e_in[lost & side_in]] = True


def raise_first(results) -> list:
    """The results of :func:`refine_groups`, raising the first error among them."""
    for r in results:
        if isinstance(r, RegmorphError):
            raise r
    return results
