"""Stroked iconoir icons whose outlined parts once broke the nesting in one frame.

In both pairs a small hole is shrunk back into its contour in about fifty frames, but in
one frame (38 and 14 of 60) the centre free_point chose lay 0.006 / 0.002 from a long
straight edge of the contour (its room is measured to vertices and edge midpoints only),
no homothety about it fitted, and the hole was drawn outside: a black box below the bag.
The repair now falls back to a centre whose room is measured to the edges
(nesting.clear_point). Checked on the written frames by the tests' own ray casting.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from .test_compound import morph, nesting_breaks

ICONOIR = Path(__file__).resolve().parents[1] / "data" / "icons" / "iconoir"
FRAMES = 60


@pytest.mark.parametrize("a, b, adjusted", [("shop-four-tiles-window", "shopping-bag-arrow-down", 54),
                                            ("select-window", "activity", 51)])
def test_stroked_iconoir_morphs_keep_every_frame_nested(tmp_path, a, b, adjusted):
    result, frames, report = morph(tmp_path, ICONOIR / f"{a}.svg", ICONOIR / f"{b}.svg", "--frames", str(FRAMES))
    assert result.exit_code == 0, result.output
    assert "break the nesting" not in result.stderr
    assert not [line for line in result.stderr.splitlines() if line.startswith("Warning:")]
    assert report["nesting_ok"] is True and report["nesting_failed_frames"] == []
    assert report["nesting_adjusted_frames"] == adjusted
    assert report["all_regular"]
    assert nesting_breaks(frames, [p["parent"] for p in report["pairs"]]) == []


def test_a_baseline_that_breaks_the_nesting_names_the_part_and_its_file(tmp_path):
    # --method linear is not repaired: the warning names the hole that breaks out and the
    # file it is a subpath of (the source's here), not the target file.
    a, b = ICONOIR / "shop-four-tiles-window.svg", ICONOIR / "shopping-bag-arrow-down.svg"
    result, _, report = morph(tmp_path, a, b, "--frames", str(FRAMES), "--method", "linear")
    assert result.exit_code == 0, result.output
    lines = [line for line in result.stderr.splitlines() if "break the nesting" in line]
    assert lines == [f"Warning: {a}: 51 of 60 frames break the nesting (source subpath 1 crosses its contour "
                     f"(source subpath 0); first at t = 0.1186); see nesting_failed_frames in --report"]
    assert len(report["nesting_failed_frames"]) == 51
