"""``morph --crossings`` and compare's regmorph-avoid row on the Adwaita undo -> redo arrows
(the plain morph closes the shaft and crosses itself in 20 of 60 frames)."""

import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner

from regmorph_cli.main import main
from morphcore.intersections import self_intersections

from .svg_output import animation_frames

ICONS = Path(__file__).resolve().parents[1] / "data" / "icons" / "adwaita"
UNDO_REDO = [str(ICONS / "actions-edit-undo-symbolic.svg"), str(ICONS / "actions-edit-redo-symbolic.svg")]


def run(args):
    return CliRunner().invoke(main, args, catch_exceptions=False)


def _new_crossing_frames(out):
    frames = np.array([polys[0] for polys in animation_frames(out.read_text())])
    counts = self_intersections(frames)
    return int((counts > max(counts[0], counts[-1])).sum())


def test_default_avoids_crossings(tmp_path):
    out = tmp_path / "out.svg"
    r = run(["morph", *UNDO_REDO, "-o", str(out), "--frames", "30", "--report", "-", "--samples", "400"])  # as measured
    assert r.exit_code == 0, r.output
    report = json.loads(r.stdout)
    cross = report["pairs"][0]["crossings"]
    assert cross["mode"] == "avoid" and cross["method"] == "diagonals" and len(cross["diagonals"]) == 8
    assert cross["frames_with_new_crossings"] == [] and cross["plain_frames_with_new_crossings"] == 10
    assert cross["min_narrowest_width_ratio"] >= 0.8
    assert report["all_regular"] is True
    assert _new_crossing_frames(out) == 0  # the written frames, read back
    assert ("Note: to avoid self-crossings the shape morphs as a network with 8 automatic diagonal(s) "
            "(section 8.1)") in r.stderr
    assert "Warning" not in r.stderr


def test_allow_is_the_plain_morph(tmp_path):
    out = tmp_path / "out.svg"
    r = run(["morph", *UNDO_REDO, "-o", str(out), "--frames", "30", "--crossings", "allow", "--report", "-"])
    assert r.exit_code == 0, r.output
    cross = json.loads(r.stdout)["pairs"][0]["crossings"]
    assert cross["mode"] == "allow" and len(cross["frames_with_new_crossings"]) == 10
    assert cross["min_narrowest_width_ratio"] < 0.1
    assert _new_crossing_frames(out) == 10
    assert "frames have new self-crossings" in r.stderr  # the warning line


def test_bad_mode_is_a_usage_error(tmp_path):
    r = CliRunner().invoke(main, ["morph", *UNDO_REDO, "-o", str(tmp_path / "o.svg"), "--crossings", "never"])
    assert r.exit_code == 2
    assert "Invalid value for '--crossings': 'never' is not one of 'avoid', 'allow'." in r.stderr
    assert not (tmp_path / "o.svg").exists()


def test_compare_has_the_mode_as_a_row():
    r = run(["compare", *UNDO_REDO, "--frames", "30", "--samples", "400"])  # as measured
    assert r.exit_code == 0, r.output
    rows = {line.split()[0]: line.split()[1:] for line in r.stdout.strip().splitlines()[1:]}
    assert list(rows) == ["regmorph", "regmorph-avoid", "angle-length", "angle-length-uniform", "linear"]
    # irregular, /, T, tau changes, min edge ratio, crossings, /, T, min width, ms
    assert rows["regmorph"][5:8] == ["10", "/", "30"] and float(rows["regmorph"][8]) < 0.1
    assert rows["regmorph-avoid"][:3] == ["0", "/", "30"]
    assert rows["regmorph-avoid"][5:8] == ["0", "/", "30"] and float(rows["regmorph-avoid"][8]) >= 0.8
