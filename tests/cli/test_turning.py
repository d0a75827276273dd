import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

FIX = Path(__file__).resolve().parents[1] / "data" / "fixtures"
SQUARE_SVG = b'<svg xmlns="http://www.w3.org/2000/svg"><rect width="10" height="10"/></svg>'
#: A real cusp: a line meeting a semicircle tangentially (a line out and back is a hair, removed).
CUSP_SVG = b'<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 5 L 10 5 A 2.5 2.5 0 0 1 10 0 L 0 0 Z"/></svg>'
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
    assert r.output == ("<stdin>: not regular (cusp at the start of segment 1 (10, 5): segment 0 arrives there in "
                        "the opposite direction (turn within 1e-06 rad of pi); round the point, or morph with "
                        "--cusps cut)\n")


def test_missing_file():
    r = run("turning", "nope.svg")
    assert r.exit_code == 1
    assert r.output.strip().splitlines()[-1] == "Error: nope.svg: no such file; check the path"


ICONS = Path(__file__).resolve().parents[1] / "data" / "icons"
POOP = ICONS / "fontawesome" / "solid-poop.svg"


@pytest.mark.parametrize("samples", ["3", "10", "400", "20000"])
def test_poop_is_simple_at_every_sample_count(samples):
    r = run("turning", str(POOP), "--samples", samples)
    assert r.exit_code == 0
    assert r.output == f"{POOP}: turning number 1, clockwise, regular\n"


def _runner():
    try:
        return CliRunner(mix_stderr=False)
    except TypeError:  # click >= 8.2 keeps stderr apart already
        return CliRunner()


def test_scan_reports_every_file_and_fails_at_the_end(tmp_path):
    bad = tmp_path / "bad.svg"
    bad.write_bytes(b"<svg")
    good = str(FIX / "fig8-quad-a.svg")
    r = _runner().invoke(main, ["turning", good, str(bad), "nope.svg", str(POOP)])
    assert r.exit_code == 1
    assert r.stdout.splitlines() == [f"{good}: turning number -1, counter-clockwise, regular",
                                     f"{POOP}: turning number 1, clockwise, regular"]
    errors = r.stderr.splitlines()
    assert len(errors) == 2
    assert errors[0].startswith(f"Error: {bad}: malformed XML")
    assert errors[1] == "Error: nope.svg: no such file; check the path"


def test_scan_json_lines(tmp_path):
    bad = tmp_path / "bad.svg"
    bad.write_bytes(b'<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L10 0"/></svg>')
    good = str(FIX / "appA-eight-a.svg")
    r = _runner().invoke(main, ["turning", "--json-lines", str(bad), good, "-"], input=HOLE_SVG)
    assert r.exit_code == 1
    lines = [json.loads(line) for line in r.stdout.splitlines()]
    assert [e["file"] for e in lines] == [good, "<stdin>"]
    assert [[d["turning_number"] for d in e["subpaths"]] for e in lines] == [[0], [1, -1]]
    assert r.stderr.splitlines()[0].startswith(f"Error: {bad}: ")
    assert len(r.stderr.splitlines()) == 1


def test_scan_all_good_exits_zero():
    files = sorted(str(f) for f in (ICONS / "mdi").glob("arrow*.svg"))
    r = run("turning", "--json-lines", *files)
    assert r.exit_code == 0, r.output
    assert [json.loads(line)["file"] for line in r.output.splitlines()] == files


def test_usage():
    assert run("turning", "a.svg", "--json", "--json-lines").exit_code == 2
    assert run("turning").exit_code == 2
    assert run("turning", "-", "-").exit_code == 2
    assert "turning number of each shape" in run("turning", "-h").output
