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
    assert inner_spike(seg, TOL) == ([Line(0j, 10 + 0j)], "line")
    from svgpathtools import Path
    assert abs(curve_turning(Path(*inner_spike(seg, TOL)[0], *square[1:])).turning_number) == 1


def test_a_real_cusp_inside_a_cubic_stays():
    """Both sides of the cusp longer than the tolerance: not changed (refused later)."""
    seg = CubicBezier(2 + 12j, 18 + 20j, 2 + 20j, 18 + 12j)
    assert slow_cubics([seg]) == [0]
    assert inner_spike(seg, TOL) is None


def test_smooth_cubics_are_not_even_looked_at():
    segs = list(parse_path("M0 0 C5 -5 10 5 15 0 C20 -5 25 5 30 0"))
    assert slow_cubics(segs) == []


@given(st.floats(0.2, 3.9), st.floats(0, 2 * np.pi), st.floats(0.01, 100))
def test_tangent_cusps_are_cut_thin_and_regular(radius, angle, scale):
    """A rectangle with a semicircular bite out of one side (two cusps where the bite meets the
    side), of random bite radius, turned and scaled at random: the cut outline is regular, has
    the rectangle's turning number, and lies within the cut depth of the original."""
    from svgpathtools import Path

    from io_svg.cusp_cut import CUT_DEPTH, cut_cusps
    from io_svg.outline import Outline, _extent

    u = scale * complex(np.cos(angle), np.sin(angle))

    def pt(z):
        w = u * z
        return f"{w.real!r} {w.imag!r}"

    r = radius * abs(u)
    d = f"M{pt(2j * radius)} L{pt(8 + 2j * radius)} A{r!r} {r!r} 0 0 1 {pt(8)} L{pt(0)} Z"
    segs = list(parse_path(d))
    outline = Outline(segs, True, list(range(1, len(segs) + 1)), "path #1", np.eye(3))
    size = _extent(segs)
    cut, notes = cut_cusps(outline, size)
    assert len(notes) == 2
    assert abs(curve_turning(Path(*cut.path)).turning_number) == 1
    pts = np.concatenate([np.asarray(s.point(np.linspace(0, 1, 65))) for s in cut.path])
    dense = np.concatenate([np.asarray(s.point(np.linspace(0, 1, 1001))) for s in segs])
    assert np.abs(pts[:, None] - dense[None, :]).min(axis=1).max() <= CUT_DEPTH * size


def test_a_cubic_hair_goes():
    """MDI flask-off's ``C18 20 18.1 20 18 20``: out and back inside one cubic; it goes, and
    a cubic whose sides part (a real cusp) stays."""
    hair = CubicBezier(18 + 20j, 18 + 20j, 18.1 + 20j, 18 + 20j)
    assert inner_spike(hair, TOL) == ([], "hair")
    hair2 = CubicBezier(18 + 20j, 18 + 20j, 18.1 + 20j, 18.001 + 20j)  # back a little short of its start:
    assert inner_spike(hair2, TOL) == ([], "hair")  # the segment before is stretched over the gap
    from io_svg.outline import Outline, remove_spikes
    square = [Line(0j, 18 + 20j), hair2, Line(18.001 + 20j, 30j), Line(30j, 0j)]
    out, notes = remove_spikes(Outline(square, True, [1, 2, 3, 4], "path #1", np.eye(3)), 20.0)
    assert len(out.path) == 3 and out.path[0].end == out.path[1].start == 18.001 + 20j
    assert notes == ["path #1: removed a spike inside segment 2 near (18, 20), a hair that runs back along "
                     "the outline (it encloses no area)"]
    assert inner_spike(CubicBezier(2 + 12j, 18 + 20j, 2 + 20j, 18 + 12j), TOL) is None
