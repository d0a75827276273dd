import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

FIX = Path(__file__).resolve().parents[1] / "data" / "fixtures"
QUAD = [str(FIX / "fig8-quad-a.svg"), str(FIX / "fig8-quad-b.svg")]
LIMACON = [str(FIX / "fig12-limacon-a.svg"), str(FIX / "fig12-limacon-b.svg")]
EIGHT = [str(FIX / "appA-eight-a.svg"), str(FIX / "appA-eight-b.svg")]


def run(*args):
    return CliRunner().invoke(main, ["check", *args])


@pytest.mark.parametrize(
    "args, code, first, last",
    [
        (QUAD, 0, "feasible: both turning numbers are -1", "morph would succeed"),
        (LIMACON, 1, "not feasible: turning numbers -1 and -2 differ", "morph would fail"),
        (LIMACON + ["--allow-flips"], 0, "feasible: turning numbers -1 and -2 differ", "morph would succeed"),
        (EIGHT, 0, "feasible: both turning numbers are 0", "morph would succeed"),
        (EIGHT + ["--align", "none"], 1, "not feasible: both turning numbers are 0", "morph would fail"),
        ([EIGHT[0], QUAD[0]], 1, "not feasible: turning numbers 0 and -1 are not of one sign",
         "morph would fail"),
    ],
)
def test_verdicts(args, code, first, last):
    r = run(*args)
    assert r.exit_code == code, r.output
    lines = r.output.strip().splitlines()
    assert lines[0].startswith(first)
    assert lines[-1] == last


def test_zero_turning_number_says_what_fixes_it():
    r = run(*EIGHT, "--align", "none")
    assert "infeasible" not in r.output  # the verdict line says "not feasible" and gives the interval
    assert "spread over at most pi for t in [0.17" in r.output
    assert "morph succeeds with --align angle" in r.output
    assert "start shifted by" in r.output


def test_flips_name_the_vertex():
    data = json.loads(run(*LIMACON, "--json").output)
    (pair,) = data["pairs"]
    assert data["morph_would_succeed"] is False
    assert pair["flips_needed"] == 1 and len(pair["flips"]) == 1
    assert 0 < pair["flips"][0]["t"] < 1


def test_json_zero_interval():
    r = run(*EIGHT, "--align", "none", "--json")
    assert r.exit_code == 1
    (pair,) = json.loads(r.output)["pairs"]
    lo, hi = pair["infeasible_interval"]
    assert lo + hi == pytest.approx(1.0, abs=1e-6)
    assert pair["feasible_with_align"] == ["angle"]


def test_errors():
    r = run("missing.svg", QUAD[1])
    assert r.exit_code == 1
    assert r.output.strip().splitlines()[-1] == "Error: missing.svg: no such file; check the path"
    assert run(QUAD[0]).exit_code == 2
    assert run("-", "-").exit_code == 2
    assert "Exit status 0 when" in run("--help").output
