"""Sampling curves into corresponding polygons: corners, counts, parameters, modes."""

import numpy as np
import pytest

from io_svg.read import read_shape
from io_svg.sample import DEFAULT_SAMPLES, MERGE_TOL, Curve, sample_pair
from morphcore.errors import InputError, LimitError
from morphcore.polygon import check_regular, turning_number

from .iosvg_common import S_TOL, path_svg, svg

SQUARE = "M0 0 H10 V10 H0 Z"  # CCW in y-down screen terms is irrelevant: tau = +1 here
SQUARE_CW = "M0 0 V10 H10 V0 Z"
CIRCLE = '<circle cx="0" cy="0" r="5"/>'
TRIANGLE = "M0 0 L12 0 L3 7 Z"


def _path(d=None, body=None):
    return read_shape(path_svg(d) if d is not None else svg(body)).subpaths[0]


def _has_point(P, xy, tol=1e-9):
    return bool(np.any(np.hypot(P[:, 0] - xy[0], P[:, 1] - xy[1]) < tol))


def test_corners_of_both_curves_are_vertices():
    res = sample_pair(_path(TRIANGLE), _path(body=CIRCLE), samples=50, align="none")
    for corner in [(0, 0), (12, 0), (3, 7)]:
        assert _has_point(res.P0, corner)
    # the triangle's corners appear at the same s on the circle: s values are shared
    assert len(res.P0) == len(res.P1) == len(res.s)


@pytest.mark.parametrize("samples", [16, 97, 400])
def test_vertex_count_is_samples_plus_unmatched_corners(samples):
    res = sample_pair(_path(body=CIRCLE), _path(body=CIRCLE), samples=samples, align="none")
    assert len(res.s) == samples  # a circle has no corners, and 16 chords keep its turning
    np.testing.assert_allclose(res.s, np.arange(samples) / samples, atol=1e-12)


def test_too_few_samples_get_the_vertices_the_turning_number_needs():
    # 3 uniform points on a circle are a triangle; chords within MAX_CHORD_ANGLE (22.5
    # degrees) of the tangents they replace need 30-degree arcs: each third halved twice
    res = sample_pair(_path(body=CIRCLE), _path(body=CIRCLE), samples=3, align="none")
    assert len(res.s) == 12
    assert turning_number(res.P0) == 1


def test_s_parameters_are_normalised_arc_length():
    res = sample_pair(_path(SQUARE), _path(SQUARE), samples=8, align="none")
    np.testing.assert_allclose(res.s, np.arange(8) / 8, atol=S_TOL)
    np.testing.assert_allclose(res.P0[2], (10, 0), atol=1e-9)  # s = 1/4: the second corner
    assert np.all(np.diff(res.s) > MERGE_TOL)


def test_default_sampling_is_adaptive():
    # a circle of radius 5 within DEFAULT_TOLERANCE * 10 needs 64 chords; a square needs
    # only its corners; both curves share one set of parameters
    res = sample_pair(_path(body=CIRCLE), _path(body=CIRCLE), align="none")
    assert len(res.s) == 64
    assert sample_pair(_path(SQUARE), _path(SQUARE), align="none").s.size == 4
    res = sample_pair(_path(SQUARE), _path(body=CIRCLE), align="none")
    assert len(res.P0) == len(res.P1) == 64
    assert DEFAULT_SAMPLES == 400  # the start-point search's resolution


def test_points_lie_on_the_curve():
    c = Curve(_path("M0 0 C0 10 10 10 10 0 A5 5 0 0 1 0 0 Z"))
    pts = c.points(np.linspace(0, 1, 333, endpoint=False))
    path = _path("M0 0 C0 10 10 10 10 0 A5 5 0 0 1 0 0 Z")
    ref = np.array([path.point(T) for T in np.linspace(0, 1, 4001)])
    d = np.min(np.abs(ref[None, :] - (pts[:, 0] + 1j * pts[:, 1])[:, None]), axis=1)
    assert d.max() < 0.02


def test_arc_length_matches_svgpathtools():
    path = _path("M0 0 C0 10 10 10 10 0 A5 3 20 0 1 0 0 Z")
    assert Curve(path).length == pytest.approx(path.length(), rel=1e-4)


def test_orientation_fix_reverses_target_with_note():
    res = sample_pair(_path(SQUARE), _path(SQUARE_CW), samples=40)
    assert res.reversed
    assert "opposite direction" in res.notes[0]
    assert turning_number(res.P0) == turning_number(res.P1)


def test_same_orientation_no_note():
    res = sample_pair(_path(SQUARE), _path(TRIANGLE), samples=40)
    assert not res.reversed and res.notes == []


@pytest.mark.parametrize("align", ["angle", "position"])
def test_align_recovers_the_start_point(align):
    # the same square, drawn from its third corner: the alignment must undo that
    res = sample_pair(_path(SQUARE), _path("M10 10 H0 V0 H10 Z"), samples=40, align=align)
    np.testing.assert_allclose(res.P0, res.P1, atol=1e-9)
    assert res.shift == pytest.approx(0.5)


def test_align_none_keeps_start():
    res = sample_pair(_path(SQUARE), _path("M10 10 H0 V0 H10 Z"), samples=40, align="none")
    np.testing.assert_allclose(res.P1[0], (10, 10))


def test_align_angle_on_real_shapes_is_regular():
    a = read_shape("tests/data/corpus/simple-icons/bulma.svg").subpaths[0]
    b = read_shape("tests/data/corpus/bootstrap/star-fill.svg").subpaths[0]
    res = sample_pair(a, b)
    check_regular(res.P0)
    check_regular(res.P1)


def test_nodes_segment_i_to_segment_i():
    res = sample_pair(_path("M0 0 H10 V10 H0 Z"), _path("M0 0 H30 V5 H0 Z"), samples=40, correspondence="nodes")
    # every joint of one is at the same index as the joint of the other
    for a, b in [((0, 0), (0, 0)), ((10, 0), (30, 0)), ((10, 10), (30, 5)), ((0, 10), (0, 5))]:
        i = int(np.argmin(np.hypot(*(res.P0 - a).T)))
        np.testing.assert_allclose(res.P1[i], b, atol=1e-9)


def test_nodes_needs_same_segment_count():
    with pytest.raises(InputError, match="same number of segments; the source has 4 and target has 3"):
        sample_pair(_path(SQUARE), _path(TRIANGLE), correspondence="nodes")


def _anchors(**kw):
    return [(k, np.array(v, float)) for k, v in kw.items()]


def test_anchors_correspond():
    src, tgt = _path(SQUARE), _path("M0 0 H40 V10 H0 Z")
    a0 = _anchors(a=(10, 0), b=(10, 10), c=(0, 5))
    a1 = _anchors(a=(40, 0), b=(20, 10), c=(0, 5))
    res = sample_pair(src, tgt, samples=40, correspondence="anchors", anchors0=a0, anchors1=a1)
    for (_, p), (_, q) in zip(a0, a1):
        i = int(np.argmin(np.hypot(*(res.P0 - p).T)))
        assert np.hypot(*(res.P0[i] - p)) < 1e-6
        np.testing.assert_allclose(res.P1[i], q, atol=1e-6)
    check_regular(res.P0)
    check_regular(res.P1)


def test_anchor_snapped_to_nearest_point():
    res = sample_pair(_path(SQUARE), _path(SQUARE), samples=20, correspondence="anchors",
                      anchors0=_anchors(a=(5, -1)), anchors1=_anchors(a=(5, 0.5)))
    np.testing.assert_allclose(res.P0[0], (5, 0), atol=1e-6)
    np.testing.assert_allclose(res.P1[0], (5, 0), atol=1e-6)


@pytest.mark.parametrize(
    "a0, a1, match",
    [
        (_anchors(a=(10, 0), b=(0, 10)), _anchors(a=(10, 0)), "anchor 'b' is in the source but missing in target"),
        (_anchors(a=(10, 0)), _anchors(a=(10, 0), z=(0, 10)), "anchor 'z' is in target but missing in the source"),
        ([("a", np.array([10, 0.0])), ("a", np.array([0, 10.0]))], _anchors(a=(10, 0)), "two anchors named 'a'"),
        (_anchors(a=(10, 0), b=(10, 10), c=(0, 10)), _anchors(a=(10, 0), b=(0, 10), c=(10, 10)),
         "anchor 'c' is out of order"),
        ([], [], "none were found"),
    ],
)
def test_anchor_errors(a0, a1, match):
    with pytest.raises(InputError, match=match):
        sample_pair(_path(SQUARE), _path(SQUARE), correspondence="anchors", anchors0=a0, anchors1=a1)


@pytest.mark.parametrize(
    "kw, err, match",
    [
        ({"samples": 2}, InputError, "at least 3, not 2"),
        ({"samples": 10**7}, LimitError, "above the limit"),
        ({"align": "best"}, InputError, "'best' is not a valid align option, must be one of angle, position, none"),
        ({"correspondence": "magic"}, InputError, "'magic' is not a valid correspondence option"),
    ],
)
def test_bad_options(kw, err, match):
    with pytest.raises(err, match=match):
        sample_pair(_path(SQUARE), _path(SQUARE), **kw)
