"""Issue 17: bounded work on every legal input, no traceback, one rule for exit codes.

Each case of the issue is one test here (marker ``reliability``); the ones that
would allocate gigabytes if they regressed run in a subprocess under a memory
ulimit (``tests/cli/limited.py``, marker ``heavy``).
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

import shlex

from .limited import REGMORPH, env, error_lines, run_limited, wait_until_writing

pytestmark = pytest.mark.reliability

ROOT = Path(__file__).resolve().parents[2]
BAD = ROOT / "tests" / "data" / "bad"
OK = str(BAD / "ok-square.svg")
CIRCLE = str(BAD / "ok-circle.svg")
STAR = str(ROOT / "samples" / "bootstrap-star-fill.svg")
PENTAGON = str(ROOT / "samples" / "bootstrap-pentagon-fill.svg")


def run(argv, **kw):
    return CliRunner().invoke(main, [str(a) for a in argv], **kw)


def one_error(result, code: int, pattern: str) -> str:
    """The run failed with ``code`` and exactly one ``Error:`` line matching ``pattern``."""
    assert result.exit_code == code, (result.exit_code, result.output)
    assert "Traceback" not in result.output
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("Error:")]
    assert len(errors) == 1 and lines[-1] == errors[0], result.stderr
    assert re.search(pattern, errors[0]), errors[0]
    return errors[0]


# ----------------------------------------------------------------------------- item 2: DTD


def _attlist_bomb(path: Path) -> Path:
    """326 KB: one 256 KB attribute default copied into 16,000 elements (4.2 GB unchecked)."""
    big = "x" * 256 * 1024
    path.write_text('<!DOCTYPE svg [<!ATTLIST g a CDATA "' + big + '">]>'
                    '<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0h10v10h-10z"/>'
                    + "<g/>" * 16_000 + "</svg>")
    return path


@pytest.mark.heavy
def test_attlist_default_amplification_is_refused_at_once(tmp_path):
    bomb = _attlist_bomb(tmp_path / "attlist.svg")
    proc = run_limited(["morph", bomb, OK, "-o", tmp_path / "out.svg"])
    assert proc.returncode == 1
    assert error_lines(proc) == [
        f"Error: {bomb}: refused: the document declares XML entities, external references, attribute "
        "defaults or other declarations in an internal DTD subset (<!DOCTYPE ... [ ... ]>); regmorph "
        "never expands or fetches them. Remove the [ ... ] part of the <!DOCTYPE>"]
    assert not (tmp_path / "out.svg").exists()


@pytest.mark.parametrize("subset", ['<!ATTLIST g a CDATA "x">', "<!ELEMENT svg ANY>", "<!-- nothing -->", ""])
def test_every_internal_subset_is_refused(tmp_path, subset):
    path = tmp_path / "dtd.svg"
    path.write_text(f'<!DOCTYPE svg [{subset}]><svg xmlns="http://www.w3.org/2000/svg">'
                    '<path d="M0 0h10v10h-10z"/></svg>')
    one_error(run(["turning", path]), 1, r"internal DTD subset")


def test_a_doctype_without_internal_subset_is_still_read(tmp_path):
    path = tmp_path / "public.svg"
    path.write_text('<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" '
                    '"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">'
                    '<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0h10v10h-10z"/></svg>')
    result = run(["turning", path])
    assert result.exit_code == 0 and "turning number 1" in result.stdout


# ----------------------------------------------------------------------------- item 4: stdin


@pytest.mark.heavy
def test_endless_stdin_stops_at_the_file_limit(tmp_path):
    with open("/dev/zero", "rb") as zero:
        proc = run_limited(["morph", "-", OK, "-o", tmp_path / "out.svg"], stdin=zero)
    assert proc.returncode == 1
    assert error_lines(proc) == ["Error: <stdin>: file is larger than the limit of 20 MB (20971520 bytes); "
                                 "simplify or split it"]


def test_closed_stdin_is_an_input_error(tmp_path):
    proc = run_limited(["morph", "-", OK, "-o", tmp_path / "out.svg"], close_stdin=True)
    assert proc.returncode == 1
    assert error_lines(proc) == ["Error: <stdin>: standard input is closed; give a file name instead of -"]


# ----------------------------------------------------------------------------- item 5: limits first


@pytest.mark.heavy
@pytest.mark.parametrize("args, line", [
    (["--frames", "1000000000"], "Error: --frames: 1000000000 frames is above the limit of 100000"),
    (["--frames", "99999999999999999999999"],
     "Error: --frames: 99999999999999999999999 frames is above the limit of 100000"),
    (["--samples", "1000000000"], "Error: --samples: 1000000000 samples is above the limit of 200000"),
    (["--fps", "1000", "--duration", "1e308"],
     "Error: --fps: --duration 1e+308 at --fps 1000 is more than 1e+308 frames, above the limit of 100000"),
    (["--fps", "1000", "--duration", "1e6"],
     "Error: --fps: --duration 1e+06 at --fps 1000 is 1000000001 frames, above the limit of 100000"),
], ids=["frames-1e9", "frames-1e22", "samples-1e9", "fps-overflow", "fps-duration"])
def test_counts_are_checked_before_anything_is_allocated(tmp_path, args, line):
    proc = run_limited(["morph", OK, CIRCLE, "-o", tmp_path / "out.svg", *args])
    assert proc.returncode == 2
    assert error_lines(proc) == [line]


@pytest.mark.heavy
def test_filmstrip_frames_count_against_the_vertex_limit(tmp_path):
    proc = run_limited(["morph", OK, CIRCLE, "-o", tmp_path / "out.svg", "--samples", "200000",
                        "--frames", "2", "--filmstrip", tmp_path / "fs.svg", "--filmstrip-frames", "100"])
    assert proc.returncode == 1
    assert error_lines(proc)[-1].startswith(f"Error: {OK}: 100 frames of 200")
    assert "above the limit of 2500000 for the filmstrip" in error_lines(proc)[-1]
    assert sorted(p.name for p in tmp_path.iterdir()) == []


@pytest.mark.parametrize("grid, code, pattern", [
    ("300x300", 2, r"^Error: --grid: a 300x300 grid is above the limit of 50 rows and 50 columns$"),
    ("3000x3000", 2, r"^Error: --grid: a 3000x3000 grid is above the limit of 50 rows and 50 columns$"),
    ("2x51", 2, r"above the limit of 50 rows"),
    ("-3x4", 2, r"should be ROWSxCOLS"),
])
def test_blend_grid_has_a_limit(tmp_path, grid, code, pattern):
    result = run(["blend", OK, CIRCLE, OK, CIRCLE, "--grid", grid, "-o", tmp_path / "g.svg"])
    assert result.exit_code == code and "Traceback" not in result.output
    assert re.search(pattern, result.stderr.strip().splitlines()[-1]), result.stderr
    assert not (tmp_path / "g.svg").exists()


def test_blend_grid_cells_count_against_the_vertex_limit(tmp_path):
    result = run(["blend", OK, CIRCLE, OK, CIRCLE, "--grid", "50x50", "--samples", "4000",
                  "-o", tmp_path / "g.svg"])
    one_error(result, 1, r"2500 frames of \d+ vertices is \d+ vertices, above the limit of 2500000 "
                         r"\(blends x vertices\)")


@pytest.mark.parametrize("pattern, line", [
    ("f_%.999999999d.svg", "the frame pattern's field '%.999999999d' is wider than 32 digits; use %04d"),
    ("f_%999999999d.svg", "the frame pattern's field '%999999999d' is wider than 32 digits; use %04d"),
    ("f_%c.svg", "a frame pattern needs exactly one integer field such as %04d"),
    ("f_%s.svg", "a frame pattern needs exactly one integer field such as %04d"),
    ("f_%(x)d.svg", "a frame pattern needs exactly one integer field such as %04d"),
    ("f_%*d.svg", "a frame pattern needs exactly one integer field such as %04d"),
])
def test_frame_patterns_are_checked_before_formatting(tmp_path, pattern, line):
    out = tmp_path / pattern
    result = run(["morph", OK, CIRCLE, "-o", out])
    assert result.exit_code == 2
    assert result.stderr.strip() == f"Error: {out}: {line}"
    assert list(tmp_path.iterdir()) == []


def test_a_wide_but_legal_pattern_works(tmp_path):
    result = run(["morph", OK, CIRCLE, "--frames", "2", "-o", tmp_path / "f_%032d.svg"])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"f_{0:032d}.svg", f"f_{1:032d}.svg"]


# ----------------------------------------------------------------------------- items 9, 10: NaN, inf


NON_FINITE = ["nan", "NaN", "inf", "-inf", "1e999"]


@pytest.mark.parametrize("value", NON_FINITE)
@pytest.mark.parametrize("argv", [
    ["morph", OK, CIRCLE, "-o", "{out}", "--fps", "{v}"],
    ["morph", OK, CIRCLE, "-o", "{out}", "--duration", "{v}"],
    ["morph", OK, CIRCLE, "-o", "{out}", "--duration", "{v}", "--fps", "10"],
    ["blend", OK, CIRCLE, "--weights", "{v},0.5", "-o", "{out}"],
], ids=["fps", "duration", "duration-with-fps", "weights"])
def test_non_finite_option_values_are_usage_errors(tmp_path, argv, value):
    out = tmp_path / "out.svg"
    result = run([a.replace("{out}", str(out)).replace("{v}", value) if isinstance(a, str) else a
                  for a in argv])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert "Error:" in result.stderr
    assert not out.exists()


@pytest.mark.parametrize("attrs, line", [
    ('opacity="nan"', 'opacity="nan" is not a finite number; fix or remove it'),
    ('style="opacity: inf"', 'opacity="inf" is not a finite number; fix or remove it'),
    ('stroke="red" stroke-width="1e999"', 'stroke-width="inf" is not a finite number; fix or remove it'),
])
def test_non_finite_style_numbers_are_input_errors(tmp_path, attrs, line):
    src = tmp_path / "style.svg"
    src.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path {attrs} d="M0 0h10v10h-10z"/></svg>')
    out = tmp_path / "out.svg"
    result = run(["morph", src, CIRCLE, "-o", out])
    assert one_error(result, 1, "finite") == f"Error: {src}: {line}"
    assert not out.exists()


def test_a_big_filmstrip_png_fits_cairo(tmp_path):
    pytest.importorskip("cairosvg")
    from PIL import Image

    result = run(["morph", OK, CIRCLE, "--samples", "40", "--frames", "2", "-o", tmp_path / "a.svg",
                  "--filmstrip", tmp_path / "fs.png", "--filmstrip-frames", "99"])
    assert result.exit_code == 0, result.output
    with Image.open(tmp_path / "fs.png") as im:
        assert max(im.size) <= 32767


def test_closed_stdout_is_an_error_for_every_command_that_prints(tmp_path):
    for argv, line in [
        (["morph", OK, CIRCLE, "-o", "-"], "Error: -: cannot write to standard output (standard output is closed)"),
        (["turning", OK], "Error: -: standard output is closed; this command prints its result there"),
        (["check", OK, CIRCLE], "Error: -: standard output is closed; this command prints its result there"),
        (["compare", OK, CIRCLE, "--frames", "3"],
         "Error: -: standard output is closed; this command prints its result there"),
    ]:
        proc = run_limited(argv, close_stdout=True)
        assert proc.returncode == 1, (argv, proc.stderr)
        assert error_lines(proc) == [line]


def test_a_short_write_to_standard_output_is_an_error(tmp_path):
    """``-o - | head -c 10``: the reader stops early, the run fails (exit 1), not exit 0."""
    proc = subprocess.Popen(
        f"{' '.join(shlex.quote(a) for a in REGMORPH)} "
        f"morph {OK} {CIRCLE} --samples 20000 --frames 30 -o - | head -c 10 > /dev/null; "
        "echo ${PIPESTATUS[0]} >&2",
        shell=True, executable="/bin/bash", stderr=subprocess.PIPE,
        env=env())
    _, err = proc.communicate(timeout=120)
    lines = err.decode().strip().splitlines()
    assert lines == ["Error: -: standard output was closed before everything was written "
                     "(the reading program stopped early)", "1"]


# ----------------------------------------------------------------------------- item 15: one rule


COMMAND_ARGS = {
    "morph": [STAR, PENTAGON, "-o", "{out}"],
    "blend": [STAR, PENTAGON, "-o", "{out}"],
    "check": [STAR, PENTAGON],
    "compare": [STAR, PENTAGON, "--frames", "3"],
    "turning": [STAR],
}

#: (command, option arguments) that are wrong on any input: exit 2.
USAGE_MISTAKES = [
    ("morph", ["--frames", "1"]), ("morph", ["--frames", "x"]), ("morph", ["--frames", "100001"]),
    ("morph", ["--samples", "2"]), ("morph", ["--samples", "200001"]), ("morph", ["--duration", "0"]),
    ("morph", ["--duration", "-1"]), ("morph", ["--fps", "0"]), ("morph", ["--fps", "1001"]),
    ("morph", ["--fps", "10", "--frames", "5", "--duration", "1"]), ("morph", ["--easing", "bounce"]),
    ("morph", ["--loop", "never"]), ("morph", ["--precision", "1"]), ("morph", ["--precision", "16"]),
    ("morph", ["--width", "8"]), ("morph", ["--width", "9000"]), ("morph", ["--solver", "mosek"]),
    ("morph", ["--correspondence", "x"]), ("morph", ["--align", "x"]), ("morph", ["--subpath", "-1"]),
    ("morph", ["--unpaired", "x"]), ("morph", ["--method", "x"]), ("morph", ["--bspline", "4"]),
    ("morph", ["--filmstrip", "fs.jpg"]), ("morph", ["--filmstrip-frames", "1"]),
    ("morph", ["--filmstrip-frames", "101"]), ("morph", ["--report", "-", "-o", "-"]),
    ("blend", ["--weights", "0.5,0.6"]), ("blend", ["--weights", "1.5,-0.5"]), ("blend", ["--weights", "a,b"]),
    ("blend", ["--weights", "1"]), ("blend", ["--grid", "4x4"]), ("blend", ["--samples", "200001"]),
    ("check", ["--samples", "200001"]), ("check", ["--align", "x"]),
    ("compare", ["--frames", "2001"]), ("compare", ["--methods", "x"]), ("compare", ["-o", "strip.txt"]),
    ("compare", ["--filmstrip-frames", "101"]), ("compare", ["--samples", "2"]),
    ("turning", ["--samples", "200001"]), ("turning", ["--no-such-option"]),
]


@pytest.mark.parametrize("command, args", USAGE_MISTAKES,
                         ids=[f"{c}{''.join(a)}"[:60] for c, a in USAGE_MISTAKES])
def test_every_usage_mistake_exits_2(tmp_path, monkeypatch, command, args):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out.svg"
    base = [a.replace("{out}", str(out)) for a in COMMAND_ARGS[command]]
    if "-o" in args and "-o" in base:  # the case gives its own output
        i = base.index("-o")
        base = base[:i] + base[i + 2:]
    result = run([command, *base, *args])
    assert result.exit_code == 2, (result.exit_code, result.output)
    assert "Traceback" not in result.output
    assert [line for line in result.stderr.splitlines() if line.startswith("Error:")], result.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", sorted(COMMAND_ARGS))
def test_every_command_takes_q_and_prints_no_notes(tmp_path, command):
    out = tmp_path / "out.svg"
    # The target drawn the other way round gives a note ("reversed to match").
    flipped = tmp_path / "flipped.svg"
    flipped.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0v10h10v-10z"/></svg>')
    argv = [a.replace("{out}", str(out)) for a in COMMAND_ARGS[command]]
    argv = [OK if a == STAR else str(flipped) if a == PENTAGON else a for a in argv]
    loud = run([command, *argv])
    quiet = run([command, *argv, "-q"])
    assert loud.exit_code == quiet.exit_code == 0, quiet.output
    assert quiet.stderr == ""
    if command != "turning":
        assert "Note:" in loud.stderr


def test_raster_output_without_the_extra_is_a_usage_mistake(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "cairosvg", None)
    result = run(["morph", OK, CIRCLE, "-o", tmp_path / "x.png"])
    assert result.exit_code == 2  # x.png is not a pattern: the kind is wrong before the extra matters
    result = run(["morph", OK, CIRCLE, "-o", tmp_path / "x.gif"])
    one_error(result, 2, r"raster output needs the raster extra")


# ----------------------------------------------------------------------------- item 11: collisions


def _collision_cases(tmp: Path):
    a = tmp / "a.svg"
    src = tmp / "src.svg"
    src.write_text(Path(OK).read_text())
    link = tmp / "link.svg"
    link.symlink_to(src)
    hard = tmp / "hard.svg"
    import os

    os.link(src, hard)
    sub = tmp / "sub"
    sub.mkdir()
    (tmp / "g_2.svg").write_text(Path(CIRCLE).read_text())
    return src, {
        "report-is-output": (["morph", src, CIRCLE, "-o", a, "--report", a],
                             f"Error: {a}: --report and -o name the same file; give them different names"),
        "report-is-output-dotted": (["morph", src, CIRCLE, "-o", a, "--report", sub / ".." / "a.svg"],
                                    f"Error: {sub / '..' / 'a.svg'}: --report and -o name the same file; "
                                    "give them different names"),
        "filmstrip-is-output": (["morph", src, CIRCLE, "-o", a, "--filmstrip", a],
                                f"Error: {a}: --filmstrip and -o name the same file; give them different names"),
        "report-is-a-frame": (["morph", src, CIRCLE, "--frames", "5", "-o", tmp / "f_%02d.svg",
                               "--report", tmp / "f_03.svg"],
                              f"Error: {tmp / 'f_03.svg'}: frame {tmp / 'f_03.svg'} of the -o pattern is "
                              "--report; give them different names"),
        "output-is-input": (["morph", src, CIRCLE, "-o", src],
                            f"Error: {src}: -o names the input file {src}; regmorph never overwrites its "
                            "inputs, give another name"),
        "output-is-input-via-symlink": (["morph", src, CIRCLE, "-o", link],
                                        f"Error: {link}: -o names the input file {src}; regmorph never "
                                        "overwrites its inputs, give another name"),
        "output-is-input-via-hard-link": (["morph", src, CIRCLE, "-o", hard],
                                          f"Error: {hard}: -o names the input file {src}; regmorph never "
                                          "overwrites its inputs, give another name"),
        "report-is-input": (["morph", CIRCLE, src, "-o", a, "--report", src],
                            f"Error: {src}: --report names the input file {src}; regmorph never overwrites "
                            "its inputs, give another name"),
        "frame-is-input": (["morph", src, tmp / "g_2.svg", "--frames", "5", "-o", tmp / "g_%d.svg"],
                           f"Error: {tmp / 'g_2.svg'}: frame {tmp / 'g_2.svg'} of the -o pattern is the input "
                           f"file {tmp / 'g_2.svg'}; give them different names"),
        "compare-output-is-input": (["compare", src, CIRCLE, "--frames", "3", "-o", src],
                                    f"Error: {src}: -o names the input file {src}; regmorph never overwrites "
                                    "its inputs, give another name"),
        "blend-report-is-output": (["blend", src, CIRCLE, "-o", a, "--report", a],
                                   f"Error: {a}: --report and -o name the same file; give them different names"),
        "blend-output-is-input": (["blend", src, CIRCLE, "-o", link],
                                  f"Error: {link}: -o names the input file {src}; regmorph never overwrites "
                                  "its inputs, give another name"),
    }


COLLISIONS = ["report-is-output", "report-is-output-dotted", "filmstrip-is-output", "report-is-a-frame",
              "output-is-input", "output-is-input-via-symlink", "output-is-input-via-hard-link",
              "report-is-input", "frame-is-input", "compare-output-is-input", "blend-report-is-output",
              "blend-output-is-input"]


@pytest.mark.parametrize("case", COLLISIONS)
def test_colliding_paths_exit_2_and_touch_nothing(tmp_path, case):
    src, cases = _collision_cases(tmp_path)
    argv, line = cases[case]
    before = sorted(p.name for p in tmp_path.iterdir())
    result = run(argv)
    assert result.exit_code == 2, result.output
    assert result.stderr.strip() == line
    assert src.read_text() == Path(OK).read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == before


# ----------------------------------------------------------------------------- items 12, 13: groups


def _frames(folder: Path) -> dict[str, str]:
    return {p.name: p.read_text() for p in sorted(folder.iterdir())}


def test_a_failed_rename_leaves_the_old_frames_in_place(tmp_path, monkeypatch):
    import os

    import io_svg.atomic

    for i in range(10):
        (tmp_path / f"f_{i:02d}.svg").write_text(f"old {i}\n")
    before = _frames(tmp_path)
    real = os.replace
    calls = []

    def failing_replace(a, b, *args, **kw):
        if str(a).startswith(str(tmp_path / io_svg.atomic.TEMP_PREFIX)) and str(b).endswith(".svg"):
            calls.append(b)
            if len(calls) == 8:
                raise OSError(28, "No space left on device", str(a))
        return real(a, b, *args, **kw)

    monkeypatch.setattr(io_svg.atomic.os, "replace", failing_replace)
    result = run(["morph", OK, CIRCLE, "--frames", "10", "-o", tmp_path / "f_%02d.svg"])
    one_error(result, 1, r"cannot write the output \(No space left on device\)")
    assert _frames(tmp_path) == before  # frames 0-6 got their old files back


def test_an_animation_whose_report_fails_keeps_its_old_file(tmp_path):
    out = tmp_path / "out.svg"
    out.write_text("old animation\n")
    folder = tmp_path / "report"
    folder.mkdir()
    result = run(["morph", OK, CIRCLE, "-o", out, "--report", folder])
    one_error(result, 1, "is a folder")
    assert out.read_text() == "old animation\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.svg", "report"]


def test_stale_frames_are_noted_and_cleaned_with_clean(tmp_path):
    pattern = tmp_path / "f_%02d.svg"
    assert run(["morph", OK, CIRCLE, "--frames", "8", "-o", pattern]).exit_code == 0
    result = run(["morph", OK, CIRCLE, "--frames", "5", "-o", pattern])
    assert result.exit_code == 0
    assert result.stderr.strip() == (f"Note: 3 frames of an earlier run ({tmp_path / 'f_05.svg'} to "
                                     f"{tmp_path / 'f_07.svg'}) are still in the folder; --clean removes them")
    assert len(list(tmp_path.iterdir())) == 8
    result = run(["morph", OK, CIRCLE, "--frames", "5", "-o", pattern, "--clean"])
    assert result.exit_code == 0
    assert result.stderr.strip() == (f"Note: removed 3 frames of an earlier run ({tmp_path / 'f_05.svg'} to "
                                     f"{tmp_path / 'f_07.svg'})")
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"f_{i:02d}.svg" for i in range(5)]


def test_every_file_and_its_folder_are_fsynced(tmp_path, monkeypatch):
    import os

    import io_svg.atomic

    synced = []
    real = os.fsync

    def fsync(fd):
        synced.append(os.readlink(f"/proc/self/fd/{fd}") if os.path.exists("/proc/self/fd") else fd)
        return real(fd)

    monkeypatch.setattr(io_svg.atomic.os, "fsync", fsync)
    result = run(["morph", OK, CIRCLE, "--frames", "3", "-o", tmp_path / "f_%d.svg",
                  "--report", tmp_path / "r.json"])
    assert result.exit_code == 0
    assert len(synced) == 5  # three frames, the report, and their folder
    if os.path.exists("/proc/self/fd"):
        assert synced[-1] == str(tmp_path)


@pytest.mark.parametrize("sig, code", [("SIGINT", 130), ("SIGTERM", 143), ("SIGHUP", 129), ("SIGQUIT", 131)])
def test_signals_while_writing_exit_128_plus_n_and_keep_old_files(tmp_path, sig, code):
    """Interrupted while frames are being written: no temporary file, old frames as they were."""
    import os
    import signal

    out = tmp_path / "frames"
    out.mkdir()
    (out / "f_0000.svg").write_text("old\n")
    proc = subprocess.Popen(REGMORPH + ["morph", OK, CIRCLE, "--frames", "3000", "--samples", "300", "-q",
                                        "-o", str(out / "f_%04d.svg")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env(), cwd=tmp_path)
    try:
        wait_until_writing(proc, out)
        proc.send_signal(getattr(signal, sig))
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == code
    assert err.decode().strip() == f"Error: interrupted ({sig}); existing outputs were left as they were"
    assert os.listdir(out) == ["f_0000.svg"]
    assert (out / "f_0000.svg").read_text() == "old\n"


# ----------------------------------------------------------------------------- item 6: check --align none


@pytest.mark.heavy
def test_check_align_none_on_10000_vertex_figure_eights_is_bounded(tmp_path):
    """The alternatives search scores every start shift by FFT and searches few of them (was O(n^2) x 64)."""
    a, b = ROOT / "samples" / "appA-eight-a.svg", ROOT / "samples" / "appA-eight-b.svg"
    proc = run_limited(["check", a, b, "--align", "none", "--samples", "10000"], timeout=120)
    assert proc.returncode == 1, proc.stderr
    out = proc.stdout.decode().splitlines()
    assert out[0].startswith("not feasible: both turning numbers are 0")
    assert "  correspondences that work (target vertex that should match source vertex 0):" in out
    assert out[-2:] == ["  morph succeeds with --align angle", "morph would fail"]


def test_an_overflowed_anchor_is_an_input_error_not_a_success(tmp_path):
    src = tmp_path / "anchors.svg"
    src.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 20"><circle cx="10" cy="10" r="8"/>'
                   '<circle data-anchor="a" cx="1e308" cy="1e308" r="0.5"/>'
                   '<circle data-anchor="b" cx="10" cy="18" r="0.5"/></svg>')
    result = run(["morph", src, src, "--correspondence", "anchors", "-o", tmp_path / "out.svg"])
    assert one_error(result, 1, "anchor") == (
        f"Error: {src}: circle #2 marks anchor 'a' at (1e+308, 1e+308); anchor coordinates must lie "
        "within 1e+100: move it onto the shape")
    assert not (tmp_path / "out.svg").exists()


@pytest.mark.parametrize("output, what", [("a.gif", "a GIF"), ("f_%04d.png", "a PNG sequence")])
def test_raster_jobs_have_a_pixel_limit(tmp_path, output, what):
    """100 frames at 4000 px would render 1.6 gigapixels (minutes): refused before the first frame."""
    pytest.importorskip("cairosvg")
    out = tmp_path / output
    result = run(["morph", OK, CIRCLE, "--frames", "100", "--width", "4000", "-o", out])
    line = one_error(result, 1, "pixels")
    assert re.search(rf"{what} of 100 frames of 4000 x \d+ pixels is \d+ pixels, above the limit of "
                     r"125000000; use fewer --frames or a smaller --width$", line), line
    assert list(tmp_path.iterdir()) == []


# ----------------------------------------------------------------------------- the limits table (bench/limits.py)


def _squares(path: Path, count: int, extra: str = "") -> Path:
    """One path of ``count`` small squares (``count`` subpaths), and ``extra`` elements."""
    d = "".join(f"M{3 * (i % 40)} {3 * (i // 40)}h2v2h-2z" for i in range(count))
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path id="many" d="{d}"/>{extra}</svg>')
    return path


def test_more_subpaths_than_the_limit_are_refused_before_any_is_built(tmp_path, monkeypatch):
    from io_svg import outline
    from io_svg.outline import MAX_SUBPATHS

    built = []
    real = outline._segments
    monkeypatch.setattr(outline, "_segments", lambda *a: built.append(1) or real(*a))
    many = _squares(tmp_path / "many.svg", MAX_SUBPATHS + 1)
    for argv in (["turning", many], ["check", many, OK], ["morph", OK, many, "-o", tmp_path / "o.svg"],
                 ["blend", many, OK, "-o", tmp_path / "b.svg"]):
        line = one_error(run(argv), 1, "subpaths")
        assert line == (f"Error: {many}: the drawing has more than the limit of {MAX_SUBPATHS} subpaths "
                        f"(closed outlines); --select a part of it or simplify it")
        if argv[0] == "turning":
            assert built == []  # refused from the parsed path data, before any outline is built
    assert list(tmp_path.iterdir()) == [many]


#: A small subpath limit for the tests below (the real one is tested above).
SMALL_SUBPATHS = 20


def test_the_subpath_limit_counts_what_is_selected(tmp_path, monkeypatch):
    from io_svg import outline

    monkeypatch.setattr(outline, "MAX_SUBPATHS", SMALL_SUBPATHS)
    MAX_SUBPATHS = SMALL_SUBPATHS
    # over the limit together, but --select picks one square
    both = _squares(tmp_path / "both.svg", MAX_SUBPATHS, '<rect id="one" width="5" height="5" x="200"/>')
    one_error(run(["turning", both]), 1, f"more than the limit of {MAX_SUBPATHS} subpaths")
    result = run(["turning", both, "--select", "one"])
    assert result.exit_code == 0 and result.stdout == f"{both}: turning number 1, clockwise, regular\n"
    result = run(["turning", both, "--select", "many", "--json"])
    assert result.exit_code == 0
    import json

    data = json.loads(result.stdout)
    assert len((data[0] if isinstance(data, list) else data)["subpaths"]) == MAX_SUBPATHS


def test_compare_and_blend_count_each_subpath_per_method_and_input(tmp_path, monkeypatch):
    from io_svg import outline

    monkeypatch.setattr(outline, "MAX_SUBPATHS", SMALL_SUBPATHS)
    MAX_SUBPATHS = SMALL_SUBPATHS
    k = MAX_SUBPATHS // 5 + 1  # five methods
    sq = _squares(tmp_path / "sq.svg", k)
    one_error(run(["compare", sq, sq, "--frames", "3"]), 1,
              rf"^Error: {re.escape(str(sq))}: compare runs 5 methods on {k} subpath pairs: {5 * k} subpath "
              rf"morphs, above the limit of {MAX_SUBPATHS}; --select a part of the drawing$")
    # two methods of the same pairs are within it
    result = run(["compare", sq, sq, "--frames", "3", "--methods", "linear,regmorph", "--json"])
    assert result.exit_code == 0, result.output
    k = MAX_SUBPATHS // 4 + 1
    sq = _squares(tmp_path / "sq4.svg", k)
    one_error(run(["blend", sq, sq, sq, sq, "-o", tmp_path / "b.svg"]), 1,
              rf"blend has {4 * k} subpaths in its 4 inputs: {4 * k} subpath morphs, above the limit of "
              rf"{MAX_SUBPATHS}")
    assert not (tmp_path / "b.svg").exists()


def test_compare_counts_the_frames_of_every_method_against_the_memory_limit():
    from morphcore.tolerances import MAX_FRAME_VERTICES

    one_error(run(["compare", STAR, PENTAGON, "--frames", "2000", "--samples", "300"]), 1,
              rf"10000 frames of \d+ vertices is \d+ vertices, above the limit of {MAX_FRAME_VERTICES} "
              r"\(5 methods x 2000 frames\); use fewer --frames or --samples$")


def test_a_plain_job_above_the_memory_limit_is_streamed_not_refused(tmp_path, monkeypatch):
    """Between the in-memory limit and the block size a plain morph streams (the job limit still holds)."""
    import morphcore.tolerances as tolerances
    import morphcore.frames as frames_module

    from regmorph_cli import morph as morph_module

    monkeypatch.setattr(tolerances, "MAX_FRAME_VERTICES", 2000)
    calls = []
    real = frames_module.iter_morph
    monkeypatch.setattr(frames_module, "iter_morph", lambda *a, **k: calls.append(1) or real(*a, **k))
    out = tmp_path / "o.svg"
    result = run(["morph", STAR, PENTAGON, "--frames", "60", "-o", out, "-q"])  # 60 x 93 > 2000
    assert result.exit_code == 0 and calls and out.exists()
    monkeypatch.setattr(morph_module, "MAX_JOB_VERTICES", 2000)
    one_error(run(["morph", STAR, PENTAGON, "--frames", "60", "-o", out, "-q"]), 1,
              r"above the limit of 2000 for one job; use fewer --frames or --samples$")


# ----------------------------------------------------------------------------- items 1, 3, 6 from the command line


def _polygon(path: Path, n: int, tau: int, wobble: int = 0) -> Path:
    """A regular n-vertex polygon going ``tau`` times round (``wobble``: lobes on its radius)."""
    import math

    pts = []
    for k in range(n):
        a = 2 * math.pi * k / n
        r = 100 + (10 * math.cos(wobble * a) if wobble else 0)
        pts.append((r * math.cos(tau * a), r * math.sin(tau * a)))
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M'
                    + " L".join(f"{x:.9g} {y:.9g}" for x, y in pts) + 'Z"/></svg>')
    return path


@pytest.mark.heavy
@pytest.mark.parametrize("argv, code, last", [
    (["check", "{loops}", "{circle}", "-q"], 1, None),
    (["check", "{loops}", "{circle}", "--allow-flips", "-q"], 0, None),
    (["morph", "{loops}", "{circle}", "--allow-flips", "--frames", "5", "-q", "-o", "{out}"], 0, None),
])
def test_a_turning_number_200_polygon_against_a_circle_is_bounded(tmp_path, argv, code, last):
    """Item 1: 10 000 vertices of turning number 200 against a circle (24 GB before)."""
    loops = _polygon(tmp_path / "loops.svg", 10_000, 200)
    circle = _polygon(tmp_path / "circle.svg", 10_000, 1)
    out = tmp_path / "out.svg"
    proc = run_limited([a.format(loops=loops, circle=circle, out=out) for a in argv], timeout=120)
    assert proc.returncode == code, proc.stderr.decode()[-2000:]
    assert b"Traceback" not in proc.stderr
    lines = proc.stdout.decode().splitlines()
    if argv[0] == "morph":
        assert out.exists()
    elif code == 1:
        assert lines[0].startswith("not feasible: turning numbers 200 and 1 differ, so every morph must pass "
                                   "through 199 cusps")
    else:
        assert lines[-1] == "morph would succeed"
        assert sum(line.startswith("  flip at vertex ") for line in lines) == 199


@pytest.mark.heavy
def test_three_thousand_tiny_squares_are_refused_at_once(tmp_path):
    """Item 3: 3 000 subpaths (two minutes of pairing before) are over the subpath limit: one line."""
    from io_svg.outline import MAX_SUBPATHS

    sq = _squares(tmp_path / "sq.svg", 3000)
    proc = run_limited(["morph", sq, sq, "-q", "-o", tmp_path / "out.svg"], timeout=60)
    assert proc.returncode == 1 and error_lines(proc) == [
        f"Error: {sq}: the drawing has more than the limit of {MAX_SUBPATHS} subpaths (closed outlines); "
        f"--select a part of it or simplify it"]
    assert not (tmp_path / "out.svg").exists()


@pytest.mark.heavy
def test_compare_on_a_10000_vertex_pair_is_bounded(tmp_path):
    """Item 6: compare on 10 000 vertices (129 s before): its default 60 frames x 5 methods are over the
    in-memory limit (one line), 20 frames are compared under the memory ulimit."""
    from morphcore.tolerances import MAX_FRAME_VERTICES

    a = _polygon(tmp_path / "a.svg", 10_000, 1, wobble=7)
    b = _polygon(tmp_path / "b.svg", 10_000, 1)
    proc = run_limited(["compare", a, b, "--samples", "10000", "-q"], timeout=120)
    assert proc.returncode == 1
    assert re.fullmatch(rf"Error: {re.escape(str(a))}: 300 frames of \d+ vertices is \d+ vertices, above the "
                        rf"limit of {MAX_FRAME_VERTICES} \(5 methods x 60 frames\); use fewer --frames or "
                        r"--samples", error_lines(proc)[-1]), error_lines(proc)
    proc = run_limited(["compare", a, b, "--samples", "10000", "--frames", "20", "-q"], timeout=120)
    assert proc.returncode == 0, proc.stderr.decode()[-2000:]
    rows = proc.stdout.decode().splitlines()[1:]
    assert [r.split()[0] for r in rows] == ["regmorph", "regmorph-avoid", "angle-length", "angle-length-uniform",
                                            "linear"]
    assert rows[0].split()[1:4] == ["0", "/", "20"]  # regmorph: no irregular frame


# ----------------------------------------------------------------------------- item 15: a signal while starting


@pytest.mark.parametrize("sig, code", [("SIGINT", 130), ("SIGTERM", 143)])
def test_a_signal_while_the_commands_load_gives_the_same_line_not_a_traceback(sig, code):
    """The console script handles signals from its first line: one arriving while click, numpy and
    the commands are imported stops the run as every interrupted command does."""
    script = (f"import os, signal, sys; sys.argv = ['regmorph', 'turning', {OK!r}]; "
              "from regmorph_cli import entry; real = entry._import_main; "
              f"entry._import_main = lambda: (os.kill(os.getpid(), signal.{sig}), real())[1]; entry.run()")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, env=env(), timeout=60)
    assert proc.returncode == code
    assert proc.stderr.decode() == f"Error: interrupted ({sig}); existing outputs were left as they were\n"
    assert proc.stdout == b""


def test_the_console_script_is_the_signal_safe_entry():
    import tomllib

    from regmorph_cli import entry

    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"regmorph": "regmorph_cli.entry:run"} and callable(entry.run)
    proc = subprocess.run([sys.executable, "-c", "from regmorph_cli.entry import run; run()", "turning", OK],
                          capture_output=True, env=env(), timeout=60)
    assert proc.returncode == 0 and proc.stdout.decode() == f"{OK}: turning number 1, clockwise, regular\n"
