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
points of its two ends; a round evaluates the new vertices and bounds the new
edges of all groups in a fixed number of numpy operations. Only split edges are
bounded again (the bounds depend on an edge's own ends), the corner checks are
redone every round. The result is, bit for bit, that of refining each group
alone with the curves' own methods (:meth:`io_svg.sample.Curve.global_params`,
:meth:`~io_svg.sample.Curve.at`): the same formulas on the same numbers; the
interpolations are numpy.interp's arithmetic on tables of several curves laid
end to end (:func:`_interp`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from morphcore.errors import InputError, LimitError, RegmorphError
from morphcore.tolerances import (CORNER_SHARE, CORNER_TOL, JOINT_SNAP_TOL, MAX_CHORD_ANGLE, MAX_SAMPLED_VERTICES,
                                  MIN_PIECE, REFINE_ROUNDS)

from .chord_bounds import chord_deviation, hausdorff_bound, sub_pieces
from .curve_turning import Segments, segment_points

__all__ = ["refine_groups"]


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


class _Curves:
    """Every curve of a batch: segments, hodographs, tangents, corner turns and
    arc-length tables laid end to end."""

    def __init__(self, curves) -> None:
        self.m = np.array([c.m for c in curves], dtype=np.int64)
        self.base = np.cumsum(self.m) - self.m
        S = [c.segments for c in curves]
        self.S = Segments(np.concatenate([s.kind for s in S]), np.concatenate([s.ctrl for s in S]),
                          np.concatenate([s.arc for s in S]), np.concatenate([s.arc_delta for s in S]))
        self.hodograph = np.concatenate([c.hodograph for c in curves])
        ends = [c.tangents() for c in curves]
        self.start = np.concatenate([a for a, _ in ends])
        self.end = np.concatenate([b for _, b in ends])
        self.turns = np.concatenate([c.turning.turns for c in curves])
        self.length = np.array([c.length for c in curves])
        self.arclength = _tables([(c.F, c.G) for c in curves])

    def global_params(self, cid: np.ndarray, s: np.ndarray) -> np.ndarray:
        """:meth:`io_svg.sample.Curve.global_params` of curves ``cid`` at ``s``."""
        laps = np.floor(s)
        g = _interp(self.arclength, cid, (s - laps) * self.length[cid])
        gr = np.rint(g)
        g = np.where(np.abs(g - gr) < JOINT_SNAP_TOL, gr, g)
        return g + laps * self.m[cid]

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


def refine_groups(groups) -> list:
    """Refine every group; per group the sorted parameters u, or the error that refuses it.

    Parameters
    ----------
    groups : list of (tracks, u)
        ``tracks``: the group's :class:`io_svg.sample.Track` objects (the same number in
        every group); ``u``: its initial parameters, sorted, in [0, 1).

    Returns
    -------
    list
        Per group, the final parameters (sorted array) or a RegmorphError (LimitError:
        too many vertices; InputError: no convergence in REFINE_ROUNDS rounds).
    """
    K = len(groups[0][0])
    tracks = [tr for trs, _ in groups for tr in trs]
    index: dict[int, int] = {}
    curves = []
    for tr in tracks:
        if id(tr.curve) not in index:
            index[id(tr.curve)] = len(curves)
            curves.append(tr.curve)
    C = _Curves(curves)
    t_cid = np.array([index[id(tr.curve)] for tr in tracks], dtype=np.int64)
    t_off = np.array([tr.off for tr in tracks])
    t_eps = np.array([tr.eps for tr in tracks])
    knots = _tables([(tr.ku, tr.kr) for tr in tracks])
    # interp(u, [0, 1], [0, 1]) is u itself (slope 1): no table to look up
    plain = all(len(tr.ku) == 2 and tr.ku[0] == 0 and tr.kr[0] == 0 and tr.ku[1] == 1 and tr.kr[1] == 1
                for tr in tracks)
    kk = np.arange(K)

    def vertices(grp: np.ndarray, u: np.ndarray):
        """(len(u), K) track ids, global parameters and points of the groups' curves at ``u``."""
        tid = grp[:, None] * K + kk
        uu = np.broadcast_to(u[:, None], tid.shape)
        s = t_off[tid] + (uu if plain else _interp(knots, tid, uu))
        cid = t_cid[tid]
        g = C.global_params(cid, s)
        return tid, g, C.at(cid, g)

    def bounds(grp, ga, gb, za, chord):
        """D and the bound failures of edges (arrays (k, K))."""
        cid = t_cid[grp[:, None] * K + kk].ravel()
        eps = t_eps[grp[:, None] * K + kk].ravel()
        ga, gb, za, chord = ga.ravel(), gb.ravel(), za.ravel(), chord.ravel()
        pieces = sub_pieces(C.m[cid], ga, gb, C.base[cid])
        D = chord_deviation(C.S, C.hodograph, ga, gb, chord, pieces=pieces)
        bad = D > MAX_CHORD_ANGLE
        test = ~bad & np.isfinite(eps)  # the others fail already
        if test.any():
            near = np.flatnonzero(test)
            piece, seg, ta, tb = pieces
            keep = test[piece]
            renum = np.cumsum(test) - 1
            H = hausdorff_bound(C.S, ga[near], gb[near], za[near], chord[near], D[near],
                                pieces=(renum[piece[keep]], seg[keep], ta[keep], tb[keep]))
            bad[near] = H > eps[near]
        return D.reshape(-1, K), bad.reshape(-1, K)

    # The edges of every group: (E,) group, ua, ub; (E, K), per curve of the group: ga, gb,
    # za, zb (ends), chord, D and ebad (misses a bound). First the initial polygons:
    sizes = np.array([len(u) for _, u in groups], dtype=np.int64)
    u = np.concatenate([np.asarray(u, dtype=np.float64) for _, u in groups])
    grp = np.repeat(np.arange(len(groups)), sizes)
    tid, g, z = vertices(grp, u)
    first = np.cumsum(sizes) - sizes
    nxt = np.arange(len(u)) + 1
    last = np.cumsum(sizes) - 1
    nxt[last] = first
    ua, ub = u, u[nxt]
    ub[last] = 1.0
    ga, gb, za, zb = g, g[nxt], z, z[nxt]
    gb[last] = g[first] + C.m[t_cid[tid[last]]]
    chord = zb - za
    D, ebad = bounds(grp, ga, gb, za, chord)
    prev = np.arange(len(u)) - 1  # the edge into each vertex
    prev[first] = last
    # corners: vertex v (track k) has edge v out and edge prev[v] in
    v, j = C.corners(t_cid[tid].ravel(), g.ravel())
    cv_out, cv_k = np.divmod(v, K)
    cv_in = prev[cv_out]
    cv_j = j

    out: list = [None] * len(groups)
    live = np.ones(len(groups), dtype=bool)
    for _ in range(REFINE_ROUNDS):
        bad = ebad.any(axis=1)
        if cv_j.size:
            bad |= _corner_faults(C, cv_j, chord[cv_in, cv_k], chord[cv_out, cv_k], D[cv_in, cv_k],
                                  D[cv_out, cv_k], cv_in, cv_out, len(ua))
        bad &= (ub - ua) > MIN_PIECE
        bad &= live[grp]
        counts = np.bincount(grp[bad], minlength=len(groups))
        live &= counts > 0  # the others are done
        if not live.any():
            break
        edges = np.bincount(grp, minlength=len(groups))
        for gi in np.flatnonzero(live & (edges + counts > MAX_SAMPLED_VERTICES)):
            live[gi] = False
            out[gi] = LimitError(f"sampling within the tolerance needs more than {MAX_SAMPLED_VERTICES} "
                                 f"vertices; give a coarser tolerance or --samples")
            bad &= grp != gi
        at = np.flatnonzero(bad)
        if not at.size:
            continue
        # split: the first half keeps the edge's index, the second half is appended
        um = (ua[at] + ub[at]) / 2
        tid_m, gm, zm = vertices(grp[at], um)
        E, new = len(ua), len(ua) + np.arange(at.size)
        ua = np.concatenate([ua, um])
        ub = np.concatenate([ub, ub[at]])
        ub[at] = um
        grp = np.concatenate([grp, grp[at]])
        ga = np.concatenate([ga, gm])
        gb = np.concatenate([gb, gb[at]])
        gb[at] = gm
        za = np.concatenate([za, zm])
        zb = np.concatenate([zb, zb[at]])
        zb[at] = zm
        chord = zb - za
        renum = np.arange(E)
        renum[at] = new
        cv_in = renum[cv_in]
        v, j = C.corners(t_cid[tid_m].ravel(), gm.ravel())
        if v.size:  # a midpoint on a corner (rounding): the two halves are its edges
            w, k = np.divmod(v, K)
            cv_in, cv_out = np.concatenate([cv_in, at[w]]), np.concatenate([cv_out, new[w]])
            cv_k, cv_j = np.concatenate([cv_k, k]), np.concatenate([cv_j, j])
        changed = np.concatenate([at, new])
        d, b = bounds(grp[changed], ga[changed], gb[changed], za[changed], chord[changed])
        D = np.concatenate([D, d[at.size:]])
        D[at] = d[:at.size]
        ebad = np.concatenate([ebad, b[at.size:]])
        ebad[at] = b[:at.size]
    else:
        for gi in np.flatnonzero(live):
            out[gi] = InputError(f"the curve could not be sampled in {REFINE_ROUNDS} rounds of refinement "
                                 f"(a corner or a bend too sharp to resolve); smooth it")
    order = np.lexsort((ua, grp))
    ends = np.cumsum(np.bincount(grp, minlength=len(groups)))
    for gi, part in enumerate(np.split(ua[order], ends[:-1])):
        if out[gi] is None:
            out[gi] = part
    return out


def _corner_faults(C: _Curves, j, chord_in, chord_out, D_in, D_out, e_in, e_out, E: int) -> np.ndarray:
    """(E,) edges to split next to corners whose polygon turn lost its sign or its margin.

    At corner theta (joint ``j``) the polygon turns by theta + d_in + d_out exactly,
    d_in the angle from the incoming chord to the arriving tangent and d_out from the
    leaving tangent to the outgoing chord (both below pi/2 when D is bounded). It must
    keep the corner's sign and stay away from +-pi: at least CORNER_SHARE of |theta|
    and of pi - |theta| are kept. The side that strays more is split (both when they
    stray alike; the outgoing one when a bound is missing).
    """
    theta = C.turns[j]
    prev = j - 1  # the segment arriving at joint j: the curve's last one for its joint 0
    first = np.searchsorted(C.base, j, side="right") - 1
    prev = np.where(j == C.base[first], j + C.m[first] - 1, prev)
    with np.errstate(invalid="ignore", divide="ignore"):
        d_in = np.angle(C.end[prev] / chord_in)
        d_out = np.angle(chord_out / C.start[j])
    turn = theta + d_in + d_out
    keep = CORNER_SHARE * np.minimum(np.abs(theta), np.pi - np.abs(theta))
    lost = ~(np.sign(turn) == np.sign(theta)) | ~(np.abs(turn) >= keep) | ~(np.abs(turn) <= np.pi - keep)
    lost |= ~np.isfinite(D_out) | ~np.isfinite(D_in)
    side_in = np.abs(d_in) >= 0.5 * (np.abs(d_in) + np.abs(d_out))
    side_out = np.abs(d_out) >= 0.5 * (np.abs(d_in) + np.abs(d_out))
    bad = np.zeros(E, dtype=bool)
    bad[e_out[lost & (side_out | ~side_in)]] = True
    bad[e_in[lost & side_in]] = True
    return bad


def raise_first(results) -> list:
    """The results of :func:`refine_groups`, raising the first error among them."""
    for r in results:
        if isinstance(r, RegmorphError):
            raise r
    return results
