"""Pairing subpaths of compound shapes; prepare_inputs end to end."""

import numpy as np
import pytest

from io_svg import prepare_inputs
from io_svg.inputs import SHRINK_SCALE
from io_svg.pairing import describe, match_parts, pair_subpaths
from morphcore.nesting import box_pairs, containment, points_in_polygon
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
    with pytest.raises(InputError, match=r"source subpath 1 has no partner.*Leave out --unpaired refuse"):
        pair_subpaths(_paths(THREE_BOXES), _paths("M0 0 H2 V2 H0 Z M8 0 H10 V2 H8 Z"), unpaired="refuse")
    with pytest.raises(InputError, match=r"^the nesting differs: the source has 1 outer contour and 1 hole "
                                         r"and the target 1 outer contour and 2 holes; target subpath 1 "
                                         r"has no partner"):
        pair_subpaths(_paths(RING), _paths("M0 0 H10 V10 H0 Z M1 1 V4 H4 V1 Z M5 5 V9 H9 V5 Z"),
                      unpaired="refuse")


def test_nesting_differs_with_equal_counts():
    # Font Awesome bell -> house, in small: two pieces against a contour with a hole
    with pytest.raises(InputError, match=r"^the nesting differs: the source has 2 outer contours and the "
                                         r"target 1 outer contour and 1 hole"):
        pair_subpaths(_paths(TWO_BOXES), _paths(RING), unpaired="refuse")


def test_unmatched_parts_shrink_and_grow_by_default():
    m = prepare_inputs(path_svg(THREE_BOXES), path_svg("M0 0 H2 V2 H0 Z M8 0 H10 V2 H8 Z"))
    kinds = [p.kind for p in m.pairs]
    assert kinds == ["morph", "shrink", "morph"]
    shrink = m.pairs[1]
    # the middle box shrinks into the partner of its nearest neighbour (the left box, first of a tie)
    assert 0 < shrink.point[0] < 2 and 0 < shrink.point[1] < 2
    np.testing.assert_allclose(shrink.P1 - shrink.point, SHRINK_SCALE * (shrink.P0 - shrink.point), atol=1e-12)
    m = prepare_inputs(path_svg("M0 0 H2 V2 H0 Z M8 0 H10 V2 H8 Z"), path_svg(THREE_BOXES))
    assert [p.kind for p in m.pairs] == ["morph", "morph", "grow"]
    assert any("target subpath 1 is born from source subpath 0" in n for n in m.notes)


def test_list_order_does_not_matter():
    boxes = ["M0 0 H2 V2 H0 Z", "M4 0 H6 V3 H4 Z", "M8 0 H10 V4 H8 Z"]
    a = _paths(" ".join(boxes))
    b = _paths(" ".join(reversed(boxes)))
    assert pair_subpaths(a, b) == [(0, 2), (1, 1), (2, 0)]


def test_new_hole_is_born_inside_its_contour_away_from_the_other_hole():
    two_holes = "M0 0 H10 V10 H0 Z M1 1 V4 H4 V1 Z M6 6 V9 H9 V6 Z"
    m = match_parts(_paths(RING), _paths(two_holes))
    (born,) = [p for p in m.pairs if p.kind == "grow"]
    outer, hole = m.source[0].polygon, m.source[1].polygon
    assert points_in_polygon(born.seed[None], outer)[0] and not points_in_polygon(born.seed[None], hole)[0]
    assert born.how.startswith(f"target subpath {born.target} (a hole of subpath 0) is born inside source subpath 0")


def test_time_reversal_swaps_births_and_deaths():
    a, b = _paths(RING), _paths("M0 0 H10 V10 H0 Z M1 1 V4 H4 V1 Z M6 6 V9 H9 V6 Z")
    fwd, back = match_parts(a, b), match_parts(b, a)
    swap = {"grow": "shrink", "shrink": "grow", "morph": "morph"}
    assert {(p.source, p.target, p.kind) for p in fwd.pairs} == {
        (p.target, p.source, swap[p.kind]) for p in back.pairs}
    seeds = {p.target: p.seed for p in fwd.pairs if p.kind == "grow"}
    for p in back.pairs:
        if p.kind == "shrink":
            np.testing.assert_array_equal(p.seed, seeds[p.source])


def test_a_thousand_parts_cost_a_bounded_number_of_tests():
    # 1,000 tiny squares in one path: the nesting is found with a few thousand box
    # tests and one point-in-polygon test per real candidate, not k^2
    d = " ".join(f"M{(i % 32) * 3} {(i // 32) * 3}h1v1h-1z" for i in range(1000))
    polys = [s.polygon for s in describe(_paths(d))]
    nest = containment(polys)
    assert nest.tests == 0 and nest.depths.max() == 0
    lo = np.array([P.min(axis=0) for P in polys])
    pairs, tests = box_pairs(np.concatenate([lo, lo + 0.5]), np.concatenate([lo + 1, lo + 0.5]))
    assert tests <= 4 * 2000
    assert len(pairs) == 1000  # each square with its own centre point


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
    # a real cusp: a line meeting a semicircle tangentially at (10, 10)
    cusp = "M2 10 L10 10 A4 4 0 0 1 10 2 L2 2 Z"
    with pytest.raises(NotRegularError, match=r'^b.svg: <path id="p">, segment 2 at \(10, 10\) is a cusp') as info:
        prepare_inputs(("a.svg", path_svg("M0 0 H10 V10 H0 Z")), ("b.svg", path_svg(cusp)))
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


def test_parts_with_different_turning_numbers_are_never_matched():
    # a bow tie (turning number 0) cannot morph into a square (1): it dies, the square is born
    bowtie_and_box = "M0 0 H4 V4 H0 Z M10 0 L14 4 L14 0 L10 4 Z"
    two_boxes = "M0 0 H4 V4 H0 Z M10 0 H14 V4 H10 Z"
    assert pair_subpaths(_paths(bowtie_and_box), _paths(two_boxes)) == [(0, 0), (1, None), (None, 1)]
    assert [s.turning for s in describe(_paths(bowtie_and_box))] == [1, 0]


def test_a_part_with_no_matched_neighbour_grows_from_its_own_centre():
    bowtie = "M10 0 L14 4 L14 0 L10 4 Z"
    m = match_parts(_paths(bowtie), _paths("M0 0 H4 V4 H0 Z"))
    assert [(p.source, p.target, p.kind) for p in m.pairs] == [(0, None, "shrink"), (None, 0, "grow")]
    grow = m.pairs[1]
    assert grow.how == "target subpath 0 is born from its own centre"
    np.testing.assert_allclose(grow.seed, (12, 2), atol=0.05)  # its centre (of the probe points), in the source's box fit


# A bin drawn as Adwaita draws it: the lid bar over the top of a U-shaped body,
# and a slot inside the body's opening; three paths of one paint.
BIN_LID = "M1 3 H15 V5 H1 Z"
BIN_BODY = "M4 4 V14 H12 V4 H14 V16 H2 V4 Z"
BIN_SLOT = "M7 7 V12 H6 V7 Z"


@pytest.mark.parametrize(
    "d, parents",
    [
        (f"{BIN_LID} {BIN_BODY} {BIN_SLOT}", [-1, -1, -1]),  # overlapping pieces are no holes
        ("M0 0 H10 V10 H0 Z M2 2 H4 V4 H2 Z", [-1, -1]),  # nonzero, same direction: filled, not a hole
        ("M0 0 H10 V10 H0 Z M2 2 V4 H4 V2 Z", [-1, 0]),  # drawn the other way: a hole
        ("M0 0 H10 V10 H0 Z M1 1 V9 H9 V1 Z M3 3 H7 V7 H3 Z", [-1, 0, 1]),  # an island in the hole
    ],
)
def test_parents_follow_what_the_renderer_fills(d, parents):
    assert [s.parent for s in describe(_paths(d))] == parents


def test_overlapping_paths_of_one_paint_all_morph_from_their_own_shape():
    doc = svg(f'<g fill="#2e3436"><path d="{BIN_LID}"/><path d="{BIN_BODY}"/><path d="{BIN_SLOT}"/></g>',
              'viewBox="0 0 16 16"')
    box = path_svg("M2 2 H14 V14 H2 Z")
    inputs = prepare_inputs(doc, box)
    # Every source part is there at t = 0, none of them as a hole of another.
    assert sorted(round(abs(_area(p.P0)), 6) for p in inputs.pairs) == [5.0, 28.0, 64.0]
    assert all(p.parent is None or p.parent < 0 for p in inputs.pairs)


def _area(P):
    x, y = P[:, 0], P[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
