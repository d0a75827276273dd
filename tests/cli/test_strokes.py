"""``--strokes``: stroked paths morphed as the regions they paint (default) or as centrelines.

Through the CLI on real stroke icons (tests/data/icons: Lucide, Ionicons):
exit code, the exact note, the report's ``layers[].strokes``, and what the
ends look like when rendered (cairosvg, 128 px silhouettes).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

ICONS = Path(__file__).resolve().parents[1] / "data" / "icons"
HOUSE, HEART = ICONS / "lucide" / "house.svg", ICONS / "lucide" / "heart.svg"
USD, ADD = ICONS / "ionicons" / "logo-usd.svg", ICONS / "ionicons" / "add-circle-outline.svg"
#: Both ends must match their icon this well (IoU of 128 px silhouettes).
IOU_MIN = 0.99
#: A point on the stroke of the house's door (viewBox units): the door's left jamb.
DOOR = (9.0, 17.0)


def _morph(tmp_path, a, b, *options):
    frames, report = tmp_path / "f_%d.svg", tmp_path / "r.json"
    result = CliRunner().invoke(main, ["morph", str(a), str(b), "--frames", "2", "-o", str(frames),
                                       "--report", str(report), *options])
    assert result.exit_code == 0, result.output
    return (tmp_path / "f_0.svg").read_bytes(), (tmp_path / "f_1.svg").read_bytes(), \
        json.loads(report.read_text()), result.stderr


def test_centerline_skips_the_open_stroked_door_with_a_note(tmp_path):
    _, _, report, stderr = _morph(tmp_path, HOUSE, HEART, "--strokes", "centerline")
    assert f"Note: {HOUSE}: skipped what cannot be morphed: path #1 (an open stroked path)" in stderr.splitlines()
    assert [layer["strokes"] for layer in report["layers"]] == ["centerline"]


def test_the_default_morphs_house_into_heart_door_included(tmp_path):
    pytest.importorskip("cairosvg")
    from tests.icons.render import SIZE, iou, silhouette

    first, last, report, stderr = _morph(tmp_path, HOUSE, HEART)
    assert "skipped" not in stderr
    assert [layer["strokes"] for layer in report["layers"]] == ["outline"]
    assert report["layers"][0]["paint_source"]["fill"] == "currentColor"  # the stroke's paint, as a fill
    s0, s1 = silhouette(first), silhouette(last)
    assert iou(s0, silhouette(HOUSE.read_bytes())) >= IOU_MIN
    assert iou(s1, silhouette(HEART.read_bytes())) >= IOU_MIN
    col, row = (int(v * SIZE / 24) for v in DOOR)
    assert s0[row, col]  # the door is drawn in frame 0
    centreline, _, _, _ = _morph(tmp_path, HOUSE, HEART, "--strokes", "centerline")
    assert not silhouette(centreline)[row, col]  # and missing when the open stroke is skipped


def test_parts_that_die_leave_nothing_in_the_last_frame(tmp_path):
    """logo-usd's two holes die inside add-circle-outline: no stroke-width dots remain."""
    pytest.importorskip("cairosvg")
    from tests.icons.render import iou, silhouette

    _, last, report, _ = _morph(tmp_path, USD, ADD)
    assert "outline" in {layer["strokes"] for layer in report["layers"]}
    assert iou(silhouette(last), silhouette(ADD.read_bytes())) >= IOU_MIN


def test_outline_and_auto_agree_on_open_strokes(tmp_path):
    _, _, auto, _ = _morph(tmp_path, HOUSE, HEART)
    _, _, outline, _ = _morph(tmp_path, HOUSE, HEART, "--strokes", "outline")
    assert auto["sampling"]["vertices"] == outline["sampling"]["vertices"]


def test_auto_keeps_centrelines_of_closed_strokes_that_pair_one_to_one(tmp_path):
    square = tmp_path / "square.svg"
    square.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 20"><rect x="2" y="2" '
                      'width="16" height="16" fill="none" stroke="black" stroke-width="2"/></svg>')
    circle = tmp_path / "circle.svg"
    circle.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 20"><circle cx="10" cy="10" '
                      'r="8" fill="none" stroke="black" stroke-width="2"/></svg>')
    _, _, report, _ = _morph(tmp_path, square, circle)
    assert [layer["strokes"] for layer in report["layers"]] == ["centerline"]
    _, _, report, _ = _morph(tmp_path, square, circle, "--strokes", "outline")
    assert [layer["strokes"] for layer in report["layers"]] == ["outline"]
    assert len(report["pairs"]) == 2  # the ring: its outer boundary and its hole


@pytest.mark.parametrize("command", [["check", str(HOUSE), str(HEART)],
                                     ["compare", str(HOUSE), str(HEART), "--frames", "3", "--methods", "linear"]])
def test_other_commands_read_strokes_the_same_way(command):
    result = CliRunner().invoke(main, [*command, "--strokes", "outline"])
    assert result.exit_code == 0, result.output
    assert "open stroked path" not in result.stderr
    result = CliRunner().invoke(main, [*command, "--strokes", "centerline"])
    assert result.exit_code == 0, result.output
    assert "path #1 (an open stroked path)" in result.stderr


@pytest.mark.parametrize("options, turning", [((), [1, -1, -1]), (("--strokes", "outline"), [1, -1, -1]),
                                              (("--strokes", "centerline"), [1])])
def test_turning_counts_the_outline_subpaths(options, turning):
    # outlined: the outer boundary and two holes (the door splits the inside); as a centreline:
    # the house's closed path alone
    result = CliRunner().invoke(main, ["turning", str(HOUSE), "--json", *options])
    assert result.exit_code == 0, result.output
    assert [d["turning_number"] for d in json.loads(result.stdout)["subpaths"]] == turning


def test_a_bad_strokes_value_is_a_usage_error():
    result = CliRunner().invoke(main, ["morph", str(HOUSE), str(HEART), "-o", "-", "--strokes", "fat"])
    assert result.exit_code == 2
    assert "Invalid value for '--strokes'" in result.stderr


def test_a_stroked_line_drawn_as_a_filled_path_is_outlined(tmp_path):
    """Ionicons albums-outline: ``<path d="M144 80h224" stroke=...>`` with the default black fill.
    Its fill is nothing (no area), its stroke a bar: the bar is morphed."""
    a = tmp_path / "a.svg"
    a.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 20"><rect x="2" y="8" width="16" '
                 'height="10" fill="none" stroke="black" stroke-width="2"/><path d="M4 3h12" stroke="black" '
                 'stroke-width="2"/></svg>')
    _, _, report, stderr = _morph(tmp_path, a, HEART)
    assert "skipped" not in stderr
    assert report["inputs"]["source"]["subpaths"] == 3  # the ring (outer, hole) and the bar


def test_a_dash_pattern_too_fine_is_refused_with_one_line(tmp_path):
    a = tmp_path / "a.svg"
    a.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 20"><path d="M2 2 H18" stroke="black" '
                 'stroke-dasharray="0.001"/></svg>')
    out = tmp_path / "o.svg"
    result = CliRunner().invoke(main, ["morph", str(a), str(HEART), "-o", str(out)])
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [
        f"Error: {a}: path #1: its stroke-dasharray cuts it into more than 1000 dashes; use a longer "
        f"pattern, or --strokes centerline"]
    assert not out.exists()


def test_a_centreline_with_a_cusp_is_outlined_by_auto(tmp_path):
    """feather book-open: the closed centreline doubles back at the spine's foot (a cusp);
    its stroke's outline has none."""
    a = tmp_path / "a.svg"
    a.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 24 24" fill="none" stroke="black" '
                 'stroke-width="2" stroke-linejoin="round"><path d="M2 3h6a4 4 0 0 1 4 4v14a3 3 0 0 0-3-3H2z"/>'
                 '</svg>')
    _, _, report, _ = _morph(tmp_path, a, HEART)
    assert [layer["strokes"] for layer in report["layers"]] == ["outline"]
    result = CliRunner().invoke(main, ["morph", str(a), str(HEART), "-o", str(tmp_path / "o.svg"),
                                       "--strokes", "centerline"])
    assert result.exit_code == 1 and "cusp" in result.stderr
