"""Pairing subpaths of compound shapes; prepare_inputs end to end."""

import numpy as np
import pytest

from io_svg import prepare_inputs
from io_svg.inputs import SHRINK_SCALE
from io_svg.pairing import describe, pair_subpaths
from io_svg.read import read_shape
from morphcore.errors import InputError, NotRegularError
from morphcore.polygon import turning_number

from .iosvg_common import path_svg, svg

RING = "M0 0 H10 V10 H0 Z M3 3 V7 H7 V3 Z"  # outer + hole drawn the other way
RING_SHIFTED = "M23 23 V27 H27 V23 Z M20 20 H30 V30 H20 Z"  # hole first, then outer
TWO_BOXES = "M0 0 H4 V4 H0 Z M6 0 H10 V4 H6 Z"
THREE_BOXES = "M0 0 H2 V2 H0 Z M4 0 H6 V2 H4 Z M8 0 H10 V2 H8 Z"


def _paths(d):
    return read_shape(path_svg(d)).subpaths


def test_depths():
    assert [i.depth for i in describe(_paths(RING))] == [0, 1]


@pytest.mark.parametrize(
    "a, b, expected",
    [
        (RING, RING_SHIFTED, [(0, 1), (1, 0)]),  # outer <-> outer, hole <-> hole, by depth
        (TWO_BOXES, "M6 0 H10 V4 H6 Z M0 0 H4 V4 H0 Z", [(0, 1), (1, 0)]),  # by position
        (TWO_BOXES, TWO_BOXES, [(0, 0), (1, 1)]),
        ("M0 0 H10 V10 H0 Z", "M0 0 H10 V10 H0 Z", [(0, 0)]),
    ],
)
def test_pairs(a, b, expected):
    assert pair_subpaths(_paths(a), _paths(b)) == expected


def test_unpaired_refused_with_names():
    with pytest.raises(InputError, match=r"source subpath 1 has no partner.*--unpaired shrink"):
        pair_subpaths(_paths(THREE_BOXES), _paths("M0 0 H2 V2 H0 Z M8 0 H10 V2 H8 Z"))
    with pytest.raises(InputError, match=r"target subpath 1 has no partner"):
        pair_subpaths(_paths(RING), _paths("M0 0 H10 V10 H0 Z M1 1 H4 V4 H1 Z M5 5 H9 V9 H5 Z"))


def test_unpaired_shrink_and_grow():
    m = prepare_inputs(path_svg(THREE_BOXES), path_svg("M0 0 H2 V2 H0 Z M8 0 H10 V2 H8 Z"), unpaired="shrink")
    kinds = [p.kind for p in m.pairs]
    assert kinds == ["morph", "shrink", "morph"]
    shrink = m.pairs[1]
    np.testing.assert_allclose(shrink.point, (5, 1), atol=1e-6)
    np.testing.assert_allclose(shrink.P1 - shrink.point, SHRINK_SCALE * (shrink.P0 - shrink.point), atol=1e-12)
    m = prepare_inputs(path_svg("M0 0 H2 V2 H0 Z M8 0 H10 V2 H8 Z"), path_svg(THREE_BOXES), unpaired="shrink")
    assert [p.kind for p in m.pairs] == ["morph", "morph", "grow"]
    assert any("grows from a point" in n for n in m.notes)


def test_hole_orientations_fixed_per_pair():
    # Compound layers are oriented for the nonzero rule when read (issue 11: outer
    # contours positive, holes negative), so a ring drawn the other way round
    # pairs without reversing anything.
    m = prepare_inputs(path_svg(RING), path_svg("M20 20 V30 H30 V20 Z M23 23 H27 V27 H23 Z"))
    assert [p.reversed for p in m.pairs] == [False, False]
    assert m.notes == []
    for p in m.pairs:
        assert np.sign(turning_number(p.P0)) == np.sign(turning_number(p.P1))


def test_prepare_inputs_style_and_documents():
    a = svg('<path fill="#ff0000" stroke="#000" stroke-width="2" fill-rule="evenodd" d="M0 0 H1 V1 Z"/>',
            'viewBox="0 0 10 10"')
    b = svg('<path fill="blue" d="M0 0 H2 V1 Z"/>', 'viewBox="0 0 20 20"')
    m = prepare_inputs((("a.svg", a)), ("b.svg", b))
    assert (m.style.fill0, m.style.fill1, m.style.stroke, m.style.stroke_width, m.style.fill_rule) == (
        "#ff0000", "#0000ff", "#000000", 2.0, "evenodd")
    assert m.source_name == "a.svg" and m.target_name == "b.svg"
    assert m.source_document.viewbox == (0, 0, 10, 10) and m.target_document.viewbox == (0, 0, 20, 20)


def test_bytes_with_names():
    m = prepare_inputs(path_svg("M0 0 H1 V1 Z"), path_svg("M0 0 H1 V1 Z"), source_name="-", target_name="t.svg")
    assert m.source_name == "-"


def test_errors_name_the_right_file():
    with pytest.raises(InputError) as info:
        prepare_inputs(("good.svg", path_svg("M0 0 H1 V1 Z")), ("bad.svg", path_svg("M 10")))
    assert info.value.source == "bad.svg"


def test_non_regular_target_named():
    # a spike: the path goes out and comes straight back (a cusp at (20, 5))
    spike = "M0 0 H10 V5 H20 H10 V10 H0 Z"
    with pytest.raises(NotRegularError, match=r'^b.svg: <path id="p">, segment 4 at \(20, 5\) is a cusp') as info:
        prepare_inputs(("a.svg", path_svg("M0 0 H10 V10 H0 Z")), ("b.svg", path_svg(spike)))
    assert info.value.source == "b.svg"


def test_anchors_from_files():
    a = svg('<path d="M0 0 H10 V10 H0 Z"/><circle data-anchor="top" cx="5" cy="0" r=".2"/>'
            '<circle data-anchor="right" cx="10" cy="5" r=".2"/>')
    b = svg('<g transform="translate(100 0)"><path d="M0 0 H30 V10 H0 Z"/>'
            '<ellipse data-anchor="top" cx="25" cy="0" rx=".2" ry=".1"/>'
            '<path data-anchor="right" d="M30 8 l1 1"/></g>')
    m = prepare_inputs(a, b, correspondence="anchors", samples=40)
    (pair,) = m.pairs
    i = int(np.argmin(np.hypot(*(pair.P0 - (5, 0)).T)))
    np.testing.assert_allclose(pair.P1[i], (125, 0), atol=1e-6)
    j = int(np.argmin(np.hypot(*(pair.P0 - (10, 5)).T)))
    np.testing.assert_allclose(pair.P1[j], (130, 8), atol=1e-6)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"correspondence": "x"}, "'x' is not a valid correspondence option, must be one of arclength, nodes, anchors"),
        ({"align": "x"}, "'x' is not a valid align option"),
        ({"unpaired": "x"}, "'x' is not a valid unpaired option, must be one of refuse, shrink"),
    ],
)
def test_bad_options(kw, match):
    with pytest.raises(InputError, match=match):
        prepare_inputs(path_svg("M0 0 H1 V1 Z"), path_svg("M0 0 H1 V1 Z"), **kw)
