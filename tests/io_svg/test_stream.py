"""The streaming writer gives byte for byte what animated_svg gives; path_d's text."""

from __future__ import annotations

import io

import numpy as np
import pytest

from io_svg.stream import Bounds, bounds_box, write_animated_svg
from io_svg.write import ShapeFrames, animated_svg, path_d, safe_decimals, view_box
from tests.cli.svg_output import polygons_of


def _frames(T, n, seed, scale=1.0, offset=0.0):
    rng = np.random.default_rng(seed)
    s = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + 0.2 * rng.normal(size=(T, 1)) * np.cos(3 * s)
    return offset + scale * np.stack([r * np.cos(s), r * np.sin(s)], axis=-1)


def _blocks(shapes, size):
    """blocks(k): shape k's frames as lists of (size, n_i, 2) arrays, in order."""
    T = shapes[0].subpaths[0].shape[0]
    return lambda k: ([F[lo:lo + size] for F in shapes[k].subpaths] for lo in range(0, T, size))


CASES = {
    "one subpath": dict(subpaths=[[_frames(9, 30, 0)]], fills=None, splines=None),
    "two subpaths, fills": dict(subpaths=[[_frames(6, 20, 1, 50, 10), _frames(6, 8, 2, 5, 30)]],
                                fills=[f"#{i:02x}0000" for i in range(6)], splines=None),
    "two shapes, easing": dict(subpaths=[[_frames(5, 12, 3)], [_frames(5, 7, 4, 3.0, -2.0)]],
                               fills=None, splines=";".join(["0.42 0 0.58 1"] * 4)),
}


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("block", [1, 2, 100])
def test_stream_writes_the_same_bytes(name, block):
    case = CASES[name]
    shapes = [ShapeFrames(sp, {"fill": "#123456", "fill-rule": "evenodd"}, case["fills"], id=f"s{k}")
              for k, sp in enumerate(case["subpaths"])]
    T = shapes[0].subpaths[0].shape[0]
    times = np.linspace(0, 1, T)
    expected = animated_svg(shapes, times, duration=1.5, key_splines=case["splines"])
    bounds = Bounds()
    for s in shapes:
        for F in s.subpaths:
            bounds.add(F)
    box = bounds_box(bounds)
    assert box == view_box(shapes)
    out = io.StringIO()
    write_animated_svg(out, shapes, times, _blocks(shapes, block), box=box, duration=1.5, key_splines=case["splines"])
    assert out.getvalue() == expected


@pytest.mark.parametrize("decimals", [0, 1, 3, 6, 9])
def test_path_d_reads_back_as_the_rounded_polygon(decimals):
    rng = np.random.default_rng(decimals)
    P = rng.normal(size=(40, 2)) * 10
    P[0] = [-1e-12, 5.0]  # rounds to -0: written as 0
    d = path_d([P], decimals)
    (Q,) = polygons_of(d)
    R = np.round(P, int(safe_decimals([P[None]], decimals)[0]))  # more where rounding could touch
    np.testing.assert_allclose(Q, R, rtol=0, atol=1e-9)
    assert d.startswith("M0 5l") and "-0 " not in d
    assert d.count("M") == 1 and d.endswith("z")
