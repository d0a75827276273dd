"""`regmorph blend` through click's CliRunner."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

from .svg_output import polygons_of

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
GLYPHS = [SAMPLES / f"glyph-{name}-a.svg" for name in ("dejavusans", "dejavuserif", "dejavusans-bold", "dejavusansmono")]
STAR, PENTAGON = SAMPLES / "bootstrap-star-fill.svg", SAMPLES / "bootstrap-pentagon-fill.svg"
SVG = "{http://www.w3.org/2000/svg}"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def paths(text: str) -> list[str]:
    return [p.get("d") for p in ET.fromstring(text).iter(f"{SVG}path")]


def test_help():
    r = run("blend", "--help")
    assert r.exit_code == 0
    assert "--weights" in r.output and "--grid" in r.output


def test_three_weights(tmp_path):
    out, rep = tmp_path / "b.svg", tmp_path / "r.json"
    r = run("blend", STAR, PENTAGON, STAR, "--weights", "0.2,0.3,0.5", "-o", out, "--report", rep)
    assert r.exit_code == 0, r.output
    assert r.stdout == ""
    assert len(paths(out.read_text())) == 1
    data = json.loads(rep.read_text())
    assert data["weights"] == [[0.2, 0.3, 0.5]]
    assert all(s["all_regular"] for s in data["subpaths"])


def test_unit_weights_give_back_an_input(tmp_path):
    """Weights 0,1 draw the second input (sampled): its vertices lie on the pentagon."""
    out = tmp_path / "b.svg"
    r = run("blend", STAR, PENTAGON, "--weights", "0,1", "-o", out)
    assert r.exit_code == 0, r.output
    d = paths(out.read_text())[0]
    pts = np.concatenate(polygons_of(d))
    # bootstrap's pentagon spans 0..16 in both directions
    assert pts.min() > -0.1 and pts.max() < 16.1


def test_grid_of_four_glyphs(tmp_path):
    out, rep = tmp_path / "grid.svg", tmp_path / "r.json"
    r = run("blend", *GLYPHS, "--grid", "3x4", "-o", out, "--report", rep, "-q")
    assert r.exit_code == 0, r.output
    ds = paths(out.read_text())
    assert len(ds) == 12
    assert all(len(polygons_of(d)) == 2 for d in ds)  # the 'a' keeps its hole in every cell
    data = json.loads(rep.read_text())
    assert data["grid"] == [3, 4]
    assert len(data["subpaths"]) == 2
    assert all(c["regular"] for s in data["subpaths"] for c in s["certificates"])


def test_report_to_stdout(tmp_path):
    r = run("blend", STAR, PENTAGON, "-o", tmp_path / "b.svg", "--report", "-")
    assert r.exit_code == 0
    assert json.loads(r.stdout)["weights"] == [[0.5, 0.5]]


@pytest.mark.parametrize(
    "args, line",
    [
        (["--weights", "0.5,0.6"], "Error: --weights: blend weights must sum to 1, but 0.5, 0.6 sum to 1.1"),
        (["--weights", "1.5,-0.5"], "Error: --weights: blend weights must be non-negative, but 1.5, -0.5 has -0.5"),
    ],
)
def test_bad_weights_exit_2(tmp_path, args, line):
    """Weights are a usage mistake (issue 17 item 15: no input file could fix them): exit 2."""
    r = run("blend", STAR, PENTAGON, *args, "-o", tmp_path / "b.svg")
    assert r.exit_code == 2
    assert r.stderr.strip() == line
    assert not (tmp_path / "b.svg").exists()


@pytest.mark.parametrize(
    "inputs, args, message",
    [
        (2, ["--weights", "0.5"], "expected 2 weights, one per input, not 1"),
        (2, ["--weights", "a,b"], "is not a comma-separated list of numbers"),
        (3, ["--grid", "4x4"], "--grid needs exactly four inputs (the corners), not 3"),
        (4, ["--grid", "4by4"], "should be ROWSxCOLS"),
        (4, ["--grid", "1x4"], "should be ROWSxCOLS with at least 2 of each"),
        (4, ["--grid", "2x2", "--weights", "0.25,0.25,0.25,0.25"], "either --weights or --grid"),
        (1, [], "blend needs at least two input files"),
    ],
)
def test_usage_errors_exit_2(tmp_path, inputs, args, message):
    files = [STAR, PENTAGON, STAR, PENTAGON][:inputs]
    r = run("blend", *files, *args, "-o", tmp_path / "b.svg")
    assert r.exit_code == 2
    assert message in r.stderr


def test_missing_file(tmp_path):
    r = run("blend", STAR, tmp_path / "nope.svg", "-o", tmp_path / "b.svg")
    assert r.exit_code == 1
    assert r.stderr.strip() == f"Error: {tmp_path / 'nope.svg'}: no such file; check the path"


def test_different_turning_numbers(tmp_path):
    eight = tmp_path / "eight.svg"
    eight.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 C 10 10 10 -10 0 0 '
                     'C -10 10 -10 -10 0 0 Z"/></svg>')
    r = run("blend", STAR, eight, "-o", tmp_path / "b.svg")
    assert r.exit_code == 1
    assert "turning number" in r.stderr and r.stderr.startswith("Error: ")
