"""The README's thresholds are the ones morphcore/tolerances.py applies."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from morphcore import tolerances

README = (Path(__file__).resolve().parents[2] / "README.md").read_text()


def _section(text: str, start: str, end: str) -> str:
    return text[text.index(start):text.index(end, text.index(start))]


THRESHOLDS = " ".join(_section(README, "Thresholds:", "Limits, refused").split())

#: (what the README says, with the number as a group) -> the constant it must equal.
CLAIMS = [
    (r"an edge shorter than \*\*([0-9.e+-]+) of the perimeter\*\* counts as zero-length", "MIN_EDGE_RATIO"),
    (r"a turn within \*\*([0-9.e+-]+) rad of π\*\* is a cusp", "ANGLE_MARGIN"),
    (r"coordinates and shape sizes must lie between \*\*[0-9.e+-]+ and ([0-9.e+-]+)\*\*", "COORDINATE_LIMIT"),
    (r"closure error is at most \*\*([0-9.e+-]+) of the perimeter\*\*", "CLOSURE_TOL"),
    (r"every edge is longer than ([0-9.e+-]+) of it", "MIN_EDGE_RATIO"),
    (r"every turn is further than ([0-9.e+-]+) from π", "ANGLE_MARGIN"),
    (r"spread over more than \*\*π \+ ([0-9.e+-]+)\*\*", "ANGLE_MARGIN"),
    (r"relative KKT residual of \*\*([0-9.e+-]+)\*\*", "KKT_TOL"),
    (r"\(at most ([0-9]+) iterations\)", "MAX_NEWTON_ITER"),
]


@pytest.mark.parametrize("pattern, name", CLAIMS, ids=[name for _, name in CLAIMS])
def test_readme_threshold_is_the_table_value(pattern, name):
    found = re.search(pattern, THRESHOLDS)
    assert found, f"the README no longer says: {pattern}"
    assert float(found.group(1)) == getattr(tolerances, name)


def test_readme_lower_coordinate_limit_is_the_reciprocal():
    lo, hi = re.search(r"between \*\*([0-9.e+-]+) and ([0-9.e+-]+)\*\*", THRESHOLDS).groups()
    assert float(lo) == 1 / tolerances.COORDINATE_LIMIT and float(hi) == tolerances.COORDINATE_LIMIT


def test_readme_frame_vertex_limit_is_the_table_value():
    limits = " ".join(_section(README, "Limits, refused", "## How it works").split())
    found = re.search(r"([0-9 ]+) frame vertices \(frames × vertices\) for jobs held in memory", limits)
    assert found and int(found.group(1).replace(" ", "")) == tolerances.MAX_FRAME_VERTICES


def test_every_table_entry_is_documented_in_the_module():
    source = Path(tolerances.__file__).read_text()
    for name in tolerances.TABLE:
        assert re.search(rf"#: .*\n(#: .*\n)*{name} = ", source), f"{name} has no reason written above it"
