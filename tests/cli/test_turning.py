import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from cli.main import main

FIX = Path(__file__).resolve().parents[1] / "data" / "fixtures"
SQUARE_SVG = b'<svg xmlns="http://www.w3.org/2000/svg"><rect width="10" height="10"/></svg>'
CUSP_SVG = b'<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 L 10 0 L 5 0 L 5 5 Z"/></svg>'
HOLE_SVG = (b'<svg xmlns="http://www.w3.org/2000/svg"><path fill-rule="evenodd" '
            b'd="M 0 0 H 30 V 30 H 0 Z M 10 10 V 20 H 20 V 10 Z"/></svg>')


def run(*args, input=None):
    return CliRunner().invoke(main, list(args), input=input)


@pytest.mark.parametrize(
    "name, line",
    [
        ("fig8-quad-a.svg", "turning number -1, counter-clockwise, regular"),
        ("fig12-limacon-b.svg", "turning number -2, counter-clockwise, regular"),
        ("appA-eight-a.svg", "turning number 0, no orientation"),
    ],
)
def test_fixtures(name, line):
    r = run("turning", str(FIX / name))
    assert r.exit_code == 0, r.output
    assert r.output.startswith(f"{FIX / name}: {line}")


def test_stdin_and_clockwise():
    r = run("turning", "-", input=SQUARE_SVG)
    assert r.exit_code == 0
    assert r.output == "<stdin>: turning number 1, clockwise, regular\n"


def test_compound_shape_lists_subpaths():
    r = run("turning", "-", "--json", input=HOLE_SVG)
    assert r.exit_code == 0
    data = json.loads(r.output)
    assert [(d["subpath"], d["turning_number"]) for d in data["subpaths"]] == [(0, 1), (1, -1)]


def test_several_files_json():
    r = run("turning", str(FIX / "fig8-quad-a.svg"), str(FIX / "appA-eight-a.svg"), "--json")
    assert r.exit_code == 0
    data = json.loads(r.output)
    assert [d["subpaths"][0]["turning_number"] for d in data] == [-1, 0]


def test_not_regular():
    r = run("turning", "-", input=CUSP_SVG)
    assert r.exit_code == 0
    assert r.output.startswith("<stdin>: not regular (subpath is not regular: cusp at vertex")


def test_missing_file():
    r = run("turning", "nope.svg")
    assert r.exit_code == 1
    assert r.output.strip().splitlines()[-1] == "Error: nope.svg: no such file; check the path"


def test_usage():
    assert run("turning").exit_code == 2
    assert run("turning", "-", "-").exit_code == 2
    assert "turning number of each shape" in run("turning", "-h").output
