"""Property tests of compound morphs: random nested shapes, a contour with k holes
morphed into one with m holes.

- every frame keeps every hole inside its contour and off the other holes
  (checked on the frames, vertex by vertex, by the test's own ray casting);
- time reversal swaps births and deaths exactly: the same pairs the other way
  round, every "grow" a "shrink" and back, with the same seed points.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from regmorph_cli.morph import run_pairs
from regmorph_cli.parts import settle_parts
from io_svg import prepare_inputs
from io_svg.pairing import match_parts
from io_svg.read import read_shape
from tests.profiles import examples

from .test_compound import nesting_breaks

#: Hole slots around the centre (angles 2 pi k / SLOTS), at SLOT_RADIUS x R, of radius HOLE_RADIUS x R.
SLOTS, SLOT_RADIUS, HOLE_RADIUS = 6, 0.45, 0.12
#: Frames and samples per subpath of each random morph (kept small: many examples).
TIMES = np.linspace(0.0, 1.0, 9)
SAMPLES = 64


def _polygon_d(points: np.ndarray) -> str:
    return "M" + " L".join(f"{x:.4f} {y:.4f}" for x, y in points) + " Z"


@st.composite
def nested_shapes(draw):
    """SVG path data of a wobbly contour with holes in some of its slots."""
    R = draw(st.floats(5, 50))
    cx, cy = draw(st.floats(-20, 20)), draw(st.floats(-20, 20))
    a2, a3 = draw(st.floats(0, 0.15)), draw(st.floats(0, 0.15))
    p2, p3, rot = (draw(st.floats(0, 2 * np.pi)) for _ in range(3))
    th = np.linspace(0, 2 * np.pi, 48, endpoint=False)
    r = R * (1 + a2 * np.cos(2 * th + p2) + a3 * np.cos(3 * th + p3))
    outer = np.c_[cx + r * np.cos(th), cy + r * np.sin(th)]
    slots = draw(st.lists(st.integers(0, SLOTS - 1), unique=True, max_size=4))
    d = [_polygon_d(outer)]
    ph = np.linspace(0, 2 * np.pi, 10, endpoint=False)[::-1]  # holes drawn the other way round
    for k in slots:
        ang = rot + 2 * np.pi * k / SLOTS
        rho = HOLE_RADIUS * R * draw(st.floats(0.6, 1.0))
        hx, hy = cx + SLOT_RADIUS * R * np.cos(ang), cy + SLOT_RADIUS * R * np.sin(ang)
        d.append(_polygon_d(np.c_[hx + rho * np.cos(ph), hy + rho * np.sin(ph)]))
    return " ".join(d)


def _svg(d: str) -> bytes:
    return f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>'.encode()


@examples(40)
@given(nested_shapes(), nested_shapes())
def test_every_frame_keeps_every_hole_inside_its_contour(a, b):
    inputs = prepare_inputs(("a.svg", _svg(a)), ("b.svg", _svg(b)), samples=SAMPLES)
    results = run_pairs(inputs, TIMES)
    check = settle_parts(inputs, results, crossings=False)
    frames = [[m.frames[f] for m in results] for f in range(len(TIMES))]
    parents = [p.parent for p in inputs.pairs]
    assert nesting_breaks(frames, parents) == []
    assert check.nesting_ok
    assert all(m.certificates.all_regular for m in results)


@examples(40)
@given(nested_shapes(), nested_shapes())
def test_time_reversal_swaps_births_and_deaths(a, b):
    pa, pb = read_shape(_svg(a)).subpaths, read_shape(_svg(b)).subpaths
    fwd, back = match_parts(pa, pb), match_parts(pb, pa)
    swap = {"grow": "shrink", "shrink": "grow", "morph": "morph"}
    assert {(p.source, p.target, p.kind) for p in fwd.pairs} == {
        (p.target, p.source, swap[p.kind]) for p in back.pairs}
    seeds = {(p.source, p.target): p.seed for p in fwd.pairs if p.kind != "morph"}
    for p in back.pairs:
        if p.kind != "morph":
            np.testing.assert_array_equal(p.seed, seeds[(p.target, p.source)])
