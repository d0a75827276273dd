import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

FIX = Path(__file__).resolve().parents[1] / "data" / "fixtures"
QUAD = [str(FIX / "fig8-quad-a.svg"), str(FIX / "fig8-quad-b.svg")]
SAMPLED = [str(FIX / "fig8-sampled-a.svg"), str(FIX / "fig8-sampled-b.svg")]
LIMACON = [str(FIX / "fig12-limacon-a.svg"), str(FIX / "fig12-limacon-b.svg")]
EIGHT = [str(FIX / "appA-eight-a.svg"), str(FIX / "appA-eight-b.svg")]


def run(*args):
    return CliRunner().invoke(main, ["compare", *args])


def table(output):
    """method -> cells of the text table."""
    rows = {}
    for line in output.strip().splitlines()[1:]:
        cells = line.split()
        rows[cells[0]] = cells[1:]
    return rows


# angle-length fails on smooth pairs once each edge is resampled into many (--samples 3000)
@pytest.mark.parametrize("args", [QUAD + ["--correspondence", "nodes"],
                                  SAMPLED + ["--samples", "3000", "--align", "none"]])
def test_figure8_angle_length_irregular_regmorph_not(args):
    r = run(*args, "--frames", "30")
    assert r.exit_code == 0, r.output
    rows = table(r.output)
    assert list(rows) == ["regmorph", "regmorph-avoid", "angle-length", "angle-length-uniform", "linear"]
    assert rows["regmorph-avoid"][:4] == ["0", "/", "30", "0"]  # the crossing-free mode is certified too
    assert rows["regmorph"][:4] == ["0", "/", "30", "0"]  # no irregular frame, no tau change
    assert int(rows["angle-length"][0]) > 0
    assert float(rows["angle-length"][4]) < 0  # an edge ran backwards


def test_json_and_filmstrip(tmp_path):
    out = tmp_path / "strip.svg"
    r = run(*QUAD, "--correspondence", "nodes", "--frames", "20", "--json", "-o", str(out))
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    by = {m["method"]: m for m in data["methods"]}
    assert by["regmorph"]["irregular_frames"] == 0
    assert by["angle-length"]["turning_numbers"] != [-1]  # it leaves the inputs' turning number
    svg = out.read_text()
    assert svg.startswith("<svg") and svg.count("angle-length") >= 2  # row labels


def test_flips_and_methods():
    r = run(*LIMACON, "--allow-flips", "--frames", "20", "--methods", "regmorph,linear", "--json")
    assert r.exit_code == 0, r.output
    by = {m["method"]: m for m in json.loads(r.output)["methods"]}
    assert list(by) == ["regmorph", "linear"]
    assert by["regmorph"]["irregular_frames"] == 0 and by["regmorph"]["turning_number_changes"] == 1


def test_regmorph_failure_is_a_row():
    r = run(*EIGHT, "--align", "none", "--frames", "11")
    assert r.exit_code == 0
    assert "regmorph              failed: turning number 0" in r.output


def test_errors(tmp_path):
    r = run(*QUAD, "--methods", "regmorph,bezier")
    assert r.exit_code == 2 and "'bezier' is not a valid method" in r.output
    r = run(*QUAD, "-o", str(tmp_path / "strip.txt"))
    assert r.exit_code == 2  # an output name of the wrong kind is a usage mistake
    assert r.output.strip().splitlines()[-1] == f"Error: {tmp_path / 'strip.txt'}: the filmstrip should be an .svg or .png file"
    assert run(*QUAD, "--frames", "1").exit_code == 2
    assert "min edge ratio" in run("-h").output
