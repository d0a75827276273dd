"""SPEC 8 as a table: every bad input gets one clear line, exit 1, and no output file.

Each case runs ``regmorph morph`` through click's CliRunner and checks:
exit status 1 (2 for usage mistakes), exactly one ``Error: FILE: ...`` line on
stderr naming the problem (other stderr lines may only be ``Note:``), no
traceback, nothing on stdout, and the output path absent afterwards, or still
holding its previous content when it existed before the run. The inputs are
the small files of ``tests/data/bad`` (see its README); the few that must be
big (size and segment limits) are generated into a temporary folder.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

BAD = Path(__file__).resolve().parents[1] / "data" / "bad"
OK = BAD / "ok-square.svg"
CIRCLE = BAD / "ok-circle.svg"
PREVIOUS = "previous content\n"


def _bad(name: str) -> str:
    return str(BAD / name)


def _morph_help() -> str:
    return CliRunner().invoke(main, ["morph", "--help"]).output


HAS_DIAGONALS = "--diagonal" in _morph_help()


def _huge_file(tmp: Path) -> str:
    path = tmp / "huge.svg"
    with open(path, "wb") as f:  # sparse: costs no disk space
        f.write(b'<svg xmlns="http://www.w3.org/2000/svg">')
        f.truncate(21 * 1024 * 1024)
    return str(path)


def _many_segments(tmp: Path) -> str:
    path = tmp / "many-segments.svg"
    d = "M0 0" + "h1v1" * 50_001 + "Z"
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>')
    return str(path)


def _many_elements(tmp: Path) -> str:
    path = tmp / "many-elements.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg"><rect width="1" height="1"/>'
                    + "<g/>" * 200_001 + "</svg>")
    return str(path)


def _empty_file(tmp: Path) -> str:
    path = tmp / "empty.svg"
    path.write_bytes(b"")
    return str(path)


def _unreadable(tmp: Path) -> str:
    if hasattr(os, "geteuid") and os.geteuid() != 0:
        path = tmp / "locked.svg"
        path.write_text(OK.read_text())
        path.chmod(0)
        return str(path)
    if os.path.exists("/proc/self/mem"):  # root reads anything; this one gives EIO
        return "/proc/self/mem"
    pytest.skip("no unreadable file available")


# id, argv builder (tmp folder -> SOURCE TARGET [options]), file named in the error, message regex
CASES = [
    ("missing-file", lambda tmp: [str(tmp / "nope.svg"), str(OK)], lambda tmp: str(tmp / "nope.svg"),
     r"no such file"),
    ("directory", lambda tmp: [str(BAD), str(OK)], lambda tmp: str(BAD), r"is a directory"),
    ("unreadable", lambda tmp: [_unreadable(tmp), str(OK)], None, r"cannot read the file"),
    ("empty-file", lambda tmp: [_empty_file(tmp), str(OK)], lambda tmp: str(tmp / "empty.svg"),
     r"file is empty"),
    ("malformed-xml", lambda tmp: [_bad("malformed.svg"), str(OK)], lambda tmp: _bad("malformed.svg"),
     r"malformed XML \(mismatched tag"),
    ("not-svg", lambda tmp: [_bad("not-svg.svg"), str(OK)], lambda tmp: _bad("not-svg.svg"),
     r"expected an <svg> root element, not <html>"),
    ("billion-laughs", lambda tmp: [_bad("billion-laughs.svg"), str(OK)],
     lambda tmp: _bad("billion-laughs.svg"), r"declares XML entities.*never expands or fetches"),
    ("quadratic-blowup", lambda tmp: [str(OK), _bad("quadratic-blowup.svg")],
     lambda tmp: _bad("quadratic-blowup.svg"), r"declares XML entities"),
    ("external-entity", lambda tmp: [_bad("external-entity.svg"), str(OK)],
     lambda tmp: _bad("external-entity.svg"), r"external references"),
    ("no-closed-shape", lambda tmp: [_bad("no-closed-shape.svg"), str(OK), "--strokes", "centerline"],
     lambda tmp: _bad("no-closed-shape.svg"), r"no closed shape; the file draws only line #1, a <line> \(an open path\)"),
    ("open-path", lambda tmp: [_bad("open-path.svg"), str(OK), "--strokes", "centerline"],
     lambda tmp: _bad("open-path.svg"),
     r"open path.*add Z"),
    ("empty-path", lambda tmp: [_bad("empty-path.svg"), str(OK)], lambda tmp: _bad("empty-path.svg"),
     r"path #1 is empty"),
    ("truncated-path-data", lambda tmp: [_bad("truncated-path.svg"), str(OK)],
     lambda tmp: _bad("truncated-path.svg"), r"path #1 has path data that cannot be parsed"),
    ("nan-points", lambda tmp: [_bad("nan-coordinate.svg"), str(OK)],
     lambda tmp: _bad("nan-coordinate.svg"), r"polygon #1 has points=.*not a number"),
    ("nan-path", lambda tmp: [_bad("nan-path.svg"), str(OK)], lambda tmp: _bad("nan-path.svg"),
     r"cannot be parsed.*NaN"),
    ("inf-coordinate", lambda tmp: [_bad("inf-coordinate.svg"), str(OK)],
     lambda tmp: _bad("inf-coordinate.svg"), r"NaN or infinite coordinate '1e999'"),
    ("bad-transform", lambda tmp: [_bad("bad-transform.svg"), str(OK)],
     lambda tmp: _bad("bad-transform.svg"), r"g #1 has transform rotate\(abc\)"),
    ("zero-area", lambda tmp: [_bad("zero-area.svg"), str(OK)], lambda tmp: _bad("zero-area.svg"),
     r"zero area"),
    ("single-point", lambda tmp: [str(OK), _bad("single-point.svg")],
     lambda tmp: _bad("single-point.svg"), r"draws no segment.*single point"),
    ("zero-radius", lambda tmp: [_bad("zero-radius.svg"), str(OK)], lambda tmp: _bad("zero-radius.svg"),
     r"r='0'; expected a positive radius"),
    ("cusp", lambda tmp: [_bad("cusp.svg"), str(OK)], lambda tmp: _bad("cusp.svg"),
     r"path #1, segment 2 at \(10, 10\) is a cusp: the outline turns back on itself there"),
    ("turning-zero-infeasible",
     lambda tmp: [_bad("figure-eight.svg"), _bad("figure-eight-mirror.svg"), "--align", "none"],
     lambda tmp: _bad("figure-eight-mirror.svg"), r"turning number 0.*infeasible for t in \[.*Theorem A\.1"),
    ("turning-numbers-differ", lambda tmp: [_bad("pentagram.svg"), str(OK)], lambda tmp: str(OK),
     r"turning number -2 and target -1.*--allow-flips"),
    ("turning-numbers-zero-and-one", lambda tmp: [_bad("figure-eight.svg"), str(OK)],
     lambda tmp: str(OK), r"turning number 0 and target 1.*Whitney-Graustein"),
    ("anchors-none", lambda tmp: [str(OK), str(CIRCLE), "--correspondence", "anchors"],
     lambda tmp: str(CIRCLE), r"needs data-anchor elements in both files"),
    ("anchor-missing",
     lambda tmp: [_bad("anchors-abc.svg"), _bad("anchors-ab.svg"), "--correspondence", "anchors"],
     lambda tmp: _bad("anchors-ab.svg"), r"anchor 'c' is in the source but missing"),
    ("anchors-out-of-order",
     lambda tmp: [_bad("anchors-abc.svg"), _bad("anchors-acb.svg"), "--correspondence", "anchors"],
     lambda tmp: _bad("anchors-acb.svg"), r"anchor 'c' is out of order"),
    ("anchor-duplicate",
     lambda tmp: [_bad("anchors-duplicate.svg"), _bad("anchors-abc.svg"), "--correspondence", "anchors"],
     lambda tmp: _bad("anchors-duplicate.svg"), r"two anchors are named 'a'"),
    ("unsupported-text", lambda tmp: [_bad("text-only.svg"), str(OK)], lambda tmp: _bad("text-only.svg"),
     r"<text> element.*convert it to a path"),
    ("unsupported-text-selected", lambda tmp: [_bad("text-only.svg"), str(OK), "--select", "label"],
     lambda tmp: _bad("text-only.svg"), r"is a <text> element.*convert it to a path"),
    ("unsupported-image", lambda tmp: [_bad("image-only.svg"), str(OK)],
     lambda tmp: _bad("image-only.svg"), r"<image> element"),
    ("select-missing", lambda tmp: [str(OK), str(CIRCLE), "--select", "nope"], lambda tmp: str(OK),
     r"no element with id 'nope' draws a shape; the file has no ids and 1 visible shape"),
    ("subpath-out-of-range", lambda tmp: [str(OK), str(CIRCLE), "--subpath", "3"], lambda tmp: str(OK),
     r"has 1 subpaths \(0\.\.0\), not subpath 3"),
    ("limit-huge-coordinates", lambda tmp: [_bad("huge-coordinates.svg"), str(OK)],
     lambda tmp: _bad("huge-coordinates.svg"), r"between 1e-100 and 1e\+100"),
    ("limit-tiny-coordinates", lambda tmp: [str(OK), _bad("tiny-coordinates.svg")],
     lambda tmp: _bad("tiny-coordinates.svg"), r"between 1e-100 and 1e\+100"),
    ("limit-file-size", lambda tmp: [_huge_file(tmp), str(OK)], lambda tmp: str(tmp / "huge.svg"),
     r"larger than the limit of 20 MB"),
    ("limit-segments", lambda tmp: [_many_segments(tmp), str(OK)],
     lambda tmp: str(tmp / "many-segments.svg"), r"more than the limit of 100000 path segments"),
    ("limit-elements", lambda tmp: [str(OK), _many_elements(tmp)],
     lambda tmp: str(tmp / "many-elements.svg"), r"more than the limit of 200000 XML elements"),
    ("limit-frames-times-samples",
     lambda tmp: [str(OK), str(CIRCLE), "--frames", "100000", "--samples", "100000"], lambda tmp: str(OK),
     r"above the limit of 5000000 for one job; use fewer --frames or --samples"),
    ("limit-frames-in-memory",  # ping-pong is not streamed: every frame is held in memory
     lambda tmp: [str(OK), str(CIRCLE), "--frames", "8000", "--samples", "400", "--loop", "pingpong"],
     lambda tmp: str(OK), r"above the limit of 2500000; use fewer --frames or --samples"),
]
if HAS_DIAGONALS:
    CASES.append(
        ("diagonals-crossing",
         lambda tmp: [_bad("diagonals-crossing.svg"), _bad("diagonals-ok.svg"), "--correspondence", "anchors"],
         # Either file may be named (the crossing is the same in both); see README.
         None, r"Error: \S*diagonals-(crossing|ok)\.svg: diagonals a:c and b:d cross"))
    CASES.append(
        ("diagonal-unknown-anchor",
         lambda tmp: [_bad("diagonals-ok.svg"), _bad("anchors-abc.svg"), "--diagonal", "a:d"],
         lambda tmp: _bad("anchors-abc.svg"), r"anchor 'd' is in the source but missing"))


def _run(argv, out: Path, existing: bool):
    if existing:
        out.write_text(PREVIOUS)
    result = CliRunner().invoke(main, ["morph", *argv, "-o", str(out)])
    return result


def _assert_clean_failure(result, out: Path, existing: bool, file: str | None, pattern: str, code=1):
    assert result.exit_code == code, result.output
    assert isinstance(result.exception, SystemExit), repr(result.exception)  # no crash
    assert "Traceback" not in result.output
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    errors = [line for line in lines if line.startswith("Error:")]
    assert len(errors) == 1 and lines[-1] == errors[0], result.stderr
    assert all(line.startswith("Note: ") for line in lines[:-1]), result.stderr
    line = errors[0]
    if file is not None:
        assert line.startswith(f"Error: {file}: "), line
    assert re.search(pattern, line), line
    if existing:
        assert out.read_text() == PREVIOUS
    else:
        assert not out.exists()
    leftovers = [p.name for p in out.parent.iterdir() if p.name.startswith(".regmorph-")]
    assert leftovers == []


@pytest.mark.parametrize("existing", [False, True], ids=["new", "existing"])
@pytest.mark.parametrize("argv, file, pattern", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input(tmp_path, argv, file, pattern, existing):
    out = tmp_path / "out.svg"
    result = _run(argv(tmp_path), out, existing)
    _assert_clean_failure(result, out, existing, file(tmp_path) if file else None, pattern)


#: Limits on an option's own value are usage mistakes (exit 2, one line, the limit named).
OPTION_LIMITS = [
    ("limit-samples", ["--samples", "300000"], "--samples", r"300000 samples is above the limit of 200000"),
    ("limit-frames", ["--frames", "100001"], "--frames", r"100001 frames is above the limit of 100000"),
    ("limit-frames-huge", ["--frames", "1000000000"], "--frames",
     r"1000000000 frames is above the limit of 100000"),
    ("limit-fps-duration", ["--duration", "1e308", "--fps", "1000"], "--fps",
     r"--duration 1e\+308 at --fps 1000 is more than 1e\+308 frames, above the limit of 100000"),
]


@pytest.mark.parametrize("existing", [False, True], ids=["new", "existing"])
@pytest.mark.parametrize("args, file, pattern", [c[1:] for c in OPTION_LIMITS], ids=[c[0] for c in OPTION_LIMITS])
def test_option_limits_exit_2(tmp_path, args, file, pattern, existing):
    out = tmp_path / "out.svg"
    result = _run([str(OK), str(CIRCLE), *args], out, existing)
    _assert_clean_failure(result, out, existing, file, pattern, code=2)


def test_bad_stdin(tmp_path, monkeypatch):
    out = tmp_path / "out.svg"
    result = CliRunner().invoke(main, ["morph", "-", str(OK), "-o", str(out)], input=b"<svg")
    _assert_clean_failure(result, out, False, "<stdin>", r"malformed XML")


@pytest.mark.parametrize(
    "output, pattern",
    [
        ("missing-folder/out.svg", r"the output folder .* does not exist"),
        ("out.pdf", r"the output should be an \.svg"),
        ("frames_%d_%d.svg", r"exactly one integer field"),
        ("frames_%%.svg", r"exactly one integer field"),
    ],
    ids=["missing-folder", "unknown-extension", "two-fields", "no-field"],
)
def test_bad_output(tmp_path, output, pattern):
    out = tmp_path / output
    result = CliRunner().invoke(main, ["morph", str(OK), str(CIRCLE), "-o", str(out)])
    code = 1 if output.startswith("missing-folder") else 2  # a name of the wrong kind is a usage mistake
    _assert_clean_failure(result, tmp_path / "never.svg", False, str(out), pattern, code=code)
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_report_to_a_folder_leaves_no_animation(tmp_path):
    """The animation and the report land together: a report that cannot be written
    takes the animation with it."""
    out = tmp_path / "out.svg"
    folder = tmp_path / "reports"
    folder.mkdir()
    result = CliRunner().invoke(main, ["morph", str(OK), str(CIRCLE), "-o", str(out),
                                       "--report", str(folder)])
    _assert_clean_failure(result, out, False, str(folder), r"is a folder")
    assert list(folder.iterdir()) == []


@pytest.mark.parametrize(
    "argv",
    [
        ["morph", str(OK), str(CIRCLE), "-o", "x.svg", "--no-such-option"],
        ["morph", str(OK), str(CIRCLE), "-o", "x.svg", "--frames", "1"],
        ["morph", str(OK), str(CIRCLE), "-o", "x.svg", "--frames", "many"],
        ["morph", str(OK), str(CIRCLE), "-o", "x.svg", "--samples", "2"],
        ["morph", str(OK), str(CIRCLE), "-o", "x.svg", "--solver", "magic"],
        ["morph", str(OK), str(CIRCLE), "-o", "x.svg", "--duration", "0"],
        ["morph", str(OK), str(CIRCLE)],
        ["morph", str(OK)],
        ["morph", "-", "-", "-o", "x.svg"],
        ["morph", str(OK), str(CIRCLE), "-o", "-", "--report", "-"],
        ["no-such-command"],
    ],
    ids=["unknown-option", "frames-too-few", "frames-not-a-number", "samples-too-few", "bad-choice",
         "zero-duration", "missing-output", "missing-target", "two-stdins", "two-stdouts",
         "unknown-command"],
)
def test_usage_errors_exit_2(tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, argv)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert "Error:" in result.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("source", ["ok-square.svg", "big-coordinates.svg"])
def test_good_input_still_works(tmp_path, source):
    """The table's partner files are fine on their own, and so are 1e12 coordinates."""
    out = tmp_path / "out.svg"
    result = CliRunner().invoke(main, ["morph", _bad(source), str(CIRCLE), "-o", str(out), "--frames", "5"])
    assert result.exit_code == 0, result.output
    assert out.read_text().startswith("<svg")
    assert [p.name for p in tmp_path.iterdir()] == ["out.svg"]


def _commands() -> list[str]:
    from click import Context

    return main.list_commands(Context(main))


OTHER_COMMANDS = {
    "turning": lambda bad: ["turning", bad],
    "check": lambda bad: ["check", bad, str(OK)],
    "compare": lambda bad: ["compare", bad, str(OK), "--frames", "5"],
    "blend": lambda bad: ["blend", str(OK), bad, "--weights", "0.5,0.5", "-o", "{out}"],
}


@pytest.mark.parametrize("bad, pattern", [("nope.svg", "no such file"),
                                          ("billion-laughs.svg", "declares XML entities"),
                                          ("open-path.svg", "open path")],
                         ids=["missing", "bomb", "open-path"])
@pytest.mark.parametrize("command", sorted(OTHER_COMMANDS))
def test_every_command_refuses_bad_input_cleanly(tmp_path, command, bad, pattern):
    if command not in _commands():
        pytest.skip(f"no {command} command yet")
    out = tmp_path / "out.svg"
    argv = [a.replace("{out}", str(out)) for a in OTHER_COMMANDS[command](_bad(bad))]
    if bad == "open-path.svg":  # bad only when stroked paths are read as centrelines (the default outlines it)
        argv += ["--strokes", "centerline"]
    result = CliRunner().invoke(main, argv)
    assert result.exit_code == 1, result.output
    assert isinstance(result.exception, SystemExit)
    errors = [line for line in result.stderr.splitlines() if line.startswith("Error:")]
    assert len(errors) == 1 and re.search(pattern, errors[0]), result.stderr
    assert _bad(bad) in errors[0]  # the message names the bad file
    assert not out.exists()
