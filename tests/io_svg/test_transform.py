"""Transforms: every SVG transform function, lists, nesting, and composition."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from io_svg.read import read_shape
from io_svg.transform import apply, parse_transform, viewport_transform
from morphcore.errors import InputError

from .iosvg_common import COORD_TOL, svg, vertices

C, S = math.cos(math.radians(30)), math.sin(math.radians(30))
T30 = math.tan(math.radians(30))

# (transform, image of the point (1, 2))
CASES = [
    ("", (1, 2)),
    ("   ", (1, 2)),
    ("translate(10)", (11, 2)),
    ("translate(10, 20)", (11, 22)),
    ("translate(10 20)", (11, 22)),
    ("scale(2)", (2, 4)),
    ("scale(2, 3)", (2, 6)),
    ("rotate(90)", (-2, 1)),
    ("rotate(30)", (C - 2 * S, S + 2 * C)),
    ("rotate(90 1 1)", (0, 1)),
    ("skewX(30)", (1 + 2 * T30, 2)),
    ("skewY(30)", (1, 2 + T30)),
    ("matrix(1 0 0 1 5 6)", (6, 8)),
    ("matrix(1,2,3,4,5,6)", (1 + 6 + 5, 2 + 8 + 6)),
    ("matrix(1-2 3-4 5 6)", (1 + 6 + 5, -2 - 8 + 6)),
    ("translate(10) scale(2)", (12, 4)),
    ("translate(10),scale(2)", (12, 4)),
    ("scale(2) translate(10)", (22, 4)),
    ("translate(1e1)", (11, 2)),
]


@pytest.mark.parametrize("text, expected", CASES, ids=[c[0] or "empty" for c in CASES])
def test_transform_functions(text, expected):
    np.testing.assert_allclose(apply(parse_transform(text), [1, 2]), expected, atol=1e-12)


@pytest.mark.parametrize(
    "text, match",
    [
        ("rotate(", "cannot be parsed"),
        ("foo(1)", "unknown transform function 'foo'"),
        ("rotate(1 2)", "2 arguments; expected 1 or 3"),
        ("matrix(1 2 3)", "3 arguments; expected 6"),
        ("translate()", "0 arguments"),
        ("translate(1px)", "not numbers"),
        ("scale(2) junk", "cannot be parsed"),
    ],
)
def test_bad_transforms(text, match):
    with pytest.raises(InputError, match=match):
        parse_transform(text, '<g id="x">')


def test_nested_groups_and_element_transform():
    body = ('<g transform="translate(100 0)"><g transform="scale(2)">'
            '<rect transform="rotate(90)" width="1" height="1"/></g></g>')
    (path,) = read_shape(svg(body)).subpaths
    np.testing.assert_allclose(vertices(path), [(100, 0), (100, 2), (98, 2), (98, 0)], atol=COORD_TOL)


def test_bad_group_transform_names_the_group():
    body = '<g id="grp" transform="rotate(oops)"><rect width="1" height="1"/></g>'
    with pytest.raises(InputError, match='<g id="grp">'):
        read_shape(svg(body))


def test_arc_under_nonuniform_transform_and_reflection():
    for tr in ("scale(3 1)", "scale(-1 1)", "matrix(1 0.5 0.2 1 3 4)", "skewX(40)"):
        M = parse_transform(tr)
        (path,) = read_shape(svg(f'<circle transform="{tr}" cx="0" cy="0" r="1"/>')).subpaths
        t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
        for s in path:
            for u in np.linspace(0, 1, 7):
                z = s.point(u)
                # pull back through M: the point must lie on the unit circle
                q = np.linalg.solve(M[:2, :2], [z.real - M[0, 2], z.imag - M[1, 2]])
                assert math.hypot(*q) == pytest.approx(1, abs=1e-9), tr
        del t


def test_viewport_meet_and_slice():
    M = viewport_transform((0, 0, 10, 20), 100, 100)  # xMidYMid meet: scale 5, centred in x
    np.testing.assert_allclose(apply(M, [0, 0]), (25, 0))
    M = viewport_transform((0, 0, 10, 20), 100, 100, "xMinYMin slice")
    np.testing.assert_allclose(apply(M, [10, 20]), (100, 200))
    M = viewport_transform((0, 0, 10, 20), 100, 100, "none")
    np.testing.assert_allclose(apply(M, [10, 20]), (100, 100))


finite = st.floats(-5, 5, allow_nan=False)
functions = st.one_of(
    st.builds(lambda x, y: f"translate({x!r} {y!r})", finite, finite),
    st.builds(lambda x, y: f"scale({x!r},{y!r})", st.floats(0.2, 4), st.floats(0.2, 4)),
    st.builds(lambda a, x, y: f"rotate({a!r} {x!r} {y!r})", st.floats(-360, 360), finite, finite),
    st.builds(lambda a: f"skewX({a!r})", st.floats(-60, 60)),
    st.builds(lambda a: f"skewY({a!r})", st.floats(-60, 60)),
)


@settings(max_examples=100, deadline=None)
@given(st.lists(functions, min_size=1, max_size=4), st.lists(functions, min_size=0, max_size=3))
def test_list_equals_nested_groups(outer, inner):
    """transform="A B" on one element equals <g transform="A"><x transform="B">."""
    flat = read_shape(svg(f'<polygon transform="{" ".join(outer + inner)}" points="0,0 3,0 1,2"/>')).subpaths[0]
    nested = read_shape(svg(f'<g transform="{" ".join(outer)}"><polygon transform="{" ".join(inner)}" '
                            f'points="0,0 3,0 1,2"/></g>')).subpaths[0]
    np.testing.assert_allclose(vertices(flat), vertices(nested), atol=1e-9)
