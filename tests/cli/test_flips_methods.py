"""``morph --allow-flips`` and ``morph --method`` (issue 4, items 3 and 4)."""

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

FIX = Path(__file__).resolve().parents[1] / "data" / "fixtures"
LIMACON = [str(FIX / "fig12-limacon-a.svg"), str(FIX / "fig12-limacon-b.svg")]
QUAD = [str(FIX / "fig8-quad-a.svg"), str(FIX / "fig8-quad-b.svg")]


def run(*args):
    return CliRunner().invoke(main, list(args))


def test_different_turning_numbers_refused_with_the_flag_named(tmp_path):
    r = run("morph", *LIMACON, "-o", str(tmp_path / "out.svg"))
    assert r.exit_code == 1
    last = r.output.strip().splitlines()[-1]
    assert last.startswith(f"Error: {LIMACON[1]}: source has turning number -1 and target -2")
    assert "--allow-flips" in last
    assert not (tmp_path / "out.svg").exists()


def test_allow_flips_makes_exactly_one_flip_at_the_reported_vertex(tmp_path):
    check = json.loads(run("check", *LIMACON, "--json").output)
    (planned,) = check["pairs"][0]["flips"]
    r = run("morph", *LIMACON, "--allow-flips", "--frames", "31", "-o", str(tmp_path / "out.svg"),
            "--report", str(tmp_path / "r.json"))
    assert r.exit_code == 0, r.output
    assert f"Note: {LIMACON[1]}: flip at vertex {planned['vertex']} " in r.output
    rep = json.loads((tmp_path / "r.json").read_text())
    (pair,) = rep["pairs"]
    assert [f["vertex"] for f in pair["flips"]] == [planned["vertex"]]
    assert pair["flips"][0]["t"] == pytest.approx(planned["t"])
    assert pair["all_regular"]
    taus = [c["turning_number"] for c in pair["certificates"]]
    assert taus[0] == -1 and taus[-1] == -2
    assert sum(a != b for a, b in zip(taus, taus[1:])) == 1


@pytest.mark.parametrize("method", ["angle-length", "angle-length-uniform", "linear"])
def test_method_animates_a_baseline(tmp_path, method):
    out = tmp_path / "out.svg"
    r = run("morph", *QUAD, "--correspondence", "nodes", "--frames", "30", "--method", method, "-o", str(out))
    assert r.exit_code == 0, r.output
    assert out.read_text().startswith("<?xml") or out.read_text().startswith("<svg")
    if method == "angle-length":
        assert f"Note: {QUAD[1]}: angle-length is a baseline without guarantees" in r.output


def test_bad_method_is_a_usage_error(tmp_path):
    r = run("morph", *QUAD, "--method", "bezier", "-o", str(tmp_path / "o.svg"))
    assert r.exit_code == 2
