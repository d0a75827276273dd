"""Sample two closed curves into corresponding polygons (SPEC 3).

A closed svgpathtools Path becomes a :class:`Curve`: every segment as cubic
control points (lines and quadratics are degree-elevated, which is exact) or
as an elliptical arc (centre, radii, rotation, start angle theta, sweep delta),
plus a table of cumulative arc length over a fine grid of the *global
parameter* g = segment index + local t. A point at normalised arc length s is
found by one ``np.interp`` of s * length in that table, then evaluated exactly
on its segment; everything is vectorised, with no per-sample call into
svgpathtools.

All three correspondence modes are one construction: a common parameter
u in [0, 1) and, for each curve, a piecewise-linear map from u to its own
normalised arc length (measured from an offset, the curve's start point):

- arclength: u = s on both, the target's offset chosen by ``--align``;
- nodes: knots at the segment joints (segment i <-> segment i);
- anchors: knots at the named anchors.

The polygon vertices are N uniform values of u plus every knot and every
corner of either curve (joints where the tangent turns by more than
:data:`CORNER_TOL`), mapped into u.
"""

from __future__ import annotations

import math
from bisect import bisect_left
from dataclasses import dataclass

import numpy as np
from svgpathtools import Path

from morphcore.align import best_cyclic_shift_position, best_cyclic_shifts
from morphcore.distinct import distinct
from morphcore.errors import InputError, LimitError, NotRegularError, RegmorphError
from morphcore.polygon import edge_angles, turning_numbers
from morphcore.tolerances import ARC_TABLE_POINTS, CORNER_TOL, JOINT_SNAP_TOL, MAX_SAMPLES, MERGE_TOL

from .curve_turning import (CurveTurning, Segments, concatenated, curve_turning, curve_turnings,
                            direction_hodograph, end_directions, segment_arrays, segment_points)
from .refine import CurveSet, raise_first, refine_groups

__all__ = [
    "DEFAULT_SAMPLES",
    "MAX_SAMPLES",
    "CORNER_TOL",
    "MERGE_TOL",
    "ALIGN_MODES",
    "Curve",
    "Sampled",
    "sample_pair",
    "sample_pairs",
    "uniform_polygon",
]

#: Uniform samples per curve for the start-point search (--align), whatever --samples
#: is, so that the correspondence does not depend on the sampling (SPEC 3); sampling
#: itself is adaptive by default (:data:`DEFAULT_TOLERANCE`).
DEFAULT_SAMPLES = 400
ALIGN_SAMPLES = DEFAULT_SAMPLES
#: Default Hausdorff tolerance between each curve and its polygon, relative to the
#: drawing's size: a pixel at four times the default display size
#: (io_svg.write.DISPLAY_SIZE, 400 px), so invisible even when zoomed in.
DEFAULT_TOLERANCE = 1 / (4 * 400)
#: Uniform values of u the adaptive sampling starts from besides the knots and corners
#: (none: refinement adds what the curves need, and nothing on straight runs).
BASE_SAMPLES = 0
ALIGN_MODES = ("angle", "position", "none")


class Curve:
    """A closed piecewise-smooth curve, vectorised for evaluation and arc length.

    Parameters
    ----------
    path : svgpathtools.Path
        Closed; segments are Line, QuadraticBezier, CubicBezier or Arc.
    """

    def __init__(self, path: Path, *, _segments: Segments | None = None, _table=None) -> None:
        S = segment_arrays(path) if _segments is None else _segments
        m = S.m
        self.segments = S
        self.m = m
        self.kind, self.ctrl, self.arc, self.arc_delta = S.kind, S.ctrl, S.arc, S.arc_delta
        self._turning: CurveTurning | None = None
        self._G: np.ndarray | None = None
        self._ends: tuple[np.ndarray, np.ndarray] | None = None
        K = _table_points(m)
        # the global parameter and point of every table point, Z with room for its last point
        G, Z = _table_points_of([S])[0] if _table is None else _table
        Z[-1] = Z[0]  # closed: g = m is the start again
        d = np.abs(np.diff(Z))
        F = np.empty(len(Z))
        F[0] = 0.0
        np.cumsum(d, out=F[1:])
        self.G, self.F = G, F
        self.table_points = Z[:-1]
        self.length = float(F[-1])
        if not (self.length > 0 and math.isfinite(self.length)):
            raise InputError("the path has zero length (a single point)")
        self.joint_s = F[: m * K: K] / self.length  # normalised arc length of joint i (start of segment i)
        self.seg_s = np.append(self.joint_s, 1.0)
        pts = np.concatenate([S.ctrl.reshape(-1), self.table_points])
        self.size = float(max(np.ptp(pts.real), np.ptp(pts.imag)))

    @staticmethod
    def many(paths, segments=None) -> list:
        """``Curve(p)`` of every path, the arc-length tables' points evaluated in one call
        (the same numbers); a path that is no curve gives its RegmorphError instead.
        ``segments``: the paths' segment arrays where already made (None: made here)."""
        segs: list = []
        for i, p in enumerate(paths):
            if segments is not None and segments[i] is not None:
                segs.append(segments[i])
                continue
            try:
                segs.append(segment_arrays(p))
            except RegmorphError as exc:
                segs.append(exc)
        ok = [S for S in segs if isinstance(S, Segments)]
        tables = iter(_table_points_of(ok))
        out = []
        for p, S in zip(paths, segs):
            if isinstance(S, Segments):
                try:
                    S = Curve(p, _segments=S, _table=next(tables))
                except RegmorphError as exc:
                    S = exc
            out.append(S)
        return out

    @property
    def turning(self) -> CurveTurning:
        """The exact turning number and its parts (:func:`io_svg.curve_turning.curve_turning`)."""
        if self._turning is None:
            self._turning = curve_turning(self.segments, self.hodograph, self.tangents())
        return self._turning

    @property
    def hodograph(self) -> np.ndarray:
        """Direction hodograph of every segment (:func:`io_svg.curve_turning.direction_hodograph`)."""
        if self._G is None:
            self._G = direction_hodograph(self.segments)
        return self._G

    # -- evaluation ------------------------------------------------------------------

    def eval(self, seg: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Complex points of segments ``seg`` at local parameters ``t``."""
        return segment_points(self.segments, seg, t)

    def tangents(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit tangent directions (complex) at the start and end of every segment (limit
        directions where control points coincide)."""
        if self._ends is None:
            self._ends = end_directions(self.segments, self.hodograph)
        return self._ends

    def corners(self) -> np.ndarray:
        """Normalised arc length of every joint where the tangent turns by more than CORNER_TOL."""
        return self.joint_s[np.abs(self.turning.turns) > CORNER_TOL]

    def global_params(self, s: np.ndarray) -> np.ndarray:
        """Global parameters g = segment + t of normalised arc lengths ``s``, unwrapped:
        s in [k, k + 1) gives g in [k m, (k + 1) m). Within :data:`JOINT_SNAP_TOL` of a joint, g
        is the joint exactly (corners are hit despite rounding)."""
        s = np.asarray(s, dtype=np.float64)
        laps = np.floor(s)
        g = np.interp((s - laps) * self.length, self.F, self.G)
        gr = np.rint(g)
        g = np.where(np.abs(g - gr) < JOINT_SNAP_TOL, gr, g)
        return g + laps * self.m

    def at(self, g: np.ndarray) -> np.ndarray:
        """Complex points at (unwrapped) global parameters ``g``."""
        g = np.mod(np.asarray(g, dtype=np.float64), self.m)
        seg = np.minimum(np.floor(g).astype(np.int64), self.m - 1)
        return self.eval(seg, np.clip(g - seg, 0.0, 1.0))

    def points(self, s: np.ndarray) -> np.ndarray:
        """Points at normalised arc lengths ``s`` (taken mod 1) as an (n, 2) array."""
        z = self.at(self.global_params(np.mod(np.asarray(s, dtype=np.float64), 1.0)))
        return np.column_stack([z.real, z.imag])

    def nearest_s(self, p: np.ndarray) -> float:
        """Normalised arc length of the point of the curve nearest to ``p``."""
        z = complex(p[0], p[1])
        i = int(np.argmin(np.abs(self.table_points - z)))
        # Refine between the neighbouring table points, shrinking the bracket. The
        # curve is closed: before table point 0 comes the last piece (lo < 0 wraps
        # round, points() takes s mod 1), so a point just before the start stays there.
        n = len(self.table_points)  # F has n + 1 entries, F[n] = length
        lo = self.F[i - 1] if i > 0 else self.F[n - 1] - self.length
        hi = self.F[i + 1]
        best = float(self.F[i])
        for _ in range(5):
            ell = np.linspace(lo, hi, 65)
            pts = self.points(ell / self.length)
            k = int(np.argmin(np.hypot(pts[:, 0] - p[0], pts[:, 1] - p[1])))
            best, step = float(ell[k]), (hi - lo) / 64
            lo, hi = best - step, best + step
        # a joint (corner) that is at least as near wins: anchors on corners are exact
        joints = self.points(self.joint_s)
        dj = np.hypot(joints[:, 0] - p[0], joints[:, 1] - p[1])
        bp = self.points(np.array([best / self.length]))[0]
        j = int(np.argmin(dj))
        if dj[j] <= np.hypot(bp[0] - p[0], bp[1] - p[1]) + 1e-12 * self.length:
            return float(self.joint_s[j])
        return (best / self.length) % 1.0


def _table_points(m: int) -> int:
    """Arc-length table points per segment of a curve of ``m`` segments."""
    return int(max(8, min(ARC_TABLE_POINTS, 2_000_000 // m)))


def _table_points_of(parts: list[Segments]) -> list[tuple[np.ndarray, np.ndarray]]:
    """(G, Z) of the arc-length tables of :class:`Curve` for every curve's segments: the
    global parameters and points of the table (one slot left at the end of Z), the points
    in one :func:`io_svg.curve_turning.segment_points` call (it works point by point)."""
    if not parts:
        return []
    K = np.array([_table_points(S.m) for S in parts])
    m = np.array([S.m for S in parts])
    if (K == K[0]).all():  # the usual case: one grid for all
        k = int(K[0])
        M = int(m.sum())
        tt = np.tile(np.linspace(0.0, 1.0, k + 1)[:-1], M)
        local = np.repeat(np.arange(M) - np.repeat(np.cumsum(m) - m, m), k)
        seg = np.repeat(np.arange(M), k)
    else:
        tt = np.concatenate([np.tile(np.linspace(0.0, 1.0, k + 1)[:-1], S.m) for k, S in zip(K.tolist(), parts)])
        local = np.concatenate([np.repeat(np.arange(S.m), k) for k, S in zip(K.tolist(), parts)])
        seg = np.repeat(np.arange(int(m.sum())), np.repeat(K, m))
    Z = segment_points(concatenated(parts), seg, tt)
    G = local + tt
    # per curve: its slice, with one more slot (G: the end m, Z: the start again)
    ends = np.cumsum(m * K)
    Gs = np.insert(G, ends, m.astype(np.float64))
    Zs = np.insert(Z, ends, 0j)
    cuts = ends + np.arange(1, len(ends) + 1)
    return list(zip(np.split(Gs, cuts[:-1]), np.split(Zs, cuts[:-1])))


def uniform_polygon(curve: Curve, n: int, offset: float = 0.0) -> np.ndarray:
    """``n`` points at uniform arc length starting at normalised arc length ``offset``."""
    return curve.points(offset + np.arange(n) / n)


@dataclass
class Sampled:
    """Corresponding polygons of one source/target pair.

    ``P0``, ``P1``: (n, 2) vertices; ``s``: (n,) common parameter in [0, 1);
    ``shift``: normalised arc length of the target's start point (after any
    reversal); ``reversed``: whether the target was reversed; ``k``: the 2 pi
    multiple found by the angle alignment (0 otherwise); ``notes``: messages.
    """

    P0: np.ndarray
    P1: np.ndarray
    s: np.ndarray
    shift: float
    reversed: bool
    k: int
    notes: list[str]


def _merge(u: np.ndarray, priority: np.ndarray, tol: float = MERGE_TOL) -> np.ndarray:
    """Sorted unique parameters in [0, 1), dropping values within ``tol`` (cyclically)
    of a kept value; values with the lower priority number win."""
    if u.size <= _SMALL_MERGE:
        return np.array(_merge_small(u.tolist(), priority.tolist(), tol))
    u = np.mod(u, 1.0)
    u = np.where(u > 1.0 - tol, 0.0, u) if u.size else u
    kept_arr = np.empty(0)
    for level in distinct(priority).tolist():
        cand = np.sort(u[priority == level])
        if kept_arr.size:
            idx = np.searchsorted(kept_arr, cand)
            left = kept_arr[np.clip(idx - 1, 0, kept_arr.size - 1)]
            right = kept_arr[np.clip(idx, 0, kept_arr.size - 1)]
            dist = np.minimum(np.abs(cand - left), np.abs(cand - right))
            # cyclic distance to the first and last kept values
            dist = np.minimum(dist, np.minimum(np.abs(cand - kept_arr[0] + 1), np.abs(kept_arr[-1] - cand + 1)))
            cand = cand[dist > tol]
        if cand.size:
            # thin the candidates among themselves
            keep = np.concatenate([[True], np.diff(cand) > tol])
            cand = cand[keep]
            if cand.size > 1 and cand[-1] - cand[0] > 1 - tol:
                cand = cand[:-1]
        kept_arr = np.sort(np.concatenate([kept_arr, cand]))
    return kept_arr


#: Up to this many parameters, :func:`_merge` works on Python floats (a few corners and
#: knots: numpy's per-call cost would be most of the time).
_SMALL_MERGE = 64


def _merge_small(u: list, priority: list, tol: float) -> list:
    """:func:`_merge` on Python floats: the same operations on the same numbers."""
    u = [x % 1.0 for x in u]
    top = 1.0 - tol
    u = [0.0 if x > top else x for x in u]
    kept: list[float] = []
    for level in sorted(set(priority)):
        cand = sorted(x for x, p in zip(u, priority) if p == level)
        if kept:
            first, last, n = kept[0], kept[-1], len(kept)
            keep = []
            for c in cand:
                i = bisect_left(kept, c)
                left, right = kept[min(max(i - 1, 0), n - 1)], kept[min(i, n - 1)]
                dist = min(abs(c - left), abs(c - right))
                dist = min(dist, min(abs(c - first + 1), abs(last - c + 1)))
                if dist > tol:
                    keep.append(c)
            cand = keep
        if cand:
            thin = [cand[0]]
            for a, b in zip(cand, cand[1:]):
                if b - a > tol:
                    thin.append(b)
            cand = thin
            if len(cand) > 1 and cand[-1] - cand[0] > 1 - tol:
                cand = cand[:-1]
        kept = sorted(kept + cand)
    return kept


@dataclass
class Track:
    """One curve and its piecewise-linear map from the common parameter u to its own
    normalised arc length: s(u) = off + interp(u, ku, kr) (knots end at u = 1, kr = 1).
    ``eps`` is the absolute Hausdorff tolerance (``inf``: none, only the turning
    number and the corner signs are kept)."""

    curve: Curve
    ku: np.ndarray
    kr: np.ndarray
    off: float
    eps: float

    def s(self, u: np.ndarray) -> np.ndarray:
        return self.off + np.interp(u, self.ku, self.kr)


def refine(tracks: list[Track], u: np.ndarray) -> np.ndarray:
    """Split edges (at their midpoint in u, on every curve at once) until every curve's
    polygon keeps its turning number and corner signs and stays within its tolerance
    (:func:`io_svg.refine.refine_groups`, for one group)."""
    return raise_first(refine_groups([(tracks, np.asarray(u, dtype=np.float64))]))[0]


def _tracks(c0: Curve, c1: Curve, knots_u, knots_r0, knots_r1, off0: float, off1: float,
            eps0: float = math.inf, eps1: float = math.inf) -> list[Track]:
    """Both curves' tracks: piecewise-linear maps u -> own arc length through the knots."""
    ku = np.append(np.asarray(knots_u, float), 1.0)
    return [Track(c0, ku, np.append(np.asarray(knots_r0, float), 1.0), off0, eps0),
            Track(c1, ku, np.append(np.asarray(knots_r1, float), 1.0), off1, eps1)]


def initial_parameters(tracks: list[Track], samples: int) -> np.ndarray:
    """The knots, every curve's corners (mapped into u) and ``samples`` uniform values of u."""
    ku = tracks[0].ku
    if not samples and len(ku) == 2 and ku[0] == 0 and all(len(tr.kr) == 2 and tr.kr[0] == 0 for tr in tracks):
        # knots [0, 1] on every track: interp(x, [0, 1], [0, 1]) is x itself (slope 1), so each
        # corner is (s - off) mod 1; the few values merged as Python floats (the same numbers)
        u = [0.0]
        for tr in tracks:
            u += [(x - tr.off) % 1.0 for x in tr.curve.corners().tolist()]
        return _merge(np.array(u), np.array([0] + [1] * (len(u) - 1)))
    corners = [np.interp(np.mod(tr.curve.corners() - tr.off, 1.0), tr.kr, ku) for tr in tracks]
    uni = np.arange(samples) / samples
    u = np.concatenate([ku[:-1], *corners, uni])
    prio = np.concatenate([np.zeros(len(ku) - 1), np.ones(sum(len(c) for c in corners)), np.full(samples, 2)])
    return _merge(u, prio.astype(np.int64))


def _check_kept(tracks: list[Track], polygons, taus=None) -> None:
    """The polygons' turning numbers (``taus``, when counted already) are the curves' (refine
    guarantees it; this says so)."""
    for i, (tr, P) in enumerate(zip(tracks, polygons)):
        tau = int(turning_numbers(P)) if taus is None else int(taus[i])
        if tau != tr.curve.turning.turning_number:  # pragma: no cover - a bug, never bad input
            raise RegmorphError(f"sampling changed a turning number from {tr.curve.turning.turning_number} "
                                f"to {tau}; please report this with the file")


def exact_turning(curve: Curve, name: str) -> int:
    """The curve's exact turning number; a cusp is a NotRegularError saying which curve."""
    try:
        return curve.turning.turning_number
    except NotRegularError as exc:
        raise NotRegularError(f"{name} is not regular: {exc.message}") from None


def _tolerances(curves, samples, tolerance, sizes) -> list[float]:
    """Absolute Hausdorff tolerance per curve: ``inf`` for a fixed count (``samples``)."""
    if samples is not None:
        return [math.inf] * len(curves)
    tol = DEFAULT_TOLERANCE if tolerance is None else float(tolerance)
    if not (tol > 0 and math.isfinite(tol)):
        raise InputError(f"tolerance should be a positive number, not {tolerance!r}")
    sizes = [c.size for c in curves] if sizes is None else sizes
    return [tol * float(z) for z in sizes]


def sample_count(samples: int | None, align: str) -> int:
    """The number of uniform samples to use, with ``samples`` and ``align`` checked."""
    N = DEFAULT_SAMPLES if samples is None else int(samples)
    if N < 3:
        raise InputError(f"samples should be at least 3, not {N}")
    if N > MAX_SAMPLES:
        raise LimitError(f"samples={N} is above the limit of {MAX_SAMPLES}")
    if align not in ALIGN_MODES:
        raise InputError(f"{align!r} is not a valid align option, must be one of {', '.join(ALIGN_MODES)}")
    return N


def base_samples(samples: int | None, align: str) -> int:
    """Uniform samples the refinement starts from: ``samples``, or :data:`BASE_SAMPLES`
    when it is None; ``samples`` and ``align`` checked (:func:`sample_count`)."""
    N = sample_count(samples, align)
    return N if samples is not None else BASE_SAMPLES


def sample_pair(
    path0: Path,
    path1: Path,
    *,
    samples: int | None = None,
    tolerance: float | None = None,
    sizes: tuple[float, float] | None = None,
    correspondence: str = "arclength",
    align: str = "angle",
    anchors0: list | None = None,
    anchors1: list | None = None,
    label: str = "target",
) -> Sampled:
    """Corresponding polygons for a source and a target closed path.

    Both polygons have their curve's exact turning number and keep the sign of
    every corner's turn (:func:`refine`), whatever ``samples`` is.

    Parameters
    ----------
    path0, path1 : svgpathtools.Path
        Closed paths (document coordinates).
    samples : int, optional
        A fixed count: N uniform values of the common parameter, the corners of both
        curves and the vertices that the turning number and the corner signs need.
        By default (None) the sampling is adaptive instead: each polygon stays within
        ``tolerance`` of its curve, with vertices where the curves bend and few on
        straight runs.
    tolerance : float, optional
        Hausdorff tolerance relative to the drawing's size (default
        :data:`DEFAULT_TOLERANCE`); used when ``samples`` is None.
    sizes : (float, float), optional
        Sizes of the source's and the target's drawings (default: each curve's own).
    correspondence : {"arclength", "nodes", "anchors"}
    align : {"angle", "position", "none"}
        Start point search for ``arclength``.
    anchors0, anchors1 : list of (name, (x, y)) pairs
        Anchors of source and target, for ``anchors``.
    label : str
        Name of the pair in notes and errors.

    Returns
    -------
    Sampled
    """
    plan = _plan(path0, path1, samples=samples, tolerance=tolerance, sizes=sizes, correspondence=correspondence,
                 align=align, anchors0=anchors0, anchors1=anchors1, label=label)
    return _finish(plan, refine(plan.tracks, plan.u))


def sample_pairs(jobs: list[dict]) -> list:
    """:func:`sample_pair` of many pairs at once: the curves' exact turning numbers, one
    refinement (:func:`io_svg.refine.refine_groups`) and the polygons' points for all of
    them together, the same polygons as one call each.

    ``jobs`` are dicts of :func:`sample_pair`'s arguments (``path0``, ``path1`` and
    any keywords). Returns per job its :class:`Sampled`, or the RegmorphError that
    :func:`sample_pair` would raise for it.
    """
    curves = _curves(jobs)
    setups = []
    for job in jobs:
        try:
            setups.append(_setup(**job, curves=curves))
        except RegmorphError as exc:
            setups.append(exc)
    made = [c for x in setups if isinstance(x, _Plan) for c in (x.tracks[0].curve, x.tracks[1].curve)]
    made += [c for x in setups if isinstance(x, _Align) for c in (x.c0, x.c1)]
    if not made:
        return setups
    C = CurveSet(made)
    aligned = iter(_aligned([x for x in setups if isinstance(x, _Align)], C))
    plans = [next(aligned) if isinstance(x, _Align) else x for x in setups]
    live = [p for p in plans if isinstance(p, _Plan)]
    refined = refine_groups([(p.tracks, p.u) for p in live], C)
    done = [(p, u) for p, u in zip(live, refined) if not isinstance(u, RegmorphError)]
    polygons = iter(_polygons(C, done))
    results = iter(refined)
    out = []
    for p in plans:
        if isinstance(p, _Plan):
            u = next(results)
            if not isinstance(u, RegmorphError):
                try:
                    u = _finish(p, u, next(polygons))
                except RegmorphError as exc:
                    u = exc
            p = u
        out.append(p)
    return out


def _curves(jobs: list[dict]) -> dict:
    """Curve of every path of the jobs (by id), with their exact turning numbers computed
    together (:func:`io_svg.curve_turning.curve_turnings`). A path that is no curve is left
    out, and so are the turning numbers when one curve is not regular: :func:`_plan` meets
    the problem again and reports it in its turn."""
    from .filecache import cached_curves  # a batch worker keeps the curves of earlier jobs

    paths = {id(p): p for job in jobs for p in (job["path0"], job["path1"])}
    return {k: c for k, c in zip(paths, cached_curves(list(paths.values()), _new_curves)) if isinstance(c, Curve)}


def _new_curves(paths: list, segments=None) -> list:
    """Curve.many of ``paths``, with the exact turning numbers of its curves (see :func:`_curves`)."""
    made = Curve.many(paths, segments)
    ok = [c for c in made if isinstance(c, Curve)]
    found = curve_turnings([c.segments for c in ok]) if ok else None
    for c, (turning, G, ends) in zip(ok, found or []):
        c._turning, c._G, c._ends = turning, G, ends
    return made


def _polygons(C, done) -> list:
    """The (P0, P1) of every refined plan: points at s(u) of both tracks, all at once; and
    the turning numbers of both polygons."""
    if not done:
        return []
    tracks = [(tr, u) for p, u in done for tr in p.tracks]
    s = np.concatenate([tr.s(u) for tr, u in tracks])
    sizes = np.array([len(u) for _, u in tracks], dtype=np.int64)
    cid = np.repeat(np.array([C.index[id(tr.curve)] for tr, _ in tracks], dtype=np.int64), sizes)
    z = C.points(cid, s)
    XY = np.column_stack([z.real, z.imag])
    taus = turning_numbers(XY, sizes).tolist()
    P = np.split(XY, np.cumsum(sizes)[:-1])
    return [((P[2 * k], P[2 * k + 1]), (taus[2 * k], taus[2 * k + 1])) for k in range(len(done))]


@dataclass
class _Plan:
    """A pair ready to refine: its tracks, initial parameters and what Sampled reports."""

    tracks: list[Track]
    u: np.ndarray
    shift: float
    reversed: bool
    k: int
    notes: list[str]


def _finish(plan: _Plan, u: np.ndarray, polygons=None) -> Sampled:
    """The polygons at the refined parameters ``u`` (``polygons``: with their turning
    numbers, :func:`_polygons`, when computed already)."""
    if polygons is None:
        P0, P1 = (tr.curve.points(tr.s(u)) for tr in plan.tracks)
        taus = None
    else:
        (P0, P1), taus = polygons
    _check_kept(plan.tracks, (P0, P1), taus)
    return Sampled(P0, P1, u, plan.shift, plan.reversed, plan.k, plan.notes)


def _plan(path0, path1, **kwargs) -> _Plan:
    """Everything :func:`sample_pair` does before the refinement (keywords as it takes, and
    ``curves``: Curve objects of the paths by id, :func:`_curves`, where made already)."""
    setup = _setup(path0, path1, **kwargs)
    return _aligned([setup])[0] if isinstance(setup, _Align) else setup


@dataclass
class _Align:
    """A pair of the arclength correspondence whose start point is still to be found
    (``align`` "angle" or "position"): what :func:`_aligned` needs to finish its plan."""

    c0: Curve
    c1: Curve
    tau1: int
    align: str
    N: int
    eps0: float
    eps1: float
    rev: bool
    notes: list[str]


def _setup(path0, path1, *, samples=None, tolerance=None, sizes=None, correspondence="arclength", align="angle",
           anchors0=None, anchors1=None, label="target", curves=None):
    """A pair's :class:`_Plan`, or its :class:`_Align` when its start point is still to be
    found; ``curves``: Curve objects of the paths by id (:func:`_curves`), where made already."""
    N = base_samples(samples, align)
    notes: list[str] = []
    curves = {} if curves is None else curves
    c0 = curves.get(id(path0)) or Curve(path0)
    c1 = c0 if path1 is path0 else curves.get(id(path1)) or Curve(path1)  # a part born or dying: itself twice
    tau0, tau1 = exact_turning(c0, "source"), exact_turning(c1, label)
    rev = False
    if tau0 * tau1 < 0:
        path1 = path1.reversed()
        c1 = Curve(path1)
        tau1 = c1.turning.turning_number
        rev = True
        notes.append(f"{label} is drawn in the opposite direction to the source; reversed it to match")
    eps0, eps1 = _tolerances((c0, c1), samples, tolerance, sizes)
    if correspondence == "arclength":
        if align != "none":
            return _Align(c0, c1, int(tau1), align, N, eps0, eps1, rev, notes)
        tracks = _tracks(c0, c1, [0.0], [0.0], [0.0], 0.0, 0.0, eps0, eps1)
        return _Plan(tracks, initial_parameters(tracks, N), 0.0, rev, 0, notes)
    if correspondence == "nodes":
        if c0.m != c1.m:
            raise InputError(
                f"nodes correspondence needs the same number of segments; the source has {c0.m} and "
                f"{label} has {c1.m}. Use --correspondence arclength"
            )
        if rev:
            notes.append(f"with {label} reversed, source segment i corresponds to its segment {c1.m}-1-i")
        ku = (c0.joint_s + c1.joint_s) / 2
        tracks = _tracks(c0, c1, ku, c0.joint_s, c1.joint_s, 0.0, 0.0, eps0, eps1)
        return _Plan(tracks, initial_parameters(tracks, N), 0.0, rev, 0, notes)
    if correspondence == "anchors":
        ku, k0, k1, off0, off1 = _anchor_knots(c0, c1, anchors0 or [], anchors1 or [], label)
        tracks = _tracks(c0, c1, ku, k0, k1, off0, off1, eps0, eps1)
        return _Plan(tracks, initial_parameters(tracks, N), off1, rev, 0, notes)
    raise InputError(
        f"{correspondence!r} is not a valid correspondence option, must be one of arclength, nodes, anchors"
    )


def _aligned(pending: list[_Align], C: CurveSet | None = None) -> list[_Plan]:
    """The plans of pairs whose start point is to be found, all at once: ALIGN_SAMPLES uniform
    points of every curve in one evaluation (``C``: a CurveSet holding them, else made), the
    angle searches in one :func:`morphcore.align.best_cyclic_shifts`. The same numbers as
    :func:`uniform_polygon` and :func:`morphcore.align.best_cyclic_shift` pair by pair."""
    if not pending:
        return []
    n_pre = ALIGN_SAMPLES
    C = CurveSet([c for a in pending for c in (a.c0, a.c1)]) if C is None else C
    cid = np.array([C.index[id(c)] for a in pending for c in (a.c0, a.c1)], dtype=np.int64)
    z = C.points(np.repeat(cid, n_pre), np.tile(np.arange(n_pre) / n_pre, len(cid)))
    Q = np.stack([z.real, z.imag], axis=-1).reshape(len(pending), 2, n_pre, 2)
    shifts: list[tuple[float, int]] = [(0.0, 0)] * len(pending)
    angle = [i for i, a in enumerate(pending) if a.align == "angle"]
    if angle:
        phi = edge_angles(Q[angle])  # (p, 2, n)
        found = best_cyclic_shifts(phi[:, 0], phi[:, 1], [pending[i].tau1 for i in angle])
        for i, (d, k, _) in zip(angle, found):
            shifts[i] = (d / n_pre, k)
    for i, a in enumerate(pending):
        if a.align == "position":
            d, _ = best_cyclic_shift_position(Q[i, 0], Q[i, 1])
            shifts[i] = (d / n_pre, 0)
    plans = []
    for a, (shift, k) in zip(pending, shifts):
        tracks = _tracks(a.c0, a.c1, [0.0], [0.0], [0.0], 0.0, shift, a.eps0, a.eps1)
        plans.append(_Plan(tracks, initial_parameters(tracks, a.N), shift, a.rev, int(k), a.notes))
    return plans


def _anchor_knots(c0: Curve, c1: Curve, a0: list, a1: list, label: str):
    """Knots of the anchor correspondence: anchors snapped, ordered, checked."""
    for which, anchors in (("source", a0), (label, a1)):
        seen: set[str] = set()
        for name, _ in anchors:
            if name in seen:
                raise InputError(f"{which} has two anchors named {name!r}; anchor names must be unique")
            seen.add(name)
    names0 = [n for n, _ in a0]
    names1 = {n for n, _ in a1}
    if not a0 and not a1:
        raise InputError("anchors correspondence needs data-anchor elements in both files; none were found")
    for n in names0:
        if n not in names1:
            raise InputError(f"anchor {n!r} is in the source but missing in {label}; add it or remove it")
    for n in names1:
        if n not in names0:
            raise InputError(f"anchor {n!r} is in {label} but missing in the source; add it or remove it")
    pos1 = dict((n, c1.nearest_s(np.asarray(p, float))) for n, p in a1)
    snapped = sorted(((c0.nearest_s(np.asarray(p, float)), n) for n, p in a0))
    s0 = np.array([s for s, _ in snapped])
    order = [n for _, n in snapped]
    s1 = np.array([pos1[n] for n in order])
    off0, off1 = float(s0[0]), float(s1[0])
    r0 = np.mod(s0 - off0, 1.0)
    r1 = np.mod(s1 - off1, 1.0)
    r1[0] = 0.0
    for i in range(1, len(order)):
        if not r1[i] > r1[i - 1] + MERGE_TOL:
            raise InputError(
                f"anchor {order[i]!r} is out of order: along the source the anchors run "
                f"{', '.join(order)}, but in {label} {order[i]!r} does not come after {order[i - 1]!r}"
            )
    for i in range(1, len(order)):
        if not r0[i] > r0[i - 1] + MERGE_TOL:
            raise InputError(f"anchors {order[i - 1]!r} and {order[i]!r} snap to the same point of the source")
    ku = (r0 + r1) / 2
    return ku, r0, r1, off0, off1
