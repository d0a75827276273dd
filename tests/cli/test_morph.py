"""`regmorph morph` on the bundled samples, through click's CliRunner."""

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from regmorph_cli import __version__
from regmorph_cli.main import COMMANDS, main
from morphcore import turning_number

from .svg_output import SVG, animation_frames, polygons_of

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
PAIRS = [
    ("bootstrap-star-fill.svg", "bootstrap-pentagon-fill.svg"),
    ("dejavusans-S.svg", "dejavuserif-S.svg"),
    ("bootstrap-caret-up-fill.svg", "bootstrap-lightning-charge-fill.svg"),
    ("dejavusans-O.svg", "dejavuserif-O.svg"),
]
def run(args, **kw):
    return CliRunner().invoke(main, args, catch_exceptions=False, **kw)


@pytest.mark.parametrize("source, target", PAIRS)
def test_morph_samples_every_frame_regular(tmp_path, source, target):
    out = tmp_path / "out.svg"
    result = run(["morph", str(SAMPLES / source), str(SAMPLES / target), "-o", str(out),
                  "--frames", "12", "-q"])
    assert result.exit_code == 0, result.output
    assert result.stdout == ""
    frames = animation_frames(out.read_text())
    assert len(frames) == 12
    taus = [turning_number(P) for P in frames[0]]
    for polys in frames:
        assert [turning_number(P) for P in polys] == taus  # raises if any frame is not regular


def test_opposite_orientation_is_reversed_with_a_note(tmp_path):
    out = tmp_path / "out.svg"
    result = run(["morph", str(SAMPLES / PAIRS[2][0]), str(SAMPLES / PAIRS[2][1]), "-o", str(out)])
    assert result.exit_code == 0
    assert "opposite direction" in result.stderr and "reversed" in result.stderr


def test_stdin_and_stdout(tmp_path):
    data = (SAMPLES / PAIRS[0][0]).read_bytes()
    result = run(["morph", "-", str(SAMPLES / PAIRS[0][1]), "-o", "-", "--frames", "5"], input=data)
    assert result.exit_code == 0
    assert len(animation_frames(result.stdout)) == 5


def test_frame_sequence(tmp_path):
    pattern = tmp_path / "frame_%04d.svg"
    result = run(["morph", str(SAMPLES / PAIRS[0][0]), str(SAMPLES / PAIRS[0][1]), "-o", str(pattern),
                  "--frames", "7"])
    assert result.exit_code == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [f"frame_{i:04d}.svg" for i in range(7)]
    root = ET.fromstring((tmp_path / "frame_0003.svg").read_text())
    (poly,) = polygons_of(root.find(f"{SVG}path").get("d"))
    assert turning_number(poly) in (1, -1)


def test_report_has_a_certificate_per_frame(tmp_path):
    report = tmp_path / "r.json"
    result = run(["morph", str(SAMPLES / PAIRS[3][0]), str(SAMPLES / PAIRS[3][1]), "-o",
                  str(tmp_path / "o.svg"), "--frames", "9", "--report", str(report)])
    assert result.exit_code == 0
    data = json.loads(report.read_text())
    assert len(data["pairs"]) == 2
    for pair in data["pairs"]:
        assert len(pair["certificates"]) == 9
        assert pair["all_regular"] is True


def test_ecos_solver_gives_the_same_animation_shape(tmp_path):
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    args = [str(SAMPLES / PAIRS[0][0]), str(SAMPLES / PAIRS[0][1]), "--frames", "4", "--samples", "60"]
    assert run(["morph", *args, "-o", str(a)]).exit_code == 0
    assert run(["morph", *args, "-o", str(b), "--solver", "ecos"]).exit_code == 0
    fa, fb = animation_frames(a.read_text()), animation_frames(b.read_text())
    diff = max(np.abs(x[0] - y[0]).max() for x, y in zip(fa, fb))
    assert diff <= 1e-3  # written with 6 significant digits of a 16-unit drawing


def test_version_and_help_everywhere():
    result = run(["--version"])
    assert result.exit_code == 0 and __version__ in result.stdout
    assert run(["-h"]).exit_code == 0
    for name in COMMANDS:
        result = run([name, "--help"])
        assert result.exit_code == 0, name
        assert "Usage:" in result.stdout


@pytest.mark.parametrize(
    "args, code, message",
    [
        (["morph", "nope.svg", str(SAMPLES / "bootstrap-star-fill.svg"), "-o", "x.svg"], 1,
         "Error: nope.svg: no such file; check the path"),
        (["morph", "a.svg"], 2, "Missing argument 'TARGET'"),
        (["morph", "-", "-", "-o", "x.svg"], 2, "only one of SOURCE and TARGET can be -"),
        (["morph", "a.svg", "b.svg", "-o", "x.svg", "--frames", "1"], 2, "Invalid value for '--frames'"),
    ],
)
def test_usage_and_input_errors(tmp_path, monkeypatch, args, code, message):
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, args)
    assert result.exit_code == code
    assert message in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "x.svg").exists()
