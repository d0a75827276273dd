"""Reading shapes: every path command, every shape element, styles, errors."""


import numpy as np
import pytest

from io_svg.read import read_shape
from morphcore.errors import InputError, LimitError

from .iosvg_common import COORD_TOL, path_svg, svg, vertices

SQUARE = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)

# d strings that all draw the square (0,0) (10,0) (10,10) (0,10)
SQUARE_PATHS = {
    "M L abs": "M0 0 L10 0 L10 10 L0 10 Z",
    "m l rel": "m0 0 l10 0 l0 10 l-10 0 z",
    "implicit L after M": "M0 0 10 0 10 10 0 10 Z",
    "implicit l after m": "m0 0 10 0 0 10 -10 0z",
    "implicit L repeats": "M0 0 L10 0 10 10 0 10 Z",
    "H V abs": "M0 0 H10 V10 H0 Z",
    "h v rel": "M0 0 h10 v10 h-10 z",
    "commas and spaces": " M 0,0 , L 10,0 L10 , 10 L 0 10 Z ",
    "no separators": "M0,0L10,0L10,10L0,10Z",
    "explicit closing line": "M0 0 L10 0 L10 10 L0 10 L0 0 Z",
    "ends at start without Z": "M0 0 L10 0 L10 10 L0 10 L0 0",
    "exponent numbers": "M0e0 0 L1e1 0 L1E1 1e1 L0 10 Z",
    "zero-length segment dropped": "M0 0 L10 0 L10 0 L10 10 L0 10 Z",
    "lone moveto ignored": "M50 50 M0 0 L10 0 L10 10 L0 10 Z",
}


@pytest.mark.parametrize("d", list(SQUARE_PATHS.values()), ids=list(SQUARE_PATHS))
def test_square_path_variants(d):
    shape = read_shape(path_svg(d))
    assert len(shape.subpaths) == 1
    np.testing.assert_allclose(vertices(shape.subpaths[0]), SQUARE, atol=COORD_TOL)


# (d, expected segment type names, expected end points of each segment)
CURVES = [
    ("M0 0 C0 5 5 10 10 10 L10 0 Z", ["CubicBezier", "Line", "Line"], [10 + 10j, 10, 0]),
    ("M0 0 c0 5 5 10 10 10 L10 0 Z", ["CubicBezier", "Line", "Line"], [10 + 10j, 10, 0]),
    ("M0 0 C0 5 5 10 10 10 S20 5 20 0 Z", ["CubicBezier", "CubicBezier", "Line"], [10 + 10j, 20, 0]),
    ("M0 0 C0 5 5 10 10 10 s10 -5 10 -10 Z", ["CubicBezier", "CubicBezier", "Line"], [10 + 10j, 20, 0]),
    ("M0 0 Q5 10 10 0 Z", ["QuadraticBezier", "Line"], [10, 0]),
    ("M0 0 q5 10 10 0 z", ["QuadraticBezier", "Line"], [10, 0]),
    ("M0 0 Q5 10 10 0 T20 0 L20 -5 Z", ["QuadraticBezier", "QuadraticBezier", "Line", "Line"], [10, 20, 20 - 5j, 0]),
    ("M0 0 Q5 10 10 0 t10 0 L20 -5 Z", ["QuadraticBezier", "QuadraticBezier", "Line", "Line"], [10, 20, 20 - 5j, 0]),
    ("M0 0 Q5 10 10 0 10 0 20 0 L20 -5 Z", ["QuadraticBezier", "QuadraticBezier", "Line", "Line"], [10, 20, 20 - 5j, 0]),
    ("M0 0 A5 5 0 0 1 10 0 Z", ["Arc", "Line"], [10, 0]),
    ("M0 0 a5 5 0 0 1 10 0 z", ["Arc", "Line"], [10, 0]),
    ("M0 0 a5 5 0 0110 0z", ["Arc", "Line"], [10, 0]),  # compact flags
    ("M0 0 A5 5 0 1 1 10 0 5 5 0 1 1 0 0 Z", ["Arc", "Arc"], [10, 0]),  # implicit repeat
    ("M0 0 A0 5 0 0 1 10 0 L5 5 Z", ["Line", "Line", "Line"], [10, 5 + 5j, 0]),  # zero radius -> line
    ("M0 0 A1 1 0 0 1 10 0 L5 5 Z", ["Arc", "Line", "Line"], [10, 5 + 5j, 0]),  # radius too small: scaled up
    ("M0 0 A5 5 0 0 1 0 0 L10 0 L5 5 Z", ["Line", "Line", "Line"], [10, 5 + 5j, 0]),  # arc to itself: nothing
    ("M0 0 A-5 -5 0 0 1 10 0 Z", ["Arc", "Line"], [10, 0]),  # negative radii: absolute value
]


@pytest.mark.parametrize("d, kinds, ends", CURVES, ids=[c[0] for c in CURVES])
def test_curve_commands(d, kinds, ends):
    (path,) = read_shape(path_svg(d)).subpaths
    assert [type(s).__name__ for s in path] == kinds
    np.testing.assert_allclose([s.end for s in path], ends, atol=COORD_TOL)


def test_implicit_h_repeats():
    (path,) = read_shape(path_svg("M0 0 H5 10 V10 H0 Z")).subpaths
    np.testing.assert_allclose(vertices(path), [(0, 0), (5, 0), (10, 0), (10, 10), (0, 10)], atol=COORD_TOL)


def test_smooth_cubic_reflects_control_point():
    (path,) = read_shape(path_svg("M0 0 C0 5 5 10 10 10 S20 5 20 0 Z")).subpaths
    assert path[1].control1 == pytest.approx(15 + 10j)


def test_smooth_without_previous_curve_uses_current_point():
    (path,) = read_shape(path_svg("M0 0 S5 10 10 0 Z")).subpaths
    assert path[0].control1 == 0


def test_semicircle_arc_geometry():
    (path,) = read_shape(path_svg("M0 0 A5 5 0 0 1 10 0 Z")).subpaths
    arc = path[0]
    assert arc.center == pytest.approx(5 + 0j, abs=1e-9)
    assert abs(arc.point(0.5) - 5) == pytest.approx(5)


def test_subpaths_after_z_without_moveto():
    shape = read_shape(path_svg("M0 0 h10 v10 h-10 z l-5 -5 h3 z"))
    assert len(shape.subpaths) == 2
    assert shape.subpaths[1].start == 0


SHAPES = [
    ('<rect x="1" y="2" width="10" height="5"/>', "rect", [(1, 2), (11, 2), (11, 7), (1, 7)]),
    ('<polygon points="0,0 10,0 5,8"/>', "polygon", [(0, 0), (10, 0), (5, 8)]),
    ('<polygon points="0 0 10 0 5 8 0 0"/>', "polygon", [(0, 0), (10, 0), (5, 8)]),
    ('<polyline points="0,0 10,0 5,8 0,0"/>', "polyline", [(0, 0), (10, 0), (5, 8)]),
]


@pytest.mark.parametrize("body, tag, corners", SHAPES, ids=[s[1] + str(i) for i, s in enumerate(SHAPES)])
def test_straight_shape_elements(body, tag, corners):
    shape = read_shape(svg(body))
    assert shape.tag == tag
    np.testing.assert_allclose(vertices(shape.subpaths[0]), corners, atol=COORD_TOL)


@pytest.mark.parametrize(
    "body, centre, radii",
    [
        ('<circle cx="5" cy="6" r="3"/>', 5 + 6j, (3, 3)),
        ('<ellipse cx="5" cy="6" rx="3" ry="2"/>', 5 + 6j, (3, 2)),
        ('<ellipse cx="5" cy="6" rx="3"/>', 5 + 6j, (3, 3)),  # missing ry = rx
    ],
)
def test_round_shape_elements(body, centre, radii):
    (path,) = read_shape(svg(body)).subpaths
    assert len(path) == 4
    pts = np.array([path.point(t) for t in np.linspace(0, 1, 50)])
    rx, ry = radii
    np.testing.assert_allclose(((pts.real - centre.real) / rx) ** 2 + ((pts.imag - centre.imag) / ry) ** 2, 1, atol=1e-9)
    assert path.start == pytest.approx(centre + rx)  # SVG: starts at (cx + rx, cy)


@pytest.mark.parametrize(
    "attrs, rx, ry",
    [('rx="2"', 2, 2), ('ry="3"', 3, 2.5), ('rx="2" ry="1"', 2, 1), ('rx="50" ry="50"', 5, 2.5), ('rx="-1" ry="1"', 1, 1)],
)
def test_rounded_rect(attrs, rx, ry):
    (path,) = read_shape(svg(f'<rect width="10" height="5" {attrs}/>')).subpaths
    arcs = [s for s in path if type(s).__name__ == "Arc"]
    assert len(arcs) == 4
    assert arcs[0].radius == pytest.approx(complex(rx, ry))


def test_units_and_percent():
    (path,) = read_shape(svg('<rect width="1in" height="50%"/>', 'viewBox="0 0 200 100"')).subpaths
    np.testing.assert_allclose(vertices(path)[2], (96, 50))


def test_the_drawing_and_select():
    # The drawing is every visible shape (issue 11): the unstroked line draws nothing.
    body = '<line x1="0" y1="0" x2="5" y2="5"/><rect id="a" width="1" height="1"/><circle id="b" r="2"/>'
    whole = read_shape(svg(body))
    assert (whole.id, whole.element, len(whole.subpaths)) == (None, "the drawing (2 shapes)", 2)
    assert whole.notes == []
    assert read_shape(svg(body), select="a").id == "a"
    assert read_shape(svg(body), select="#b").tag == "circle"
    assert read_shape(svg(body), select="2").tag == "circle"


def test_subpath_selection():
    d = "M0 0 h10 v10 h-10 z M20 0 h5 v5 h-5 z"
    assert len(read_shape(path_svg(d)).subpaths) == 2
    (only,) = read_shape(path_svg(d), subpath=1).subpaths
    assert only.start == 20


def test_skipped_containers_and_display_none():
    body = ('<defs><rect id="d" width="9" height="9"/></defs><clipPath><rect width="8" height="8"/></clipPath>'
            '<mask><rect width="7" height="7"/></mask><symbol><rect width="6" height="6"/></symbol>'
            '<marker><rect width="5" height="5"/></marker><pattern><rect width="4" height="4"/></pattern>'
            '<g display="none"><rect width="3" height="3"/></g><rect style="display:none" width="2" height="2"/>'
            '<rect id="real" width="1" height="1"/>')
    assert read_shape(svg(body)).id == "real"


def test_anchor_markers_are_not_the_shape():
    body = '<circle data-anchor="a" cx="1" cy="1" r="0.1"/><rect id="r" width="4" height="4" data-diagonals="a:b"/>'
    shape = read_shape(svg(body))
    assert shape.id == "r"
    assert shape.diagonals == "a:b"
    assert [a.name for a in shape.anchors] == ["a"]
    np.testing.assert_allclose(shape.anchors[0].point, (1, 1))


def test_style_inheritance():
    body = ('<g fill="red" stroke="blue" style="stroke-width:3" opacity="0.5">'
            '<g fill-rule="evenodd"><path opacity="0.5" style="fill:#00ff00" d="M0 0 h1 v1 z"/></g></g>')
    st = read_shape(svg(body)).style
    assert (st.fill, st.stroke, st.stroke_width, st.fill_rule) == ("#00ff00", "#0000ff", 3.0, "evenodd")
    assert st.opacity == pytest.approx(0.25)


def test_default_style():
    st = read_shape(path_svg("M0 0 h1 v1 z")).style
    assert (st.fill, st.fill_rule, st.stroke) == ("#000000", "nonzero", "none")


def test_document_size():
    doc = read_shape(svg('<rect width="1" height="1"/>', 'width="48" height="24" viewBox="0 0 16 8"')).document
    assert doc.viewbox == (0, 0, 16, 8) and (doc.width, doc.height) == (48, 24)


BAD = [
    (path_svg("M 10"), "cannot be parsed: expected a number"),
    (path_svg("L 10 10"), "must start with a moveto"),
    (path_svg("M0 0 L10"), "expected a number"),
    (path_svg("M0 0 X10 10"), "unknown command 'X'"),
    (path_svg("M0 0 L10 0 L5 5 Z 3 4"), "numbers after Z"),
    (path_svg("M0 0 A5 5 0 2 1 10 0 Z"), "arc flag"),
    (path_svg("M0 0 L1e999 0 L5 5 Z"), "NaN or infinite"),
    (svg('<path d="M0 0 L10 0 L10 10" fill="none" stroke="red"/>'),
     "open path that is only stroked.*closing it silently would change the shape"),
    (svg('<polyline points="0,0 10,0 5,8" fill="none" stroke="red"/>'), "open path"),
    (svg('<line x1="0" y1="0" x2="1" y2="1" stroke="red"/>'), r"a <line> \(an open path\)"),
    (svg('<line x1="0" y1="0" x2="1" y2="1"/>'), "no visible shape: line #1 draws nothing"),
    (path_svg(""), "no closed shape"),
    (svg(""), "no closed shape"),
    (path_svg("M5 5 Z"), "no closed shape"),
    (path_svg("M0 0 L10 0 L20 0 Z"), "zero area"),
    (svg('<text>hello</text>'), "<text> element.*convert it to a path"),
    (svg('<image href="x.png" width="5" height="5"/>'), "<image> element"),
    (svg('<rect width="0" height="5"/>'), "expected both positive"),
    (svg('<rect width="-1" height="5"/>'), "expected both positive"),
    (svg('<circle r="0"/>'), "expected a positive radius"),
    (svg('<circle r="-1"/>'), "expected a positive radius"),
    (svg('<rect width="abc" height="5"/>'), "expected a number with an optional unit"),
    (svg('<polygon points="0,0 1"/>'), "odd number of coordinates"),
    (svg('<polygon points="0,0 1,1 nan,3"/>'), "not a number"),
    (svg('<rect transform="rotate(" width="1" height="1"/>'), "transform that cannot be parsed"),
    (svg('<rect transform="spin(3)" width="1" height="1"/>'), "unknown transform function 'spin'"),
    (svg('<rect transform="scale(1,2,3)" width="1" height="1"/>'), "3 arguments; expected 1 or 2"),
    (svg('<rect transform="translate(a)" width="1" height="1"/>'), "not numbers"),
    (svg('<g transform="matrix(1 0 0 1 0)"><rect width="1" height="1"/></g>'), r"<g> has|g #1 has"),
    (svg('<rect transform="scale(1e308) scale(1e308)" width="1" height="1"/>'), "NaN or infinite"),
]


@pytest.mark.parametrize("doc, match", BAD, ids=[b[1][:40] for b in BAD])
def test_bad_inputs(doc, match):
    with pytest.raises(InputError, match=match) as info:
        read_shape(doc, name="bad.svg")
    assert info.value.source == "bad.svg"


def test_select_errors():
    doc = svg('<rect id="a" width="1" height="1"/><text id="t">x</text>')
    with pytest.raises(InputError, match="no element with id 'zz' draws a shape; the file has ids a, t "
                                         "and 1 visible shape"):
        read_shape(doc, select="zz")
    with pytest.raises(InputError, match="<text> element"):
        read_shape(doc, select="t")
    with pytest.raises(InputError, match=r"has 1 subpaths \(0..0\), not subpath 3"):
        read_shape(doc, subpath=3)


def test_error_names_element_by_id_or_position():
    with pytest.raises(InputError, match='<path id="p">'):
        read_shape(path_svg("M 10"))
    with pytest.raises(InputError, match="path #2"):
        read_shape(svg('<path d="M0 0 h1 v1"/><path d="M 10"/>'), select="2")
    # in the whole drawing, an element that cannot be read is left out, as a renderer does
    shape = read_shape(svg('<path d="M0 0 h1 v1"/><path d="M 10"/>'))
    assert shape.element == "path #1"
    assert shape.notes[1].startswith("skipped path #2, which cannot be drawn: it has path data that cannot be parsed")


def test_segment_limit():
    d = "M0 0 " + "l1 0 " * 100_001 + "z"
    with pytest.raises(LimitError, match="limit of 100000"):
        read_shape(path_svg(d))


def test_rounding_gap_before_z_is_snapped_not_a_cusp():
    # like simple-icons' marvelapp: the last curve ends 0.001 from the start
    (path,) = read_shape(path_svg("M10.339 8.13 c5 0 5 10 0 10 c-5 0 -5 -10 .001 -10 z")).subpaths
    assert len(path) == 2
    assert path[-1].end == path[0].start
