"""The turning number of a closed SVG path, exactly, from its segments (SPEC 3, "Fidelity").

The tangent angle psi of a closed piecewise-C1 curve, followed continuously
along it, changes by

    2 pi tau = sum over segments of the sweep of psi inside the segment
             + sum over joints of the corner turn theta_i in (-pi, pi),

and tau is the turning number. Nothing here samples the curve:

- a cubic Bezier's tangent is its hodograph h(t) = B'(t), a quadratic Bezier
  with control points 3 (P1 - P0), 3 (P2 - P1), 3 (P3 - P2). When a control
  point coincides with its end point, h vanishes at that end; dividing out the
  factor t (or 1 - t) gives the *direction hodograph* g with the same directions
  on (0, 1) and the limit direction at the end (the direction the curve really
  leaves in). The sweep of g over [0, 1] is exact by subdivision: once the
  convex hull of a piece's three control points misses the origin, all of the
  piece's directions lie in an open half-plane and its sweep is the principal
  angle from its first to its last control point. A piece that keeps the
  origin in its hull down to rounding size is a point where the tangent
  vanishes inside the segment: a cusp, reported with its coordinates.
  Lines and quadratics are degree-elevated cubics (exact).
- an elliptical arc's tangent turns monotonically with the arc parameter, and
  differs from the parameter (plus pi/2) by less than pi/2, so its sweep is the
  parameter sweep delta corrected by the principal angle between its end
  tangents: exact.
- a corner turn is the principal angle between the limit directions on either
  side of a joint; one within :data:`CUSP_MARGIN` of +-pi is a cusp, an error
  naming the segment and its coordinates.

The same arrays (:class:`Segments`) serve :mod:`io_svg.sample`, which keeps
this number when it turns the curve into a polygon.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from svgpathtools import Arc, CubicBezier, Line, QuadraticBezier

from morphcore.errors import InputError, NotRegularError
from morphcore.polygon import turns_to_turning_number

__all__ = [
    "CUSP_MARGIN",
    "DEGENERATE_TOL",
    "CUSP_SPEED",
    "KIND_CUBIC",
    "KIND_ARC",
    "Segments",
    "CurveTurning",
    "segment_arrays",
    "segment_points",
    "direction_hodograph",
    "end_directions",
    "segment_sweeps",
    "corner_turns",
    "curve_turning",
    "curve_turnings",
    "concatenated",
]

#: A corner whose turn is within this many radians of +-pi is a cusp. It is wider
#: than the polygon check's margin (morphcore.polygon.CUSP_MARGIN, 1e-9): the
#: sampler must fit chords on both sides of a corner that deviate from the
#: tangents by less than what the corner leaves to pi.
CUSP_MARGIN = 1e-6
#: A hodograph control point shorter than this fraction of the segment's longest
#: one is zero (a control point on its end point, up to rounding).
DEGENERATE_TOL = 1e-12
#: Inside a Bezier, a piece of its direction hodograph whose directions still span pi/2 or
#: more (:func:`_in_quarter_plane`) while all its control points are shorter than this fraction
#: of the segment's longest is a cusp: the tangent turns round where the curve nearly stops
#: (a collinear cubic that ends where it starts reverses twice). The turn is exact, but it
#: happens within an arc length of about this fraction squared of the segment's, which no
#: polygon can follow.
CUSP_SPEED = 1e-3
#: Largest spread of directions of a hodograph piece whose sweep is taken as it is.
_SPREAD = np.pi / 2 - 1e-3
#: Subdivision depth after which a piece whose hull still holds the origin is a
#: cusp inside its segment (2**-52: the resolution of t in float64).
_MAX_DEPTH = 52
KIND_CUBIC, KIND_ARC = 0, 1


@dataclass(frozen=True)
class Segments:
    """A closed path's segments as arrays.

    ``kind[i]``: :data:`KIND_CUBIC` (lines and quadratics degree-elevated, exact) or
    :data:`KIND_ARC`; ``ctrl[i]``: the four cubic control points (complex);
    ``arc[i]``: centre x, centre y, rx, ry, rotation (rad), start angle theta (rad);
    ``arc_delta[i]``: the arc's parameter sweep (rad, signed).
    """

    kind: np.ndarray
    ctrl: np.ndarray
    arc: np.ndarray
    arc_delta: np.ndarray

    @property
    def m(self) -> int:
        return len(self.kind)

    @cached_property
    def beziers(self) -> bool:
        """No arcs: every segment is a cubic."""
        return not (self.kind == KIND_ARC).any()

    @cached_property
    def columns(self) -> tuple:
        """The four control points of every segment as four contiguous arrays."""
        return tuple(np.ascontiguousarray(self.ctrl[:, k]) for k in range(4))


def segment_arrays(path) -> Segments:
    """:class:`Segments` of an svgpathtools Path (or any iterable of its segments)."""
    segs = list(path)
    m = len(segs)
    if m == 0:
        raise InputError("empty path: expected at least one segment")
    rows = []  # the control points, as Python numbers (one array made of them at the end)
    arcs = []
    for i, s in enumerate(segs):
        if isinstance(s, CubicBezier):
            rows.append((s.start, s.control1, s.control2, s.end))
        elif isinstance(s, Line):
            p0, p1 = s.start, s.end
            rows.append((p0, p0 + (p1 - p0) / 3, p0 + 2 * (p1 - p0) / 3, p1))
        elif isinstance(s, QuadraticBezier):
            p0, c, p1 = s.start, s.control, s.end
            rows.append((p0, p0 + 2 / 3 * (c - p0), p1 + 2 / 3 * (c - p1), p1))
        elif isinstance(s, Arc):
            c = s.center
            arcs.append((i, (c.real, c.imag, s.radius.real, s.radius.imag, math.radians(s.rotation),
                             math.radians(s.theta)), math.radians(s.delta)))
            rows.append((s.start, s.start, s.end, s.end))  # for coordinates in messages
        else:  # pragma: no cover - svgpathtools has no other segment types
            raise InputError(f"unsupported segment type {type(s).__name__}")
    ctrl = np.array(rows, dtype=np.complex128)
    kind = np.zeros(m, dtype=np.int8)
    arc = np.zeros((m, 6))
    arc_delta = np.zeros(m)
    for i, row, delta in arcs:
        kind[i] = KIND_ARC
        arc[i] = row
        arc_delta[i] = delta
    return Segments(kind, ctrl, arc, arc_delta)


def segment_points(S: Segments, seg: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Complex points of segments ``seg`` (indices into ``S``) at local parameters ``t``."""
    seg = np.asarray(seg)
    t = np.asarray(t, dtype=np.float64)
    if S.beziers:  # Beziers only: the control points from contiguous columns (the same numbers)
        P0, P1, P2, P3 = S.columns
        v = 1.0 - t
        return (v ** 3) * P0[seg] + 3 * v * v * t * P1[seg] + 3 * v * t * t * P2[seg] + t ** 3 * P3[seg]
    cub = S.kind[seg] == KIND_CUBIC
    if cub.all():  # Beziers only
        P = S.ctrl[seg]
        v = 1.0 - t
        return (v ** 3) * P[..., 0] + 3 * v * v * t * P[..., 1] + 3 * v * t * t * P[..., 2] + t ** 3 * P[..., 3]
    out = np.empty(seg.shape, dtype=np.complex128)
    if np.any(cub):
        P = S.ctrl[seg[cub]]
        u = t[cub]
        v = 1.0 - u
        out[cub] = (v ** 3) * P[:, 0] + 3 * v * v * u * P[:, 1] + 3 * v * u * u * P[:, 2] + u ** 3 * P[:, 3]
    arc = ~cub
    if np.any(arc):
        a = S.arc[seg[arc]]
        th = a[:, 5] + t[arc] * S.arc_delta[seg[arc]]
        rot = np.exp(1j * a[:, 4])
        out[arc] = (a[:, 0] + 1j * a[:, 1]) + rot * (a[:, 2] * np.cos(th) + 1j * a[:, 3] * np.sin(th))
    return out


def direction_hodograph(S: Segments) -> np.ndarray:
    """(m, 3) complex: quadratic Bezier control points of each cubic's direction hodograph g.

    g(t) is B'(t) / (t^a (1 - t)^b), where a (b) counts the hodograph control
    points that vanish at the start (end); it has the tangent's direction at every
    t in (0, 1) and the limit direction at both ends. Rows of arcs are zero.
    """
    H = 3 * np.diff(S.ctrl, axis=1)  # (m, 3) hodograph control points
    scale = np.max(np.abs(H), axis=1, keepdims=True)
    H = np.where(np.abs(H) <= DEGENERATE_TOL * scale, 0, H)
    z = H == 0
    G = H.copy()
    h0, h1, h2 = H[:, 0], H[:, 1], H[:, 2]
    # Each case divides the factor out and writes the quotient as a quadratic Bezier
    # (a linear g degree-elevated: controls a, (a + b) / 2, b).
    a1 = z[:, 0] & ~z[:, 1] & ~z[:, 2]  # h = t (2 (1-t) h1 + t h2)
    G[a1] = np.column_stack([2 * h1[a1], h1[a1] + h2[a1] / 2, h2[a1]])
    b1 = ~z[:, 0] & ~z[:, 1] & z[:, 2]  # h = (1-t) ((1-t) h0 + 2 t h1)
    G[b1] = np.column_stack([h0[b1], h0[b1] / 2 + h1[b1], 2 * h1[b1]])
    a2 = z[:, 0] & z[:, 1] & ~z[:, 2]  # h = t^2 h2
    G[a2] = h2[a2, None]
    b2 = ~z[:, 0] & z[:, 1] & z[:, 2]  # h = (1-t)^2 h0
    G[b2] = h0[b2, None]
    ab = z[:, 0] & ~z[:, 1] & z[:, 2]  # h = 2 t (1-t) h1
    G[ab] = h1[ab, None]
    G[S.kind == KIND_ARC] = 0
    return G


def restrict(G: np.ndarray, ta: np.ndarray, tb: np.ndarray) -> np.ndarray:
    """(k, 3) control points of the quadratic Beziers ``G`` restricted to [ta, tb]: the
    blossoms B(ta, ta), B(ta, tb), B(tb, tb), side by side as the columns of (k, 3) arrays."""
    x, y = np.empty((2, len(ta), 3))
    x[:, :2], x[:, 2] = ta[:, None], tb
    y[:, 0], y[:, 1:] = ta, tb[:, None]
    a, b = 1 - x, 1 - y
    return a * b * G[:, 0, None] + (a * y + x * b) * G[:, 1, None] + x * y * G[:, 2, None]


def arc_direction(S: Segments, seg: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Tangent directions (complex, not normalised) of arcs ``seg`` at local parameters ``t``."""
    a = S.arc[seg]
    d = S.arc_delta[seg]
    th = a[:, 5] + t * d
    rot = np.exp(1j * a[:, 4])
    return np.sign(d) * rot * (-a[:, 2] * np.sin(th) + 1j * a[:, 3] * np.cos(th))


def arc_sweep(S: Segments, seg: np.ndarray, ta: np.ndarray, tb: np.ndarray) -> np.ndarray:
    """Exact tangent sweep of arcs ``seg`` between local parameters ta and tb.

    psi(theta) - theta - pi/2 lies in (-pi/2, pi/2) for an ellipse with positive
    radii (the tangent (-rx sin, ry cos) is in the quadrant of (-sin, cos)), so the
    sweep differs from the parameter sweep by less than pi: the principal angle
    between the end tangents, measured from the parameter sweep, fixes it.
    """
    d_theta = (tb - ta) * S.arc_delta[seg]
    ratio = arc_direction(S, seg, tb) / arc_direction(S, seg, ta)
    return d_theta + _wrap(np.angle(ratio) - d_theta)


def _wrap(x: np.ndarray) -> np.ndarray:
    """x wrapped into (-pi, pi]."""
    return np.pi - np.mod(np.pi - x, 2 * np.pi)


#: Directions no longer than this are none (end_directions): 1 / |z| overflows below about
#: 1e-308, and no drawing is measured in units that small.
_TINY = 1e-300


def end_directions(S: Segments, G: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangent directions (complex) at the start and the end of every segment.

    For a Bezier whose first control points coincide with its start, this is the
    limit direction (the first control point of the direction hodograph ``G``, computed
    when not given).
    """
    G = direction_hodograph(S) if G is None else G
    start, end = G[:, 0].copy(), G[:, 2].copy()
    arc = np.flatnonzero(S.kind == KIND_ARC)
    if arc.size:
        start[arc] = arc_direction(S, arc, np.zeros(arc.size))
        end[arc] = arc_direction(S, arc, np.ones(arc.size))
    # a direction of subnormal length (a segment 1e-320 long) is none: dividing by it overflows
    bad = np.flatnonzero(~(np.abs(start) > _TINY) | ~(np.abs(end) > _TINY))
    if bad.size:
        i = int(bad[0])
        x, y = S.ctrl[i, 0].real, S.ctrl[i, 0].imag
        raise NotRegularError(f"segment {i} at ({x:.6g}, {y:.6g}) has no direction (all its points coincide)")
    return start / np.abs(start), end / np.abs(end)


def _in_quarter_plane(C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For control triples ``C`` (k, 3): whether their directions span less than
    :data:`_SPREAD` (a little under pi/2), and the principal angle from C0 to C2 (the
    piece's sweep when they do).

    Measured from C0, the three principal angles then lie in an interval shorter than
    pi/2: the hull misses the origin (the piece's directions fit in an open half-plane,
    so its sweep is that angle), and no direction inside the piece is pi/2 from another
    (no turn is hidden in it; a turn of pi at one point cannot pass as two of pi/2 by
    rounding).
    """
    nonzero = np.all(C != 0, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        a1 = np.angle(C[:, 1] / C[:, 0])
        a2 = np.angle(C[:, 2] / C[:, 0])
    lo = np.minimum(0.0, np.minimum(a1, a2))
    hi = np.maximum(0.0, np.maximum(a1, a2))
    return nonzero & (hi - lo < _SPREAD), a2


def segment_sweeps(S: Segments, G: np.ndarray | None = None) -> np.ndarray:
    """(m,) exact change of the tangent angle inside every segment (radians); ``G`` is
    the direction hodograph, computed when not given.

    Raises
    ------
    NotRegularError
        A Bezier whose tangent vanishes inside it (a cusp), with its coordinates.
    """
    sweep = np.zeros(S.m)
    arc = np.flatnonzero(S.kind == KIND_ARC)
    if arc.size:
        sweep[arc] = arc_sweep(S, arc, np.zeros(arc.size), np.ones(arc.size))
    G = direction_hodograph(S) if G is None else G
    seg = np.flatnonzero(S.kind == KIND_CUBIC)
    slow = CUSP_SPEED * np.abs(G).max(axis=1)  # per segment
    ta = np.zeros(seg.size)
    tb = np.ones(seg.size)
    for _ in range(_MAX_DEPTH + 1):
        if not seg.size:
            return sweep
        C = restrict(G[seg], ta, tb)
        ok, ang = _in_quarter_plane(C)
        cusp = np.flatnonzero(~ok & (np.abs(C).max(axis=1) < slow[seg]))
        if cusp.size:
            seg, ta, tb = seg[cusp], ta[cusp], tb[cusp]
            break
        np.add.at(sweep, seg[ok], ang[ok])
        seg, ta, tb = seg[~ok], ta[~ok], tb[~ok]
        mid = (ta + tb) / 2
        seg, ta, tb = np.concatenate([seg, seg]), np.concatenate([ta, mid]), np.concatenate([mid, tb])
    i = int(seg[0])
    t = float((ta[0] + tb[0]) / 2)
    P = S.ctrl[i]
    v = 1 - t
    z = v ** 3 * P[0] + 3 * v * v * t * P[1] + 3 * v * t * t * P[2] + t ** 3 * P[3]
    raise _located(NotRegularError(f"segment {i} has a cusp at ({z.real:.6g}, {z.imag:.6g}): its direction "
                                   f"reverses inside the segment; smooth it or split it there"), i, z, inside=True)


def _located(exc: NotRegularError, segment: int, point: complex, *, inside: bool) -> NotRegularError:
    """``exc`` with where the curve stops being regular: ``exc.segment`` (index in the path),
    ``exc.point`` (document coordinates) and ``exc.inside`` (inside the segment, not at its
    start), so that a caller holding the file's outline can name it as the file does."""
    exc.segment, exc.point, exc.inside = int(segment), complex(point), inside
    return exc


def corner_turns(S: Segments, ends: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """(m,) principal turn theta_i in (-pi, pi] at joint i, from the end of segment
    i-1 (segment m-1 for joint 0: the path is closed) to the start of segment i;
    ``ends`` are :func:`end_directions`, computed when not given."""
    start, end = end_directions(S) if ends is None else ends
    return np.angle(start / np.roll(end, 1))


@dataclass(frozen=True)
class CurveTurning:
    """The turning number of a closed curve and the parts it is summed from.

    ``sweeps[i]``: tangent sweep inside segment i; ``turns[i]``: corner turn at the
    start of segment i; ``turning_number``: round((sum sweeps + sum turns) / 2 pi).
    """

    turning_number: int
    sweeps: np.ndarray
    turns: np.ndarray

    @property
    def total(self) -> float:
        return float(self.sweeps.sum() + self.turns.sum())


def curve_turning(path, G: np.ndarray | None = None, ends: tuple[np.ndarray, np.ndarray] | None = None
                  ) -> CurveTurning:
    """The exact turning number of a closed path (document coordinates, y down).

    Parameters
    ----------
    path : svgpathtools.Path or Segments
        Closed: the last segment ends where the first starts.
    G, ends : optional
        The path's :func:`direction_hodograph` and :func:`end_directions`, when the
        caller has them.

    Returns
    -------
    CurveTurning

    Raises
    ------
    NotRegularError
        A corner whose turn is within :data:`CUSP_MARGIN` of +-pi, or a cusp inside a
        segment: the message names the segment and the point.

    Examples
    --------
    >>> from svgpathtools import parse_path
    >>> curve_turning(parse_path("M0 0 H10 V10 H0 Z")).turning_number
    1
    >>> curve_turning(parse_path("M0 0 A5 5 0 0 0 10 0 A5 5 0 0 0 0 0 Z")).turning_number
    -1
    """
    S = path if isinstance(path, Segments) else segment_arrays(path)
    turns = corner_turns(S, ends)
    cusp = np.flatnonzero(np.abs(turns) >= np.pi - CUSP_MARGIN)
    if cusp.size:
        i = int(cusp[0])
        z = S.ctrl[i, 0]
        prev = (i - 1) % S.m
        raise _located(NotRegularError(
            f"cusp at the start of segment {i} ({z.real:.6g}, {z.imag:.6g}): segment {prev} arrives "
            f"there in the opposite direction (turn within {CUSP_MARGIN:g} rad of pi); round the point, or "
            f"morph with --cusps cut"
        ), i, z, inside=False)
    sweeps = segment_sweeps(S, G)
    tau = int(turns_to_turning_number(np.concatenate([sweeps, turns])))
    return CurveTurning(tau, sweeps, turns)


def concatenated(parts: list[Segments]) -> Segments:
    """The segments of several paths laid end to end (one table for batched work)."""
    return Segments(np.concatenate([s.kind for s in parts]), np.concatenate([s.ctrl for s in parts]),
                    np.concatenate([s.arc for s in parts]), np.concatenate([s.arc_delta for s in parts]))


def curve_turnings(parts: list[Segments]):
    """:func:`curve_turning` of many closed paths at once, with their direction hodographs
    and :func:`end_directions`: per path ``(CurveTurning, G, (start, end))``, the same
    numbers as one call each (every step works segment by segment; the sums are per path).

    Returns None when one of them is not regular: :func:`curve_turning` of each says which.
    """
    S = concatenated(parts)
    m = np.array([p.m for p in parts], dtype=np.int64)
    ends = np.cumsum(m)
    G = direction_hodograph(S)
    try:
        start, end = end_directions(S, G)
    except NotRegularError:
        return None
    prev = np.arange(S.m) - 1  # the segment before each joint, in its own path
    prev[ends - m] = ends - 1
    turns = np.angle(start / end[prev])
    if (np.abs(turns) >= np.pi - CUSP_MARGIN).any():
        return None
    try:
        sweeps = segment_sweeps(S, G)
    except NotRegularError:
        return None
    out = []
    for a, b in zip(ends - m, ends):
        tau = int(turns_to_turning_number(np.concatenate([sweeps[a:b], turns[a:b]])))
        out.append((CurveTurning(tau, sweeps[a:b], turns[a:b]), G[a:b], (start[a:b], end[a:b])))
    return out
