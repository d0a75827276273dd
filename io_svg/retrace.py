"""Pieces of an outline that go out and come back along themselves, and paint nothing.

Real icon files have them: a line out and a curve back over it (iconoir's ``L17.5 7.5
C18.0303 6.96967 ...``, a 0.75-unit hair), or ``v-.035v.073``. A fill paints no pixel of
such a retrace, whatever its length, but the outline turns back on itself there (a cusp),
which no regular curve does. :func:`retrace_cut` finds one at a joint and says what to
keep instead: the longer piece without the part that retraced the shorter, which goes.
:func:`inner_spike` finds a cubic whose tangent reverses within a rounding-sized
distance of its end (a cusp inside it, at the very end: simple-icons' seatgeek doubles
back 1e-6 units) and gives it without that bit.

Both only act when what goes lies within ``tol`` of what stays (every checked point),
so the filled region changes by less than ``tol`` anywhere. A real cusp, where the two
sides part (a line meeting a circle tangentially, the waist of a B), is left alone.
"""

from __future__ import annotations

import numpy as np
from svgpathtools import Arc, CubicBezier, Line, QuadraticBezier

__all__ = ["retrace_cut", "inner_spike", "slow_cubics"]

#: Points checked on the piece that goes (its ends included).
_CHECK = np.linspace(0.0, 1.0, 33)
#: Points of the polyline standing for the piece that stays.
_DENSE = np.linspace(0.0, 1.0, 257)
#: Golden-section steps placing a cut between two dense points.
_REFINE_STEPS = 40
#: A cusp this close (in parameter) to a cubic's end is its end's own (a repeated control point).
_END = 1e-6
#: A cubic whose speed at the dense points stays above this fraction of its largest
#: speed has no cusp (the speed changes by less than that between two of the points).
_FAST = 0.05
#: How far either side of a cubic's slowest point its direction is compared (a fraction
#: of the parameter distance to the nearer end).
_SIDE = 0.05


def _points(seg, t: np.ndarray) -> np.ndarray:
    return np.asarray(seg.point(t), dtype=complex).reshape(-1)


def _distance_to_polyline(z: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Distance from each point ``z`` to the polyline through ``line`` (complex arrays)."""
    a, b = line[:-1], line[1:]
    d = b - a
    dd = (d.real * d.real + d.imag * d.imag)
    w = z[:, None] - a[None, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(dd > 0, (w.real * d.real + w.imag * d.imag) / dd, 0.0)
    u = np.clip(u, 0.0, 1.0)
    return np.abs(w - u * d).min(axis=1)


def _golden_min(f, lo: float, hi: float) -> float:
    """Where ``f`` is least in [lo, hi] (golden-section search, :data:`_REFINE_STEPS` steps)."""
    g = (np.sqrt(5.0) - 1) / 2
    for _ in range(_REFINE_STEPS):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        if f(a) <= f(b):
            hi = b
        else:
            lo = a
    return (lo + hi) / 2


def _velocity(d0, d1, d2, u):
    """A cubic's velocity / 3 at ``u``, from its control points' differences (broadcasting)."""
    v = 1 - u
    return v * v * d0 + 2 * v * u * d1 + u * u * d2


def _nearest(seg, z: complex) -> float:
    """The parameter of ``seg``'s point nearest ``z`` (dense points, then golden section)."""
    t = _DENSE
    i = int(np.argmin(np.abs(_points(seg, t) - z)))
    return _golden_min(lambda u: abs(seg.point(u) - z), t[max(i - 1, 0)], t[min(i + 1, len(t) - 1)])


def _with_start(seg, z: complex):
    """``seg`` with its start moved to ``z`` (a Bezier's first control point moves along)."""
    delta = z - seg.start
    if isinstance(seg, Line):
        return Line(z, seg.end)
    if isinstance(seg, QuadraticBezier):
        return QuadraticBezier(z, seg.control, seg.end)
    if isinstance(seg, CubicBezier):
        return CubicBezier(z, seg.control1 + delta, seg.control2, seg.end)
    return Arc(z, seg.radius, seg.rotation, seg.large_arc, seg.sweep, seg.end)


def _with_end(seg, z: complex):
    return _with_start(seg.reversed(), z).reversed()


def _length(seg) -> float:
    return float(np.abs(np.diff(_points(seg, _CHECK))).sum())


def retrace_cut(a, b, tol: float):
    """What replaces segments ``a`` and ``b`` (``b`` starting where ``a`` ends, in the
    opposite direction) when the shorter of them runs back along the other, within
    ``tol``: a list of zero or one segment (the rest of the longer piece, its cut end
    moved onto the shorter one's far end), or None when it does not retrace."""
    short, long_, short_first = (a, b, True) if _length(a) <= _length(b) else (b, a, False)
    if _distance_to_polyline(_points(short, _CHECK), _points(long_, _DENSE)).max() > tol:
        return None
    far = short.start if short_first else short.end  # where the hair leaves the outline
    t = _nearest(long_, far)
    if short_first:  # keep long_ from the point over `far` on, started at `far`
        if t >= 1.0 or abs(long_.end - far) <= tol:
            return []
        rest = long_.cropped(t, 1.0)
        return [_with_start(rest, far)]
    if t <= 0.0 or abs(long_.start - far) <= tol:
        return []
    rest = long_.cropped(0.0, t)
    return [_with_end(rest, far)]


def _cusp_parameter(seg: CubicBezier) -> tuple[float, bool] | None:
    """``(t, turns back)``: where a cubic's tangent all but vanishes inside it, as
    :func:`io_svg.curve_turning.segment_sweeps` finds a cusp, and whether its direction
    reverses there (else the curve only stops and goes on: ``(t - t0)^2`` in both
    coordinates of its velocity); None when its speed never falls so low."""
    from .curve_turning import CUSP_SPEED

    P = np.array(list(seg.bpoints()), dtype=complex)
    d0, d1, d2 = P[1] - P[0], P[2] - P[1], P[3] - P[2]

    def velocity(u):
        return _velocity(d0, d1, d2, u)

    s = np.abs(velocity(_DENSE))
    top = s.max()
    if not top > 0:
        return None
    i = int(np.argmin(s[1:-1])) + 1
    t0 = _golden_min(lambda u: abs(velocity(u)), _DENSE[i - 1], _DENSE[i + 1])
    if not (_END < t0 < 1.0 - _END) or abs(velocity(t0)) > CUSP_SPEED * top:
        return None
    h = _SIDE * min(t0, 1.0 - t0)
    before, after = velocity(t0 - h), velocity(t0 + h)
    return t0, bool((before.conjugate() * after).real < 0)


def slow_cubics(segs) -> list[int]:
    """Indices of the cubics among ``segs`` whose speed falls near zero somewhere inside
    (the only ones :func:`inner_spike` can change), from one evaluation of them all."""
    at = [i for i, seg in enumerate(segs) if isinstance(seg, CubicBezier)]
    if not at:
        return []
    P = np.array([[seg.start, seg.control1, seg.control2, seg.end] for seg in (segs[i] for i in at)])
    d = np.diff(P, axis=1)  # (m, 3)
    s = np.abs(_velocity(d[:, :1], d[:, 1:2], d[:, 2:], _DENSE[None, :]))
    top = s.max(axis=1)
    slow = (s[:, 1:-1].min(axis=1) <= _FAST * top) & (top > 0)
    return [at[k] for k in np.flatnonzero(slow)]


def inner_spike(seg, tol: float):
    """What replaces ``seg`` when its tangent vanishes inside it, as ``(segments, why)``,
    or None when it does not (or when it turns back there while its sides part: a real
    cusp).

    - ``"rounding"``: it turns back a rounding-sized step (``tol``) from one end: the
      segment without that bit, its cut end moved back onto that end.
    - ``"hair"``: one side of the cusp runs back along the other (within ``tol``; MDI's
      ``C18 20 18.1 20 18 20``): what :func:`retrace_cut` keeps of the two sides, or a
      line over the gap it leaves (none where there is no gap).
    - ``"line"``: it only stops and goes on the same way: a cubic can do that only
      along a straight line (its velocity is then (t - t0)^2 w), so it is that line.
    """
    if not isinstance(seg, CubicBezier):
        return None
    found = _cusp_parameter(seg)
    if found is None:
        return None
    t0, back = found
    head, tail = seg.cropped(0.0, t0), seg.cropped(t0, 1.0)
    if not back:
        return ([Line(seg.start, seg.end)], "line") if seg.start != seg.end else None
    # The cut is where the speed is (all but) zero: the kept piece starts (ends) there with a
    # repeated control point, as it would at an exact cusp, its cut end on the segment's end.
    lh, lt = _length(head), _length(tail)
    if max(lh, lt) > tol or retrace_cut(head, tail, tol) is None:
        if lh <= tol and lh <= lt:
            return [CubicBezier(seg.start, seg.start, tail.control2, tail.end)], "rounding"
        if lt <= tol:
            return [CubicBezier(head.start, head.control1, seg.end, seg.end)], "rounding"
    rest = retrace_cut(head, tail, tol)
    if rest is None:
        return None
    if not rest and abs(seg.end - seg.start) > tol:
        rest = [Line(seg.start, seg.end)]
    return rest, "hair"  # (none left: the caller joins its neighbours over the gap, at most tol)
