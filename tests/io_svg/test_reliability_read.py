"""Issue 17, items 7 and 8: huge arc radii evaluated stably; an anchor just before the start."""

from __future__ import annotations

import numpy as np
import pytest

from io_svg.read import read_shape
from io_svg.sample import Curve
from morphcore.polygon import turning_number

from .iosvg_common import svg

pytestmark = pytest.mark.reliability

#: The flat side of the triangle may bulge by at most its sagitta c^2 / 8R plus rounding.
BULGE_TOL = 1e-9


def _triangle(R: str) -> bytes:
    return svg(f'<path d="M0 0 A {R} {R} 0 0 1 10 0 L10 10 Z"/>')


@pytest.mark.parametrize("R", ["1e6", "1e7", "1e8", "1e9", "1e20", "1e40", "1e60", "1e80", "1e154", "1e200",
                               "1e300"])
def test_a_huge_arc_radius_is_its_chord(R):
    shape = read_shape(_triangle(R), name="tri.svg")
    (path,) = shape.subpaths
    c = Curve(path)
    P = c.points(np.arange(400) / 400)
    assert turning_number(P) == 1
    # the side from (0, 0) to (10, 0) stays within its sagitta of the chord
    side = P[(P[:, 0] > 1) & (P[:, 0] < 9.9) & (np.abs(P[:, 1]) < 0.5)]  # not the diagonal y = x
    assert len(side) > 50
    assert np.max(np.abs(side[:, 1])) <= 100 / (8 * float(R)) + BULGE_TOL
    area = 0.5 * abs(np.sum(P[:, 0] * np.roll(P[:, 1], -1) - np.roll(P[:, 0], -1) * P[:, 1]))
    assert area == pytest.approx(50, rel=1e-3)


@pytest.mark.parametrize("sweep", [0, 1])
def test_a_moderately_flat_arc_bulges_to_the_same_side_as_svgpathtools(sweep):
    """R = 2e4 against a chord of 10: built as a cubic here; the arc of svgpathtools agrees."""
    from svgpathtools import Arc

    shape = read_shape(svg(f'<path d="M0 0 A 2e4 3e4 30 0 {sweep} 10 3 L10 10 Z"/>'), name="a.svg")
    seg = shape.subpaths[0][0]
    ref = Arc(0j, complex(2e4, 3e4), 30, False, bool(sweep), 10 + 3j)
    assert max(abs(seg.point(t) - ref.point(t)) for t in np.linspace(0, 1, 11)) < 1e-7


def test_an_anchor_just_before_the_start_stays_before_it():
    """Curve.nearest_s wraps round index 0: a point on the last side, 1e-3 before the start, is near s = 1."""
    shape = read_shape(svg('<path d="M2 2H18V18H2Z"/>'), name="sq.svg")
    c = Curve(shape.subpaths[0])
    s = c.nearest_s(np.array([2.0, 2.0 + 1e-3]))
    assert s == pytest.approx(1 - 1e-3 / 64, abs=1e-9)
    assert c.nearest_s(np.array([2.0 + 1e-3, 2.0])) == pytest.approx(1e-3 / 64, abs=1e-9)
