"""Lean output (issue 13): the default animated SVG of every bundled sample pair is at most a
third of what the same command wrote before, and still draws what a dense sampling draws.

Sizes are deterministic (the output is byte for byte the same on every run), so they are
asserted exactly as measured, not timed. The pairs and their sizes before are the table of
bench/output_size.py (the README's "Output size" section), read from there.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"
_spec = importlib.util.spec_from_file_location("output_size", ROOT / "bench" / "output_size.py")
output_size = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(output_size)

#: The default output is at most this share of the size before issue 13.
MAX_SHARE = 1 / 3
#: Smallest coverage IoU of a frame against the same frame of a --samples DENSE morph (the
#: issue's criterion, stated on the pixels' coverage: a thresholded silhouette flips a whole
#: column of pixels when a straight edge sits at pixel centres, however little it moves;
#: bench/output_size.py and the README's "Output size" section).
MIN_IOU = 0.995
DENSE = ["--samples", "4000", "--precision", "8"]
#: Frames and raster size of the fidelity check (the bench renders all 60 at 512 px).
CHECK_FRAMES = 5
CHECK_PX = 256
#: The pairs checked: two plain ones and the hard ones, whose route (snake-plain: the
#: crossing-free mode's diagonals), flip (limacon) or thin straight edges (bars, a) could differ.
FIDELITY_PAIRS = ["star-pentagon", "O", "snake-plain", "limacon", "bars", "a"]
#: The limacon's flip lands this close (a fraction of the drawing's size) to where it lands
#: at --samples 4000 (measured 0.0002; one default-sampling vertex away is 0.006).
FLIP_PLACE_TOL = 0.001


def morph(out: Path, src: str, tgt: str, *options: str) -> None:
    result = CliRunner().invoke(main, ["morph", str(SAMPLES / src), str(SAMPLES / tgt), *options, "-q",
                                       "-o", str(out)])
    assert result.exit_code == 0, result.output


def _pair(name):
    return {n: (a, b, e) for n, a, b, e in output_size.PAIRS}[name]


@pytest.mark.parametrize("name, src, tgt, extra", output_size.PAIRS, ids=[p[0] for p in output_size.PAIRS])
def test_default_output_is_at_most_a_third_of_before(tmp_path, name, src, tgt, extra):
    out = tmp_path / "out.svg"
    morph(out, src, tgt, *extra)
    size = out.stat().st_size
    assert size <= MAX_SHARE * output_size.BEFORE[name], f"{name}: {size} bytes, before {output_size.BEFORE[name]}"


@pytest.mark.parametrize("name", FIDELITY_PAIRS)
def test_default_output_draws_what_dense_sampling_draws(tmp_path, name):
    pytest.importorskip("cairosvg", reason="needs the raster extra")
    src, tgt, extra = _pair(name)
    lean, dense = tmp_path / "lean.svg", tmp_path / "dense.svg"
    morph(lean, src, tgt, *extra, "--frames", str(CHECK_FRAMES))
    morph(dense, src, tgt, *extra, "--frames", str(CHECK_FRAMES), *DENSE)
    old_px, output_size.RASTER_PX = output_size.RASTER_PX, CHECK_PX
    try:
        ious = output_size.frame_ious(lean.read_text(), dense.read_text(), soft=True)
    finally:
        output_size.RASTER_PX = old_px
    assert len(ious) == CHECK_FRAMES
    assert min(ious) >= MIN_IOU, ious


def _morphed_at(tmp_path, name: str, samples):
    """The report's pair and the source polygon of sample pair ``name`` morphed with
    ``samples`` (None: the default sampling), CHECK_FRAMES frames."""
    from io_svg.inputs import prepare_inputs

    src, tgt, extra = _pair(name)
    report = tmp_path / "report.json"
    options = ["--samples", str(samples)] if samples else []
    morph(tmp_path / "out.svg", src, tgt, *extra, "--frames", str(CHECK_FRAMES), *options, "--report", str(report))
    kw = {"correspondence": extra[extra.index("--correspondence") + 1]} if "--correspondence" in extra else {}
    P0 = prepare_inputs(SAMPLES / src, SAMPLES / tgt, samples=samples, **kw).pairs[0].P0
    return json.loads(report.read_text())["pairs"][0], P0


def test_crossing_free_route_does_not_depend_on_sampling(tmp_path):
    """snake-plain (anchors): the crossing-free mode holds the thin body open by the same
    automatic diagonals, at the same places along the curves, at the default sampling and
    at --samples 4000 (it used to take a start shift there, giving up the anchors, and the
    diagonals' order among the body's equally thin necks depended on the sampling)."""
    from morphcore.auto_diagonals import COARSE

    places = []
    for samples in (None, 4000):
        pair, P = _morphed_at(tmp_path, "snake-plain", samples)
        rep = pair["crossings"]
        assert rep["method"] == "diagonals" and rep["shift"] == 0, rep
        e = np.hypot(*(np.roll(P, -1, axis=0) - P).T)
        s = (np.cumsum(e) - e) / e.sum()  # arc-length fraction of every vertex
        places.append(sorted(tuple(sorted((s[i], s[j]))) for i, j in rep["diagonals"]))
    lean, dense = places
    assert len(lean) == len(dense) > 0
    # the same diagonals: ends within one candidate spacing along the curve
    np.testing.assert_allclose(np.array(lean), np.array(dense), atol=1 / COARSE)


def test_flip_place_does_not_depend_on_sampling(tmp_path):
    """limacon (--allow-flips): the flip lands at the same point of the source at the default
    sampling and at --samples 4000 (it landed a vertex away, and every middle frame differed by
    1 % of its area)."""
    points = []
    for samples in (None, 4000):
        pair, P = _morphed_at(tmp_path, "limacon", samples)
        (flip,) = pair["flips"]
        points.append(P[flip["vertex"]])
    size = 180.0  # the limacon's viewBox
    assert np.hypot(*(points[0] - points[1])) <= FLIP_PLACE_TOL * size, points
