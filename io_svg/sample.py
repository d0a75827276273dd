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
from dataclasses import dataclass

import numpy as np
from svgpathtools import Arc, CubicBezier, Line, Path, QuadraticBezier

from morphcore.align import best_cyclic_shift, best_cyclic_shift_position
from morphcore.errors import InputError, LimitError
from morphcore.polygon import edge_angles, external_angles

__all__ = [
    "DEFAULT_SAMPLES",
    "MAX_SAMPLES",
    "CORNER_TOL",
    "MERGE_TOL",
    "ALIGN_MODES",
    "Curve",
    "Sampled",
    "sample_pair",
    "uniform_polygon",
]

#: Uniform samples per curve by default: smooth to the eye at icon sizes.
DEFAULT_SAMPLES = 400
#: Most uniform samples accepted (memory stays small, morphs stay fast).
MAX_SAMPLES = 200_000
#: A joint is a corner when the tangent direction jumps by more than this (radians).
CORNER_TOL = 1e-3
#: Sample parameters closer than this (fraction of the perimeter) are merged.
MERGE_TOL = 1e-6
#: Fine-table resolution: points per segment for the arc-length table.
TABLE_POINTS = 64
ALIGN_MODES = ("angle", "position", "none")
_KIND_CUBIC, _KIND_ARC = 0, 1


class Curve:
    """A closed piecewise-smooth curve, vectorised for evaluation and arc length.

    Parameters
    ----------
    path : svgpathtools.Path
        Closed; segments are Line, QuadraticBezier, CubicBezier or Arc.
    """

    def __init__(self, path: Path) -> None:
        segs = [s for s in path]
        m = len(segs)
        if m == 0:
            raise InputError("empty path: expected at least one segment")
        self.m = m
        self.kind = np.zeros(m, dtype=np.int8)
        self.ctrl = np.zeros((m, 4), dtype=np.complex128)
        self.arc = np.zeros((m, 6))  # cx, cy, rx, ry, rotation, theta; delta in arc_delta
        self.arc_delta = np.zeros(m)
        for i, s in enumerate(segs):
            if isinstance(s, Arc):
                self.kind[i] = _KIND_ARC
                c = s.center
                self.arc[i] = (c.real, c.imag, s.radius.real, s.radius.imag, math.radians(s.rotation),
                               math.radians(s.theta))
                self.arc_delta[i] = math.radians(s.delta)
            elif isinstance(s, CubicBezier):
                self.ctrl[i] = (s.start, s.control1, s.control2, s.end)
            elif isinstance(s, QuadraticBezier):
                p0, c, p1 = s.start, s.control, s.end
                self.ctrl[i] = (p0, p0 + 2 / 3 * (c - p0), p1 + 2 / 3 * (c - p1), p1)
            elif isinstance(s, Line):
                p0, p1 = s.start, s.end
                self.ctrl[i] = (p0, p0 + (p1 - p0) / 3, p0 + 2 * (p1 - p0) / 3, p1)
            else:  # pragma: no cover - svgpathtools has no other segment types
                raise InputError(f"unsupported segment type {type(s).__name__}")
        K = int(max(8, min(TABLE_POINTS, 2_000_000 // m)))
        t = np.linspace(0.0, 1.0, K + 1)
        seg = np.repeat(np.arange(m), K)
        tt = np.tile(t[:-1], m)
        G = np.append(seg + tt, float(m))  # global parameter of every table point
        Z = self.eval(seg, tt)
        Z = np.append(Z, Z[0])  # closed: g = m is the start again
        d = np.abs(np.diff(Z))
        F = np.concatenate([[0.0], np.cumsum(d)])
        self.G, self.F = G, F
        self.table_points = Z[:-1]
        self.length = float(F[-1])
        if not (self.length > 0 and math.isfinite(self.length)):
            raise InputError("the path has zero length (a single point)")
        self.joint_s = F[::K][: m] / self.length  # normalised arc length of joint i (start of segment i)
        self.seg_s = np.append(self.joint_s, 1.0)

    # -- evaluation ------------------------------------------------------------------

    def eval(self, seg: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Complex points of segments ``seg`` at local parameters ``t``."""
        seg = np.asarray(seg)
        t = np.asarray(t, dtype=np.float64)
        out = np.empty(seg.shape, dtype=np.complex128)
        cub = self.kind[seg] == _KIND_CUBIC
        if np.any(cub):
            P = self.ctrl[seg[cub]]
            u = t[cub]
            v = 1.0 - u
            out[cub] = (v ** 3) * P[:, 0] + 3 * v * v * u * P[:, 1] + 3 * v * u * u * P[:, 2] + u ** 3 * P[:, 3]
        arc = ~cub
        if np.any(arc):
            a = self.arc[seg[arc]]
            th = a[:, 5] + t[arc] * self.arc_delta[seg[arc]]
            rot = np.exp(1j * a[:, 4])
            out[arc] = (a[:, 0] + 1j * a[:, 1]) + rot * (a[:, 2] * np.cos(th) + 1j * a[:, 3] * np.sin(th))
        return out

    def tangents(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit tangent directions (complex) at the start and end of every segment."""
        start = np.empty(self.m, dtype=np.complex128)
        end = np.empty(self.m, dtype=np.complex128)
        P = self.ctrl
        cub = self.kind == _KIND_CUBIC
        # A Bezier whose first control point coincides with its end point starts in
        # the direction of the next distinct control point.
        d0 = P[:, 1] - P[:, 0]
        d0 = np.where(np.abs(d0) > 0, d0, P[:, 2] - P[:, 0])
        d0 = np.where(np.abs(d0) > 0, d0, P[:, 3] - P[:, 0])
        d1 = P[:, 3] - P[:, 2]
        d1 = np.where(np.abs(d1) > 0, d1, P[:, 3] - P[:, 1])
        d1 = np.where(np.abs(d1) > 0, d1, P[:, 3] - P[:, 0])
        start[cub], end[cub] = d0[cub], d1[cub]
        arc = ~cub
        if np.any(arc):
            a = self.arc[arc]
            sgn = np.sign(self.arc_delta[arc])
            rot = np.exp(1j * a[:, 4])
            for th, dst in ((a[:, 5], start), (a[:, 5] + self.arc_delta[arc], end)):
                dst[arc] = sgn * rot * (-a[:, 2] * np.sin(th) + 1j * a[:, 3] * np.cos(th))
        return start / np.abs(start), end / np.abs(end)

    def corners(self) -> np.ndarray:
        """Normalised arc length of every joint where the tangent jumps by > CORNER_TOL."""
        start, end = self.tangents()
        incoming = np.roll(end, 1)  # segment i-1 arrives at joint i
        turn = np.abs(np.angle(start / incoming))
        return self.joint_s[turn > CORNER_TOL]

    def points(self, s: np.ndarray) -> np.ndarray:
        """Points at normalised arc lengths ``s`` (taken mod 1) as an (n, 2) array."""
        s = np.mod(np.asarray(s, dtype=np.float64), 1.0)
        g = np.interp(s * self.length, self.F, self.G)
        # Snap onto joints so corners are hit exactly despite rounding.
        gr = np.rint(g)
        g = np.where(np.abs(g - gr) < 1e-9, gr, g)
        seg = np.minimum(np.floor(g).astype(np.int64), self.m - 1)
        t = np.clip(g - seg, 0.0, 1.0)
        z = self.eval(seg, t)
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


def uniform_polygon(curve: Curve, n: int, offset: float = 0.0) -> np.ndarray:
    """``n`` points at uniform arc length starting at normalised arc length ``offset``."""
    return curve.points(offset + np.arange(n) / n)


def _turning(P: np.ndarray) -> int:
    return int(np.rint(external_angles(P).sum() / (2 * np.pi)))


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
    u = np.mod(u, 1.0)
    u = np.where(u > 1.0 - tol, 0.0, u) if u.size else u
    order = np.lexsort((u, priority))  # by priority, then by value
    kept: list[float] = []
    kept_arr = np.empty(0)
    for level in np.unique(priority):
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
    del order, kept
    return kept_arr


def _mapped(c0: Curve, c1: Curve, knots_u, knots_r0, knots_r1, off0: float, off1: float,
            samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sample both curves through piecewise-linear maps u -> own arc length."""
    ku = np.append(np.asarray(knots_u, float), 1.0)
    k0 = np.append(np.asarray(knots_r0, float), 1.0)
    k1 = np.append(np.asarray(knots_r1, float), 1.0)
    corner0 = np.interp(np.mod(c0.corners() - off0, 1.0), k0, ku)
    corner1 = np.interp(np.mod(c1.corners() - off1, 1.0), k1, ku)
    uni = np.arange(samples) / samples
    u = np.concatenate([ku[:-1], corner0, corner1, uni])
    prio = np.concatenate([np.zeros(len(ku) - 1), np.ones(len(corner0) + len(corner1)), np.full(samples, 2)])
    u = _merge(u, prio.astype(np.int64))
    r0 = np.interp(u, ku, k0)
    r1 = np.interp(u, ku, k1)
    return c0.points(off0 + r0), c1.points(off1 + r1), u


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


def sample_pair(
    path0: Path,
    path1: Path,
    *,
    samples: int | None = None,
    correspondence: str = "arclength",
    align: str = "angle",
    anchors0: list | None = None,
    anchors1: list | None = None,
    label: str = "target",
) -> Sampled:
    """Corresponding polygons for a source and a target closed path.

    Parameters
    ----------
    path0, path1 : svgpathtools.Path
        Closed paths (document coordinates).
    samples : int, optional
        Uniform samples N (default :data:`DEFAULT_SAMPLES`); corners come on top.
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
    N = sample_count(samples, align)
    notes: list[str] = []
    c0 = Curve(path0)
    c1 = Curve(path1)
    n_pre = max(N, 64)
    Q0 = uniform_polygon(c0, n_pre)
    Q1 = uniform_polygon(c1, n_pre)
    tau0, tau1 = _turning(Q0), _turning(Q1)
    rev = False
    if tau0 * tau1 < 0:
        path1 = path1.reversed()
        c1 = Curve(path1)
        Q1 = uniform_polygon(c1, n_pre)
        tau1 = _turning(Q1)
        rev = True
        notes.append(f"{label} is drawn in the opposite direction to the source; reversed it to match")
    if correspondence == "arclength":
        shift, k = 0.0, 0
        if align == "angle":
            d, k, _ = best_cyclic_shift(edge_angles(Q0), edge_angles(Q1), tau1)
            shift = d / n_pre
        elif align == "position":
            d, _ = best_cyclic_shift_position(Q0, Q1)
            shift = d / n_pre
        P0, P1, u = _mapped(c0, c1, [0.0], [0.0], [0.0], 0.0, shift, N)
        return Sampled(P0, P1, u, shift, rev, int(k), notes)
    if correspondence == "nodes":
        if c0.m != c1.m:
            raise InputError(
                f"nodes correspondence needs the same number of segments; the source has {c0.m} and "
                f"{label} has {c1.m}. Use --correspondence arclength"
            )
        if rev:
            notes.append(f"with {label} reversed, source segment i corresponds to its segment {c1.m}-1-i")
        ku = (c0.joint_s + c1.joint_s) / 2
        P0, P1, u = _mapped(c0, c1, ku, c0.joint_s, c1.joint_s, 0.0, 0.0, N)
        return Sampled(P0, P1, u, 0.0, rev, 0, notes)
    if correspondence == "anchors":
        ku, k0, k1, off0, off1 = _anchor_knots(c0, c1, anchors0 or [], anchors1 or [], label)
        P0, P1, u = _mapped(c0, c1, ku, k0, k1, off0, off1, N)
        return Sampled(P0, P1, u, off1, rev, 0, notes)
    raise InputError(
        f"{correspondence!r} is not a valid correspondence option, must be one of arclength, nodes, anchors"
    )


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
