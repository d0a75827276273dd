"""Lean output (issue 13): the default animated SVG of every bundled sample pair is at most a
third of what the same command wrote before, and still draws what a dense sampling draws.

Sizes are deterministic (the output is byte for byte the same on every run), so they are
asserted exactly as measured, not timed. The pairs and their sizes before are the table of
bench/output_size.py (the README's "Output size" section), read from there.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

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
#: Smallest silhouette IoU of a frame against the same frame of a --samples 4000 morph.
MIN_IOU = 0.995
#: Frames and raster size of the fidelity check (the bench renders all 60 at 512 px).
CHECK_FRAMES = 5
CHECK_PX = 256


def morph(out: Path, src: str, tgt: str, *options: str) -> None:
    result = CliRunner().invoke(main, ["morph", str(SAMPLES / src), str(SAMPLES / tgt), *options, "-q",
                                       "-o", str(out)])
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("name, src, tgt, extra", output_size.PAIRS, ids=[p[0] for p in output_size.PAIRS])
def test_default_output_is_at_most_a_third_of_before(tmp_path, name, src, tgt, extra):
    out = tmp_path / "out.svg"
    morph(out, src, tgt, *extra)
    size = out.stat().st_size
    assert size <= MAX_SHARE * output_size.BEFORE[name], f"{name}: {size} bytes, before {output_size.BEFORE[name]}"


@pytest.mark.parametrize("name", ["star-pentagon", "O"])
def test_default_output_draws_what_dense_sampling_draws(tmp_path, name):
    pytest.importorskip("cairosvg", reason="needs the raster extra")
    src, tgt, extra = {n: (a, b, e) for n, a, b, e in output_size.PAIRS}[name]
    lean, dense = tmp_path / "lean.svg", tmp_path / "dense.svg"
    morph(lean, src, tgt, *extra, "--frames", str(CHECK_FRAMES))
    morph(dense, src, tgt, *extra, "--frames", str(CHECK_FRAMES), "--samples", "4000", "--precision", "8")
    old_px, output_size.RASTER_PX = output_size.RASTER_PX, CHECK_PX
    try:
        ious = output_size.frame_ious(lean.read_text(), dense.read_text())
    finally:
        output_size.RASTER_PX = old_px
    assert len(ious) == CHECK_FRAMES
    assert min(ious) >= MIN_IOU, ious
