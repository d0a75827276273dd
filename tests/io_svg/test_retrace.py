"""Pieces that run back along the outline (io_svg.retrace): removed only when they paint
nothing, and what stays is the outline they were drawn over."""

from __future__ import annotations

import numpy as np
from hypothesis import given, strategies as st
from svgpathtools import Arc, CubicBezier, Line, parse_path

from io_svg.curve_turning import curve_turning
from io_svg.retrace import inner_spike, retrace_cut, slow_cubics

#: The tolerance the cuts are asked to keep (absolute units) in these cases.
TOL = 0.02


def _dist_to(seg, z, n=4001):
    return float(np.min(np.abs(np.asarray(seg.point(np.linspace(0, 1, n))) - z)))


def test_a_real_cusp_is_not_a_retrace():
    """A line meeting a semicircle tangentially (the sides part): not cut."""
    a = Line(2 + 10j, 10 + 10j)
    b = Arc(10 + 10j, 4 + 4j, 0, False, True, 10 + 2j)
    assert retrace_cut(a, b, TOL) is None


def test_out_and_back_the_same_length_leaves_nothing():
    assert retrace_cut(Line(0j, 5 + 0j), Line(5 + 0j, 0j), TOL) == []


@given(st.floats(0.5, 20), st.floats(0.05, 0.95), st.floats(0, 2 * np.pi), st.booleans())
def test_overshoot_keeps_the_rest_of_the_longer_piece(length, frac, angle, short_first):
    """A piece back over part of a longer one: the rest of the longer one stays, from the
    shorter one's far end, on the original line."""
    u = complex(np.cos(angle), np.sin(angle))
    far, tip, base = 0j, length * u, length * (1 - frac) * u  # the longer goes far -> tip, the shorter back
    if short_first:  # the shorter piece comes first: out base -> tip, then the longer back tip -> far
        a, b = Line(base, tip), Line(tip, far)
        rest = retrace_cut(a, b, TOL)
        assert len(rest) == 1 and rest[0].start == base and rest[0].end == far
    else:
        a, b = Line(far, tip), Line(tip, base)
        rest = retrace_cut(a, b, TOL)
        assert len(rest) == 1 and rest[0].start == far and rest[0].end == base


def test_a_curve_back_over_a_line():
    """iconoir's hair: a line out, a cubic back over it, ending within the tolerance of where
    the line left: both go."""
    a = Line(18.0303 + 6.96967j, 17.5 + 7.5j)
    b = CubicBezier(17.5 + 7.5j, 18.0303 + 6.96967j, 18.0306 + 6.96989j, 18.0308 + 6.97012j)
    assert retrace_cut(a, b, TOL) == []
    b2 = CubicBezier(17.5 + 7.5j, 18.0303 + 6.96967j, 18.2 + 6.8j, 18.5 + 6.5j)  # and on, 0.66 further
    rest = retrace_cut(a, b2, TOL)
    assert len(rest) == 1 and rest[0].start == a.start and rest[0].end == b2.end
    assert max(_dist_to(b2, rest[0].point(t)) for t in np.linspace(0, 1, 9)) < TOL


def test_a_stationary_point_is_its_straight_line():
    """Velocity (t - 1/2)^2 w: the cubic stops and goes on along a line; it becomes that line,
    and the turning number is read (it was a cusp error)."""
    seg = CubicBezier(0j, 10 + 0j, 0j, 10 + 0j)
    square = [seg, Line(10 + 0j, 10 + 10j), Line(10 + 10j, 10j), Line(10j, 0j)]
    assert slow_cubics(square) == [0]
    assert inner_spike(seg, TOL) == [Line(0j, 10 + 0j)]
    from svgpathtools import Path
    assert abs(curve_turning(Path(*inner_spike(seg, TOL), *square[1:])).turning_number) == 1


def test_a_real_cusp_inside_a_cubic_stays():
    """Both sides of the cusp longer than the tolerance: not changed (refused later)."""
    seg = CubicBezier(2 + 12j, 18 + 20j, 2 + 20j, 18 + 12j)
    assert slow_cubics([seg]) == [0]
    assert inner_spike(seg, TOL) is None


def test_smooth_cubics_are_not_even_looked_at():
    segs = list(parse_path("M0 0 C5 -5 10 5 15 0 C20 -5 25 5 30 0"))
    assert slow_cubics(segs) == []
