"""Stroke outlines (io_svg/stroke_outline.py): the region a stroke paints, read as a fill.

Each case reads a small SVG with ``strokes="outline"`` and checks the area,
the extent and the subpaths of the region against the geometry SVG defines
(caps, joins, miter limit, transforms, dashes), plus the regularity the
reader guarantees.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from io_svg.outline import find_cusp
from io_svg.read import read_shape
from io_svg.sample import DEFAULT_TOLERANCE
from io_svg.stroke_outline import Stroke, flatten, stroke_region
from morphcore.polygon import check_regular

ICONS = Path(__file__).resolve().parents[1] / "data" / "icons"
#: Areas must match the exact ones within this share (round caps and joins are polygons
#: within the sampling tolerance, DEFAULT_TOLERANCE of the drawing's size, of the circle).
AREA_TOL = 5e-3
#: Straight outlines (butt and square caps, miters, bevels) are exact up to rounding.
EXACT_TOL = 1e-9


def _svg(body: str, box: str = "-20 -20 60 60") -> bytes:
    return f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{box}">{body}</svg>'.encode()


def _rings(shape) -> list[np.ndarray]:
    out = []
    for layer in shape.layers:
        for o in layer.oriented:
            z = np.array([seg.start for seg in o.path])
            out.append(np.column_stack([z.real, z.imag]))
    return out


def _area(P: np.ndarray) -> float:
    x, y = P[:, 0], P[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _outline(body: str, **kw):
    return read_shape(_svg(body, **kw), strokes="outline")


LINE = '<line x1="0" y1="0" x2="10" y2="0" stroke="black" stroke-width="2" stroke-linecap="{cap}"/>'


@pytest.mark.parametrize("cap, area, tol", [("butt", 20.0, EXACT_TOL), ("square", 24.0, EXACT_TOL),
                                            ("round", 20.0 + math.pi, AREA_TOL)])
def test_a_stroked_segment_has_the_area_of_its_caps(cap, area, tol):
    shape = _outline(LINE.format(cap=cap))
    rings = _rings(shape)
    assert len(rings) == 1 and shape.layers[0].strokes == "outline"
    assert _area(rings[0]) == pytest.approx(area, rel=tol)
    assert shape.layers[0].paint.fills and not shape.layers[0].paint.strokes  # drawn as a fill


def test_a_closed_stroked_square_is_a_ring_with_one_hole():
    shape = _outline('<rect x="0" y="0" width="10" height="10" fill="none" stroke="red" stroke-width="2"/>')
    areas = sorted(_area(R) for R in _rings(shape))
    assert areas == pytest.approx([-64.0, 144.0], rel=EXACT_TOL)  # hole opposite to the outer boundary
    assert shape.layers[0].paint.fill == (255.0, 0.0, 0.0)


def _tip(limit: float) -> float:
    body = (f'<path d="M0 0 L10 0 L0 1" fill="none" stroke="black" stroke-width="2" '
            f'stroke-miterlimit="{limit}"/>')
    return float(max(R[:, 0].max() for R in _rings(_outline(body))))


def test_a_miter_join_beyond_the_limit_bevels():
    # the join turns by pi - a, a = atan(1/10): its miter is 1/sin(a/2) = 20.1 stroke widths long
    a = math.atan2(1, 10)
    miter = 10 + 1 / math.sin(a / 2) * math.cos(a / 2)  # the tip lies on the bisector, beyond the vertex
    assert _tip(25) == pytest.approx(miter, rel=EXACT_TOL)
    # beyond the limit: the bevel joins the two offset ends; the farthest is the first edge's corner
    bevel = 10 + math.sin(a)
    assert _tip(4) == pytest.approx(bevel, abs=1e-3)


def test_a_stroke_is_drawn_before_the_transform():
    # a vertical line 2 wide, stretched 3x horizontally: 6 wide, 10 long (the centreline reading
    # would draw it sqrt(3) * 2 wide)
    shape = _outline('<line x1="0" y1="0" x2="0" y2="10" stroke="black" stroke-width="2" '
                     'transform="scale(3 1)"/>')
    (ring,) = _rings(shape)
    assert _area(ring) == pytest.approx(60.0, rel=EXACT_TOL)
    assert ring[:, 0].min() == pytest.approx(-3.0) and ring[:, 0].max() == pytest.approx(3.0)


@pytest.mark.parametrize("dashes, offset, areas", [("2 2", 0, [4, 4, 4]), ("2", 0, [4, 4, 4]),
                                                   ("2 2", 1, [2, 4, 4]), ("3 1 1 1", 0, [6, 2, 6])])
def test_a_dashed_stroke_is_cut_into_dashes(dashes, offset, areas):
    body = (f'<line x1="0" y1="0" x2="10" y2="0" stroke="black" stroke-width="2" stroke-dasharray="{dashes}" '
            f'stroke-dashoffset="{offset}"/>')
    got = sorted(_area(R) for R in _rings(_outline(body)))
    assert got == pytest.approx(sorted(areas), rel=EXACT_TOL)


def test_a_round_dot_of_a_zero_length_dash():
    body = ('<line x1="0" y1="0" x2="10" y2="0" stroke="black" stroke-width="2" stroke-linecap="round" '
            'stroke-dasharray="0 5"/>')
    got = [_area(R) for R in _rings(_outline(body))]
    assert len(got) == 3 and got == pytest.approx([math.pi] * 3, rel=AREA_TOL)  # dots at 0, 5 and 10


def test_strokes_and_a_fill_of_one_paint_are_united():
    # a plus of two strokes, and a filled square of the same colour overlapping one arm
    body = ('<path d="M0 5 H10 M5 0 V10" fill="none" stroke="black" stroke-width="2"/>'
            '<rect x="8" y="3" width="6" height="4"/>')
    rings = _rings(_outline(body))
    assert len(rings) == 1
    plus = 20 + 20 - 4
    assert _area(rings[0]) == pytest.approx(plus + 6 * 4 - 2 * 2, rel=EXACT_TOL)  # the arm's end overlaps


def test_a_filled_and_stroked_element_of_two_colours_gives_two_layers():
    shape = _outline('<rect x="0" y="0" width="10" height="10" fill="blue" stroke="red" stroke-width="2"/>')
    assert [layer.paint.fill for layer in shape.layers] == [(0.0, 0.0, 255.0), (255.0, 0.0, 0.0)]
    assert [layer.strokes for layer in shape.layers] == ["none", "outline"]


def test_the_centreline_reading_is_unchanged():
    shape = read_shape(_svg('<rect width="10" height="10" fill="none" stroke="red"/>'), strokes="centerline")
    assert shape.layers[0].strokes == "centerline" and len(shape.subpaths) == 1


#: Most vertices of the outline of a real round-joined icon (round joins must not become
#: thousands of tiny edges).
MAX_ICON_VERTICES = 400


@pytest.mark.parametrize("name", ["lucide/house.svg", "lucide/heart.svg", "tabler/bell.svg",
                                  "ionicons/add-circle-outline.svg", "lucide/robot-arm.svg"])
def test_real_outlines_are_regular_and_lean(name):
    shape = read_shape(ICONS / name, strokes="outline")
    rings = _rings(shape)
    size = max(np.ptp(np.concatenate(rings), axis=0))
    assert sum(len(R) for R in rings) <= MAX_ICON_VERTICES
    for layer in shape.layers:
        for o in layer.oriented:
            assert find_cusp(o) is None
    for R in rings:
        check_regular(R)
        edges = np.hypot(*(np.roll(R, -1, axis=0) - R).T)
        assert edges.min() > 1e-4 * DEFAULT_TOLERANCE * size  # no zero-length edge


def test_flatten_keeps_within_its_tolerance():
    from svgpathtools import CubicBezier

    seg = CubicBezier(0, 10j, 10 + 10j, 10)
    P = flatten([seg], 1e-3)
    t = np.linspace(0, 1, 2001)
    z = np.asarray(seg.point(t))
    assert np.hypot(*(P[0] - [0, 0])) == 0 and np.hypot(*(P[-1] - [10, 0])) == 0
    a, b = P[:-1, 0] + 1j * P[:-1, 1], P[1:, 0] + 1j * P[1:, 1]
    u = np.clip(((z[:, None] - a) * np.conj(b - a)).real / np.abs(b - a) ** 2, 0, 1)
    dist = np.abs(z[:, None] - (a + u * (b - a))).min(axis=1)  # each curve point to the polyline
    assert dist.max() <= 1e-3


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(-20, 20), st.integers(-20, 20)), min_size=2, max_size=7, unique=True),
       st.sampled_from(["butt", "round", "square"]), st.sampled_from(["miter", "round", "bevel"]),
       st.floats(0.2, 3.0))
def test_any_polyline_stroke_outlines_into_regular_rings(points, cap, join, hw):
    """Whatever the polyline (self-crossing, doubling back), its outline rings are regular."""
    from io_svg.stroke_outline import region_outlines

    P = np.array(points, dtype=float)
    region = stroke_region([(P, False)], Stroke(hw, cap, join), 1e-2)
    for o in region_outlines(region, 1e-2, "test"):
        z = np.array([seg.start for seg in o.path])
        check_regular(np.column_stack([z.real, z.imag]))
        assert find_cusp(o) is None


@pytest.mark.parametrize("cap, area", [("round", math.pi), ("square", 4.0), ("butt", None)])
def test_a_zero_length_subpath_draws_its_caps(cap, area):
    """feather divide-circle's dots: ``<line x1="12" y1="16" x2="12" y2="16">`` with round caps."""
    body = (f'<rect x="0" y="0" width="4" height="4"/><line x1="12" y1="16" x2="12" y2="16" stroke="black" '
            f'stroke-width="2" stroke-linecap="{cap}"/>')
    rings = [R for R in _rings(_outline(body)) if R[:, 0].min() > 5]
    if area is None:
        assert rings == []  # butt caps: nothing is drawn
    else:
        assert len(rings) == 1 and _area(rings[0]) == pytest.approx(area, rel=AREA_TOL)
