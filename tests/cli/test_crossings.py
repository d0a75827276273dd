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
    r = run(["morph", *UNDO_REDO, "-o", str(out), "--frames", "30", "--report", "-"])  # default sampling
    assert r.exit_code == 0, r.output
    report = json.loads(r.stdout)
    cross = report["pairs"][0]["crossings"]
    assert cross["mode"] == "avoid" and cross["method"] == "diagonals" and len(cross["diagonals"]) == 8
    assert cross["frames_with_new_crossings"] == [] and cross["plain_frames_with_new_crossings"] == 10
    assert cross["min_narrowest_width_ratio"] >= 0.8
    assert report["all_regular"] is True
    assert _new_crossing_frames(out) == 0  # the written frames, read back
    assert (f"Note: {UNDO_REDO[1]}: to avoid self-crossings the shape morphs as a network with 8 automatic "
            f"diagonal(s) (section 8.1)") in r.stderr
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
    r = run(["compare", *UNDO_REDO, "--frames", "30"])
    assert r.exit_code == 0, r.output
    rows = {line.split()[0]: line.split()[1:] for line in r.stdout.strip().splitlines()[1:]}
    assert list(rows) == ["regmorph", "regmorph-avoid", "angle-length", "angle-length-uniform", "linear"]
    # irregular, /, T, tau changes, min edge ratio, crossings, /, T, min width, ms
    assert rows["regmorph"][5:8] == ["10", "/", "30"] and float(rows["regmorph"][8]) < 0.1
    assert rows["regmorph-avoid"][:3] == ["0", "/", "30"]
    assert rows["regmorph-avoid"][5:8] == ["0", "/", "30"] and float(rows["regmorph-avoid"][8]) >= 0.8


GLYPHS = Path(__file__).resolve().parents[1] / "data" / "corpus" / "glyphs"
TWO_THREE = [str(GLYPHS / "DejaVuSans_0032.svg"), str(GLYPHS / "DejaVuSans_0033.svg")]
FIX = Path(__file__).resolve().parents[1] / "data" / "fixtures"
LIMACON = [str(FIX / "fig12-limacon-a.svg"), str(FIX / "fig12-limacon-b.svg")]
SAMPLES = Path(__file__).resolve().parents[2] / "samples"
STAR_PENTAGON = [str(SAMPLES / "bootstrap-star-fill.svg"), str(SAMPLES / "bootstrap-pentagon-fill.svg")]


def test_a_baseline_says_it_was_not_searched(tmp_path):
    """--method: the frames are the baseline's (that is what it is compared by); the report
    and the warning say that the mode did not apply, and why."""
    r = run(["morph", *TWO_THREE, "--method", "angle-length", "--frames", "30", "-o", str(tmp_path / "o.svg"),
             "--report", "-"])
    assert r.exit_code == 0, r.output
    cross = json.loads(r.stdout)["pairs"][0]["crossings"]
    reason = ("--method angle-length is a baseline: the crossing-free mode (--crossings avoid) searches "
              "regmorph's own morph only")
    assert cross["mode"] == "avoid" and cross["method"] == "not searched" and cross["reason"] == reason
    assert cross["tried"] == [] and "checked_width_ratio" not in cross
    assert len(cross["frames_with_new_crossings"]) == cross["plain_frames_with_new_crossings"] > 0
    (warning,) = [line for line in r.stderr.splitlines() if line.startswith("Warning:")]
    assert warning.startswith(f"Warning: {TWO_THREE[1]}: {len(cross['frames_with_new_crossings'])} of 30 frames "
                              f"have new self-crossings")
    assert warning.endswith(f"; {reason}")


def test_flips_are_searched_for_crossings_only(tmp_path):
    """--allow-flips: the mode runs (start shifts only); a flip's loop must shrink away, so
    its narrowing does not start a search. The limaçon's flip morph does not cross."""
    r = run(["morph", *LIMACON, "--allow-flips", "--frames", "31", "-o", str(tmp_path / "o.svg"), "--report", "-"])
    assert r.exit_code == 0, r.output
    pair = json.loads(r.stdout)["pairs"][0]
    cross = pair["crossings"]
    assert cross["mode"] == "avoid" and cross["method"] == "plain" and cross["tried"] == []
    assert cross["frames_with_new_crossings"] == [] and cross["end_crossings"] == 1
    assert len(pair["flips"]) == 1 and pair["all_regular"]
    assert "Warning" not in r.stderr


def test_a_streamed_job_says_it_is_not_searched(tmp_path, monkeypatch):
    import morphcore.frames as frames_module

    monkeypatch.setattr(frames_module, "STREAM_VALUES", 300)  # stream this small job
    r = run(["morph", *STAR_PENTAGON, "--frames", "9", "-o", str(tmp_path / "o.svg"), "--report",
             str(tmp_path / "r.json")])
    assert r.exit_code == 0, r.output
    n = json.loads((tmp_path / "r.json").read_text())["pairs"][0]["vertices"]
    assert (f"Note: a streamed job (9 frames of {n} vertices, written block by block) is not searched or "
            f"checked for self-crossings: its frames are never all in memory (fewer --frames or --samples "
            f"keep them)") in r.stderr.splitlines()
    cross = json.loads((tmp_path / "r.json").read_text())["pairs"][0]["crossings"]
    assert cross == {"mode": "not checked: streamed job (frames are not held in memory)"}
    quiet = run(["morph", *STAR_PENTAGON, "--frames", "9", "-o", str(tmp_path / "q.svg"), "-q"])
    assert quiet.exit_code == 0 and quiet.stderr == ""
