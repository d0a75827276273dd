"""The README's limits are the ones the code applies, each with the time and memory bench/limits.py
measured at it (issue 17)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

from io_svg.outline import MAX_SUBPATHS
from io_svg.pathdata import MAX_SEGMENTS
from io_svg.raster import MAX_RASTER_PIXELS, MAX_SIDE
from io_svg.sample import MAX_SAMPLES
from io_svg.xmlsafe import MAX_ELEMENTS, MAX_FILE_BYTES
from morphcore.tolerances import MAX_FRAME_VERTICES
from regmorph_cli.blend import MAX_GRID_SIDE
from regmorph_cli.common import MAX_PATTERN_WIDTH
from regmorph_cli.morph import MAX_FRAMES, MAX_JOB_VERTICES

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
LIMITS = " ".join(README[README.index("Limits, refused"):README.index("## How it works")].split())


def _int(text: str) -> int:
    return int(text.replace(" ", ""))


#: (what the README says, the number as group 1) -> the value the code applies.
CLAIMS = [
    (r"file size (\d+) MB", MAX_FILE_BYTES // 2 ** 20),
    (r"([0-9 ]+) XML elements", MAX_ELEMENTS),
    (r"- ([0-9 ]+) path segments", MAX_SEGMENTS),
    (r"- ([0-9 ]+) subpaths in what one file gives to morph", MAX_SUBPATHS),
    (r"at most ([0-9 ]+) subpath morphs per run", MAX_SUBPATHS),
    (r"`--samples` ([0-9 ]+):", MAX_SAMPLES),
    (r"- ([0-9 ]+) frame vertices \(frames × vertices\) for jobs held in memory", MAX_FRAME_VERTICES),
    (r"larger than ([0-9 ]+) they are streamed", MAX_FRAME_VERTICES),
    (r"- ([0-9 ]+) frame vertices for any job", MAX_JOB_VERTICES),
    (r"`--frames` ([0-9 ]+):", MAX_FRAMES),
    (r"`--grid` (\d+) × \d+", MAX_GRID_SIDE),
    (r"`--grid` \d+ × (\d+)", MAX_GRID_SIDE),
    (r"field at most (\d+) digits wide", MAX_PATTERN_WIDTH),
    (r"([0-9 ]+) pixels per run", MAX_RASTER_PIXELS),
    (r"([0-9 ]+) pixels a side", MAX_SIDE),
]


@pytest.mark.parametrize("pattern, value", CLAIMS, ids=[p for p, _ in CLAIMS])
def test_readme_limit_is_the_code_value(pattern, value):
    found = re.search(pattern, LIMITS)
    assert found, f"the README no longer says: {pattern}"
    assert _int(found.group(1)) == value


def test_every_measured_limit_states_time_and_memory():
    """Each limit bench/limits.py runs a command at is in the README, its bullet with the CPU time,
    wall time and peak memory measured there."""
    sys.path.insert(0, str(ROOT / "bench"))
    try:
        import limits
    finally:
        sys.path.remove(str(ROOT / "bench"))
    bullets = LIMITS.split(" - ")[1:]
    measured = re.compile(r"\d+(\.\d+)? s CPU \(\d+(\.\d+)? s, \d+ MB\)")
    for what, value in limits.measured_limits():
        number = rf"(?<![0-9])(?<![0-9] ){re.escape(value)}(?![0-9])(?! [0-9])"  # not part of a longer one
        where = [b for b in bullets if re.search(number, b)]
        assert where, f"the README's limits do not state the {what} limit ({value})"
        assert any(measured.search(b) for b in where), f"no measured time and memory beside {value}"
