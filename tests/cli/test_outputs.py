"""What `regmorph morph` writes: animation options, raster output, filmstrips, reports.

Driven through click's CliRunner: exit codes, the exact error lines, files on disk.
Determinism: two runs of one command give byte-identical files (reports compared
without ``timings_s``, the only field with wall-clock times; see docs/report.md).
"""

from __future__ import annotations

import io
import json
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"
STAR = str(SAMPLES / "bootstrap-star-fill.svg")
PENTAGON = str(SAMPLES / "bootstrap-pentagon-fill.svg")
O_SANS, O_SERIF = str(SAMPLES / "dejavusans-O.svg"), str(SAMPLES / "dejavuserif-O.svg")
SVG = "{http://www.w3.org/2000/svg}"
RASTER_LINE = "Error: {}: raster output needs the raster extra: pip install 'regmorph[raster]'"

try:
    import cairosvg  # noqa: F401
    from PIL import Image

    HAVE_RASTER = True
except (ImportError, OSError):
    HAVE_RASTER = False
needs_raster = pytest.mark.skipif(not HAVE_RASTER, reason="needs the raster extra (cairosvg, Pillow)")


def run(args, **kw):
    return CliRunner().invoke(main, args, catch_exceptions=False, **kw)


def morph(tmp_path, out, *options, pair=(STAR, PENTAGON)):
    result = run(["morph", *pair, "-o", str(tmp_path / out) if out != "-" else "-", "-q",
                  "--samples", "80", *options])
    assert result.exit_code == 0, result.output + result.stderr
    return result


def animate(svg_text: str):
    root = ET.fromstring(svg_text)
    return root.find(f".//{SVG}path/{SVG}animate[@attributeName='d']")


def read_report(path) -> dict:
    return json.loads(Path(path).read_text())


# ----------------------------------------------------------------------------- docs/report.md


def documented_fields() -> dict[str, bool]:
    """``{path: optional}`` from the table in docs/report.md."""
    fields = {}
    for line in (ROOT / "docs" / "report.md").read_text().splitlines():
        m = re.match(r"\|\s*`([^`]+)`\s*\|([^|]*)\|(.*)\|\s*$", line)
        if m:
            fields[m.group(1)] = "*optional*" in m.group(3)
    return fields


def report_fields(value, prefix: str = "") -> set[str]:
    """Every field path of a JSON value, ``a.b`` for keys and ``a[]`` for list elements."""
    out = set()
    if isinstance(value, dict):
        for key, v in value.items():
            path = f"{prefix}.{key}" if prefix else key
            out.add(path)
            out |= report_fields(v, path)
    elif isinstance(value, list):
        for v in value:
            if isinstance(v, (dict, list)):
                out |= report_fields(v, prefix + "[]")
    return out


def test_report_md_lists_fields():
    fields = documented_fields()
    assert len(fields) > 50
    assert "pairs[].certificates[].min_edge_ratio" in fields
    assert fields["timings_s.filmstrip"] is True and fields["timings_s.total"] is False


@pytest.mark.parametrize("pair,options", [
    ((STAR, PENTAGON), ["--filmstrip", "fs.svg"]),
    ((O_SANS, O_SERIF), ["--frames", "5"]),  # compound: two pairs
])
def test_a_real_report_has_exactly_the_documented_fields(tmp_path, pair, options):
    options = [str(tmp_path / o) if o.endswith(".svg") else o for o in options]
    morph(tmp_path, "a.svg", "--report", str(tmp_path / "r.json"), *options, pair=pair)
    report = read_report(tmp_path / "r.json")
    found = report_fields(report)
    documented = documented_fields()
    # Parents of documented fields (e.g. "inputs", "pairs") are implied.
    implied = {p[:m.start()] for p in documented for m in re.finditer(r"\.|\[\]", p)}
    undocumented = {f for f in found if f not in documented and f not in implied}
    assert not undocumented, f"fields missing from docs/report.md: {sorted(undocumented)}"
    missing = {f for f, optional in documented.items() if not optional and f not in found}
    assert not missing, f"documented fields missing from the report: {sorted(missing)}"


def test_report_gives_the_vertices_adaptive_sampling_chose(tmp_path):
    """Default sampling: no sample count in the report, but every subpath's real vertex counts."""
    from io_svg.inputs import prepare_inputs
    from io_svg.sample import DEFAULT_TOLERANCE

    result = run(["morph", O_SANS, O_SERIF, "-o", str(tmp_path / "o.svg"), "-q", "--frames", "3",
                  "--report", str(tmp_path / "r.json")])
    assert result.exit_code == 0, result.output + result.stderr
    sampling = read_report(tmp_path / "r.json")["sampling"]
    assert sampling["mode"] == "adaptive" and sampling["samples"] is None
    assert sampling["tolerance"] == DEFAULT_TOLERANCE
    pairs = prepare_inputs(O_SANS, O_SERIF).pairs  # the same sampling, directly
    assert sampling["subpaths"] == [{"layer": p.layer, "source_subpath": p.source_index,
                                     "target_subpath": p.target_index, "source_vertices": len(p.P0),
                                     "target_vertices": len(p.P1)} for p in pairs]
    counts = [e["source_vertices"] for e in sampling["subpaths"]]
    assert len(counts) == 2 and 400 not in counts and counts[0] != counts[1]


def test_report_values(tmp_path):
    morph(tmp_path, "a.svg", "--frames", "7", "--report", str(tmp_path / "r.json"))
    r = read_report(tmp_path / "r.json")
    assert r["frames"] == 7 and r["times"] == pytest.approx(np.linspace(0, 1, 7).tolist())
    assert r["sampling"]["samples"] == 80 and r["sampling"]["mode"] == "fixed"
    assert r["sampling"]["vertices"] == [p["vertices"] for p in r["pairs"]]
    assert r["inputs"]["source"]["sha256"] == __import__("hashlib").sha256(
        Path(STAR).read_bytes()).hexdigest()
    (p,) = r["pairs"]
    assert len(p["certificates"]) == 7 and p["all_regular"] and r["all_regular"]
    assert p["iterations"][0] == 0 and p["iterations_total"] == sum(p["iterations"])
    assert r["turning_numbers"] == {"source": [1], "target": [1]}
    assert 0 <= p["start_shift"] < 1
    assert set(r["timings_s"]) == {"read_and_sample", "morph", "write", "total"}


def test_report_to_stdout_is_the_only_stdout(tmp_path):
    result = morph(tmp_path, "a.svg", "--report", "-")
    assert json.loads(result.stdout)["output"] == str(tmp_path / "a.svg")


# ----------------------------------------------------------------------------- determinism


@pytest.mark.parametrize("output,options", [
    ("a.svg", ["--easing", "ease-in-out", "--loop", "pingpong"]),
    ("f_%03d.svg", ["--frames", "6", "--easing", "ease-in-out"]),
    pytest.param("f_%03d.png", ["--frames", "4", "--width", "64"], marks=needs_raster),
    pytest.param("a.gif", ["--frames", "6", "--width", "64", "--loop", "pingpong"], marks=needs_raster),
    pytest.param("a.svg", ["--filmstrip", "fs.png"], marks=needs_raster),
])
def test_two_runs_give_identical_files(tmp_path, monkeypatch, output, options):
    """The same command, run twice in one folder, writes the same bytes."""
    monkeypatch.chdir(tmp_path)
    opts = list(options)
    if "--filmstrip" not in opts:
        opts += ["--filmstrip", "fs.svg"]
    args = ["morph", STAR, PENTAGON, "-o", output, "-q", "--samples", "80", "--report", "r.json", *opts]
    snapshots = []
    for _ in range(2):
        assert run(args).exit_code == 0
        snapshots.append({p.name: p.read_bytes() for p in tmp_path.iterdir()})
        for p in tmp_path.iterdir():
            p.unlink()
    a, b = snapshots
    assert sorted(a) == sorted(b) and len(a) >= 3
    for name in a:
        if name == "r.json":
            ra, rb = json.loads(a[name]), json.loads(b[name])
            ra.pop("timings_s"), rb.pop("timings_s")  # wall-clock times: the one exception
            assert ra == rb
        else:
            assert a[name] == b[name], name


# ----------------------------------------------------------------------------- animation options


@pytest.mark.parametrize("options,frames,duration", [
    ([], 60, 2.0),
    (["--fps", "10"], 21, 2.0),
    (["--fps", "10", "--duration", "1"], 11, 1.0),
    (["--fps", "10", "--frames", "5"], 5, 0.4),
    (["--frames", "5", "--duration", "3"], 5, 3.0),
])
def test_frames_duration_and_fps(tmp_path, options, frames, duration):
    morph(tmp_path, "a.svg", "--report", str(tmp_path / "r.json"), *options)
    r = read_report(tmp_path / "r.json")
    assert r["frames"] == frames
    assert r["animation"]["duration_s"] == pytest.approx(duration)
    assert r["animation"]["fps"] == pytest.approx((frames - 1) / duration)
    anim = animate((tmp_path / "a.svg").read_text())
    assert len(anim.get("values").split(";")) == frames
    assert anim.get("dur") == f"{duration:g}s"


def test_all_three_of_frames_duration_fps_is_a_usage_error(tmp_path):
    result = run(["morph", STAR, PENTAGON, "-o", str(tmp_path / "a.svg"), "--fps", "10",
                  "--frames", "5", "--duration", "1"])
    assert result.exit_code == 2
    assert "give at most two of --frames, --duration and --fps" in result.stderr
    assert not (tmp_path / "a.svg").exists()


@pytest.mark.parametrize("loop,repeat,values,dur", [
    ("repeat", "indefinite", 5, "2s"),
    ("once", "1", 5, "2s"),
    ("pingpong", "indefinite", 9, "4s"),
])
def test_loop_modes(tmp_path, loop, repeat, values, dur):
    morph(tmp_path, "a.svg", "--frames", "5", "--loop", loop)
    anim = animate((tmp_path / "a.svg").read_text())
    assert anim.get("repeatCount") == repeat and anim.get("fill") == "freeze"
    vals = anim.get("values").split(";")
    assert len(vals) == values and anim.get("dur") == dur
    assert vals == vals[::-1] if loop == "pingpong" else vals[0] != vals[-1]
    # Linear and evenly spaced: no keyTimes, SMIL spaces the values evenly itself.
    assert anim.get("keyTimes") is None and anim.get("calcMode") is None


def test_ease_in_out_uses_key_splines_with_uniform_frames(tmp_path):
    morph(tmp_path, "a.svg", "--frames", "9", "--easing", "ease-in-out",
          "--report", str(tmp_path / "r.json"))
    anim = animate((tmp_path / "a.svg").read_text())
    assert anim.get("calcMode") == "spline"
    splines = anim.get("keySplines").split(";")
    assert len(splines) == 8
    assert all(0 <= float(v) <= 1 for s in splines for v in s.split())
    kt = [float(v) for v in anim.get("keyTimes").split(";")]
    assert kt[1] > 1 / 8 and kt[4] == pytest.approx(0.5, abs=1e-6)  # slow start, symmetric
    assert read_report(tmp_path / "r.json")["times"] == pytest.approx(np.linspace(0, 1, 9).tolist())


def test_ease_in_out_frame_sequences_use_eased_times(tmp_path):
    morph(tmp_path, "f_%02d.svg", "--frames", "9", "--easing", "ease-in-out",
          "--report", str(tmp_path / "r.json"))
    times = np.array(read_report(tmp_path / "r.json")["times"])
    assert times[0] == 0 and times[-1] == 1 and np.all(np.diff(times) > 0)
    assert times[1] < 1 / 8 / 2 and times[4] == pytest.approx(0.5, abs=1e-9)
    assert len(list(tmp_path.glob("f_*.svg"))) == 9


def test_pingpong_frame_sequence_adds_the_return_trip(tmp_path):
    morph(tmp_path, "f_%02d.svg", "--frames", "4", "--loop", "pingpong")
    names = sorted(p.name for p in tmp_path.glob("f_*.svg"))
    assert names == [f"f_{i:02d}.svg" for i in range(6)]
    assert (tmp_path / "f_01.svg").read_bytes() == (tmp_path / "f_05.svg").read_bytes()
    assert (tmp_path / "f_02.svg").read_bytes() == (tmp_path / "f_04.svg").read_bytes()


def test_precision_sets_the_decimals(tmp_path):
    morph(tmp_path, "lo.svg", "--frames", "3", "--precision", "3")
    morph(tmp_path, "hi.svg", "--frames", "3", "--precision", "8")
    d_lo = animate((tmp_path / "lo.svg").read_text()).get("values").split(";")[1]
    d_hi = animate((tmp_path / "hi.svg").read_text()).get("values").split(";")[1]
    # The star is 16 units wide: 3 significant digits -> 1 decimal, 8 -> 6 decimals; a
    # polygon whose neighbours would round together gets more (the sampler's fine steps
    # beside the star's corners at 1 decimal: issue 13), never as many as 8 digits give.
    assert re.search(r"\d+\.(\d+)", d_lo).group(1).__len__() in range(1, 6)
    assert re.search(r"\d+\.(\d+)", d_hi).group(1).__len__() == 6


# ----------------------------------------------------------------------------- filmstrip


def test_filmstrip_svg(tmp_path):
    morph(tmp_path, "a.svg", "--filmstrip", str(tmp_path / "fs.svg"), "--filmstrip-frames", "5")
    text = (tmp_path / "fs.svg").read_text()
    assert [m for m in re.findall(r">(t = [0-9.]+)<", text)] == \
        ["t = 0", "t = 0.25", "t = 0.5", "t = 0.75", "t = 1"]
    ET.fromstring(text)


def test_filmstrip_reuses_frames_when_times_match(tmp_path, monkeypatch):
    import regmorph_cli.morph as cm

    calls = []
    real = cm.run_pairs

    def spy(inputs, times, **kw):
        calls.append(len(times))
        return real(inputs, times, **kw)

    monkeypatch.setattr(cm, "run_pairs", spy)
    morph(tmp_path, "a.svg", "--frames", "9", "--filmstrip", str(tmp_path / "fs.svg"),
          "--filmstrip-frames", "5")
    assert calls == [9]
    morph(tmp_path, "b.svg", "--frames", "8", "--filmstrip", str(tmp_path / "fs2.svg"),
          "--filmstrip-frames", "5")
    assert calls == [9, 8, 5]


@pytest.mark.parametrize("name,line", [
    ("fs.jpg", "Error: {}: the filmstrip should be an .svg or .png file"),
])
def test_filmstrip_bad_name(tmp_path, name, line):
    path = str(tmp_path / name)
    result = run(["morph", STAR, PENTAGON, "-o", str(tmp_path / "a.svg"), "--filmstrip", path])
    assert result.exit_code == 2  # a usage mistake (issue 17 item 15)
    assert result.stderr.strip() == line.format(path)
    assert not (tmp_path / "a.svg").exists()


# ----------------------------------------------------------------------------- raster output


@needs_raster
def test_gif_output(tmp_path):
    morph(tmp_path, "a.gif", "--frames", "7", "--fps", "30", "--width", "100")
    with Image.open(tmp_path / "a.gif") as im:
        assert im.size == (100, 100) and im.n_frames == 7  # the source's 16 x 16 box
        assert im.info["loop"] == 0
        delays = []
        for k in range(im.n_frames):
            im.seek(k)
            delays.append(im.info["duration"])
    assert sum(delays) == pytest.approx(7 * 1000 / 30, abs=10)


@needs_raster
def test_gif_once_has_no_loop_extension_and_pingpong_plays_back(tmp_path):
    morph(tmp_path, "once.gif", "--frames", "5", "--width", "40", "--loop", "once")
    morph(tmp_path, "pp.gif", "--frames", "5", "--width", "40", "--loop", "pingpong")
    with Image.open(tmp_path / "once.gif") as im:
        assert "loop" not in im.info and im.n_frames == 5
    with Image.open(tmp_path / "pp.gif") as im:
        assert im.n_frames == 8


@needs_raster
def test_png_frames(tmp_path):
    morph(tmp_path, "f_%02d.png", "--frames", "3", "--width", "50")
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["f_00.png", "f_01.png", "f_02.png"]
    with Image.open(tmp_path / "f_01.png") as im:
        assert im.size == (50, 50)
        grey = np.asarray(im.convert("L"))
    assert 0.3 < (grey < 128).mean() < 0.9  # a filled shape on white


@pytest.mark.parametrize("output", ["a.gif", "f_%03d.png"])
def test_raster_without_the_extra_says_which_extra(tmp_path, monkeypatch, output):
    monkeypatch.setitem(sys.modules, "cairosvg", None)  # import cairosvg -> ImportError
    path = str(tmp_path / output)
    result = run(["morph", STAR, PENTAGON, "-o", path])
    assert result.exit_code == 2  # a usage mistake (issue 17 item 15)
    assert result.stderr.strip() == RASTER_LINE.format(path)
    assert list(tmp_path.iterdir()) == []


def test_filmstrip_png_without_the_extra(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "PIL", None)
    path = str(tmp_path / "fs.png")
    result = run(["morph", STAR, PENTAGON, "-o", str(tmp_path / "a.svg"), "--filmstrip", path])
    assert result.exit_code == 2  # a usage mistake (issue 17 item 15)
    assert result.stderr.strip() == RASTER_LINE.format(path)


@pytest.mark.parametrize("output,message", [
    ("a.mp4", "the output should be an .svg or .gif file, a frame pattern such as "
              "'frames/f_%04d.svg' or 'frames/f_%04d.png', or -"),
    ("f_%04d.jpg", "a frame pattern should end in .svg or .png, such as 'frames/f_%04d.svg'"),
])
def test_unknown_output_kinds(tmp_path, output, message):
    path = str(tmp_path / output)
    result = run(["morph", STAR, PENTAGON, "-o", path])
    assert result.exit_code == 2  # a usage mistake (issue 17 item 15)
    assert result.stderr.strip() == f"Error: {path}: {message}"


# ----------------------------------------------------------------------------- progress


class FakeTTY(io.StringIO):
    def __init__(self, tty=True):
        super().__init__()
        self.tty = tty

    def isatty(self):
        return self.tty


class FakeClock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


@pytest.mark.parametrize("enabled,tty,shown", [(True, True, True), (False, True, False),
                                               (True, False, False)])
def test_progress_bar_only_on_a_terminal_and_not_quiet(enabled, tty, shown):
    from regmorph_cli.progress import Progress

    stream, clock = FakeTTY(tty), FakeClock()
    bar = Progress(enabled=enabled, stream=stream, clock=clock)
    with bar.stage("morph", 10):
        for _ in range(10):
            clock.now += 0.3
            bar.advance()
    text = stream.getvalue()
    assert ("[" in text and "100%" in text) is shown
    if shown:
        assert text.endswith("\r")  # the line is cleared at the end


def test_progress_bar_waits_a_second():
    from regmorph_cli.progress import Progress

    stream, clock = FakeTTY(), FakeClock()
    bar = Progress(stream=stream, clock=clock)
    with bar.stage("morph", 4):
        for _ in range(4):
            clock.now += 0.2
            bar.advance()
    assert stream.getvalue() == ""


def test_cli_prints_no_progress_when_stderr_is_not_a_terminal(tmp_path):
    result = morph(tmp_path, "a.svg", "--frames", "5")
    assert result.stderr == ""


def test_chunked_morph_equals_one_batch(monkeypatch):
    import regmorph_cli.progress as progress
    from morphcore import morph as morph_pair
    from io_svg.inputs import prepare_inputs

    pair = prepare_inputs(STAR, PENTAGON, samples=60).pairs[0]
    times = np.linspace(0, 1, 11)
    whole = morph_pair(pair.P0, pair.P1, times)
    monkeypatch.setattr(progress, "NEWTON_CHUNK_VALUES", 3 * len(pair.P0))
    assert len(progress.morph_chunks(len(pair.P0), times, "newton")) == 4
    parts = progress.run_chunked(lambda ts: morph_pair(pair.P0, pair.P1, ts), times,
                                 n=len(pair.P0), solver="newton")
    np.testing.assert_allclose(parts.frames, whole.frames, rtol=0, atol=1e-9)
    assert parts.times.tolist() == times.tolist()
    assert parts.certificates.regular.tolist() == [True] * 11
    assert len(parts.iterations) == 11
