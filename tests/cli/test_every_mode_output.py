"""One output path for every mode: networks and B-splines take every output option.

``--easing``, ``--loop``, GIF, PNG frames and filmstrips behave with
``--diagonal`` and ``--bspline`` exactly as with the plain morph; options that
have no meaning there (``--method``, ``--allow-flips``, ``--crossings avoid``,
``--unpaired``, a foreign ``--correspondence``, ``--samples`` for B-splines)
are usage errors from the option parser, and the others work.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
SVG = "{http://www.w3.org/2000/svg}"
MODES = {
    "plain": [SAMPLES / "snake-a.svg", SAMPLES / "snake-b.svg", "--correspondence", "anchors"],
    "diagonal": [SAMPLES / "snake-a.svg", SAMPLES / "snake-b.svg", "--diagonal", "belly:back",
                 "--show-diagonals"],
    "bspline": [SAMPLES / "bspline-plus.svg", SAMPLES / "bspline-trefoil.svg", "--bspline", "3"],
}
FRAMES = 9


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def morph(tmp_path, mode, *args):
    r = run("morph", *MODES[mode], "--frames", FRAMES, "-q", *args)
    assert r.exit_code == 0, r.output
    return r


def d_animations(path: Path) -> list:
    root = ET.fromstring(path.read_text())
    return [a for a in root.iter(f"{SVG}animate") if a.get("attributeName") == "d"]


@pytest.mark.parametrize("mode", sorted(MODES))
def test_easing_eases_the_svg_clock(tmp_path, mode):
    plain, eased = tmp_path / "linear.svg", tmp_path / "eased.svg"
    morph(tmp_path, mode, "-o", plain)
    morph(tmp_path, mode, "-o", eased, "--easing", "ease-in-out")
    for a in d_animations(plain):
        assert a.get("calcMode") is None
    anims = d_animations(eased)
    assert anims and all(a.get("calcMode") == "spline" for a in anims)
    assert all(len(a.get("keySplines").split(";")) == FRAMES - 1 for a in anims)
    # The frames are the same morph times; only the clock is eased.
    assert [a.get("values") for a in anims] == [a.get("values") for a in d_animations(plain)]


@pytest.mark.parametrize("mode", sorted(MODES))
def test_easing_moves_the_frames_of_a_sequence(tmp_path, mode):
    morph(tmp_path, mode, "-o", tmp_path / "lin_%02d.svg")
    morph(tmp_path, mode, "-o", tmp_path / "ease_%02d.svg", "--easing", "ease-in-out")
    read = lambda name: (tmp_path / name).read_text()  # noqa: E731
    assert read("lin_00.svg") == read("ease_00.svg") and read("lin_08.svg") == read("ease_08.svg")
    assert read("lin_04.svg") == read("ease_04.svg")  # t = 1/2 is its own eased time
    assert read("lin_01.svg") != read("ease_01.svg")


@pytest.mark.parametrize("mode", sorted(MODES))
@pytest.mark.parametrize("loop, repeat, count, dur", [("once", "1", FRAMES, "2s"),
                                                      ("repeat", "indefinite", FRAMES, "2s"),
                                                      ("pingpong", "indefinite", 2 * FRAMES - 1, "4s")])
def test_loop(tmp_path, mode, loop, repeat, count, dur):
    out = tmp_path / "o.svg"
    morph(tmp_path, mode, "-o", out, "--loop", loop)
    for a in d_animations(out):
        assert a.get("repeatCount") == repeat and a.get("dur") == dur
        values = a.get("values").split(";")
        assert len(values) == count
        if loop == "pingpong":
            assert values[:FRAMES] == values[FRAMES - 1:][::-1]


@pytest.mark.parametrize("mode", sorted(MODES))
def test_pingpong_frame_sequence_adds_the_way_back(tmp_path, mode):
    morph(tmp_path, mode, "-o", tmp_path / "f_%02d.svg", "--loop", "pingpong")
    names = sorted(p.name for p in tmp_path.glob("f_*.svg"))
    assert names == [f"f_{k:02d}.svg" for k in range(2 * FRAMES - 2)]
    assert (tmp_path / "f_07.svg").read_text() == (tmp_path / "f_09.svg").read_text()


@pytest.mark.parametrize("mode", sorted(MODES))
def test_gif_and_png_frames(tmp_path, mode):
    pytest.importorskip("cairosvg")
    from PIL import Image

    morph(tmp_path, mode, "-o", tmp_path / "o.gif", "--width", "64")
    with Image.open(tmp_path / "o.gif") as im:
        assert im.n_frames == FRAMES and im.size[0] == 64
    morph(tmp_path, mode, "-o", tmp_path / "p_%02d.png", "--width", "48")
    pngs = sorted(tmp_path.glob("p_*.png"))
    assert len(pngs) == FRAMES
    with Image.open(pngs[0]) as im:
        assert im.size[0] == 48


@pytest.mark.parametrize("mode", sorted(MODES))
@pytest.mark.parametrize("columns, times", [(3, ["0", "0.5", "1"]), (4, ["0", "0.333", "0.667", "1"])])
def test_filmstrip(tmp_path, mode, columns, times):
    """K columns at t = 0, 1/(K-1), ..., 1 (4 columns are not among 9 frames: recomputed)."""
    strip = tmp_path / "strip.svg"
    morph(tmp_path, mode, "-o", tmp_path / "o.svg", "--filmstrip", strip, "--filmstrip-frames", columns)
    text = strip.read_text()
    ET.fromstring(text)
    labels = [t.text for t in ET.fromstring(text).iter(f"{SVG}text")]
    assert [lab for lab in labels if lab and lab.startswith("t = ")] == [f"t = {t}" for t in times]


@pytest.mark.parametrize("mode", ["diagonal", "bspline"])
def test_filmstrip_png(tmp_path, mode):
    pytest.importorskip("cairosvg")
    from PIL import Image

    morph(tmp_path, mode, "-o", tmp_path / "o.svg", "--filmstrip", tmp_path / "strip.png")
    with Image.open(tmp_path / "strip.png") as im:
        assert im.size[0] > im.size[1] > 0


@pytest.mark.parametrize("mode", ["diagonal", "bspline"])
@pytest.mark.parametrize("option, line", [
    (["--method", "linear"], "--method linear cannot be combined with {mode}"),
    (["--allow-flips"], "--allow-flips cannot be combined with {mode}"),
])
def test_options_without_meaning_are_usage_errors(tmp_path, mode, option, line):
    out = tmp_path / "o.svg"
    r = run("morph", *MODES[mode], "-o", out, *option)
    assert r.exit_code == 2, r.output
    flag = "--diagonal" if mode == "diagonal" else "--bspline"
    assert line.format(mode=flag) in r.stderr.strip().splitlines()[-1]
    assert not out.exists()


# Every other option of morph in the section-8 modes: it works there, or the option parser refuses
# it (exit 2, one line naming both options) before any file is read; never a note.
NETWORK = "the crossing-free mode chooses its own diagonals; a network morph keeps the ones it is given"
REFUSED = [
    ("diagonal", ["--correspondence", "arclength"], "--correspondence arclength cannot be combined with "
     "--diagonal: diagonals join anchors, so a network uses the anchors correspondence"),
    ("diagonal", ["--correspondence", "nodes"], "--correspondence nodes cannot be combined with "
     "--diagonal: diagonals join anchors, so a network uses the anchors correspondence"),
    ("diagonal", ["--unpaired", "shrink"], "--unpaired shrink cannot be combined with --diagonal: "
     "a network morphs one closed subpath into one"),
    ("diagonal", ["--unpaired", "refuse"], "--unpaired refuse cannot be combined with --diagonal: "
     "a network morphs one closed subpath into one"),
    ("diagonal", ["--crossings", "avoid"], f"--crossings avoid cannot be combined with --diagonal: {NETWORK}"),
    ("diagonal", ["--bspline", "3"], "--bspline cannot be combined with --diagonal: diagonals cut a polygon "
     "into a network, and --bspline morphs control polygons"),
    ("bspline", ["--samples", "40"], "--samples cannot be combined with --bspline: the paths' nodes are the "
     "control points; nothing is sampled"),
    ("bspline", ["--correspondence", "arclength"], "--correspondence arclength cannot be combined with "
     "--bspline: the control polygons correspond node by node"),
    ("bspline", ["--correspondence", "anchors"], "--correspondence anchors cannot be combined with "
     "--bspline: the control polygons correspond node by node"),
    ("bspline", ["--unpaired", "shrink"], "--unpaired shrink cannot be combined with --bspline: B-spline "
     "parts pair one to one, a part without partner is refused"),
    ("bspline", ["--crossings", "avoid"], "--crossings avoid cannot be combined with --bspline: the "
     "crossing-free mode searches polygon morphs; a B-spline morph is the paper's as it is"),
    ("bspline", ["--show-diagonals"], "--bspline cannot be combined with --show-diagonals: diagonals cut a "
     "polygon into a network, and --bspline morphs control polygons"),
]


@pytest.mark.parametrize("mode, option, line", REFUSED, ids=[f"{m}{' '.join(o)}" for m, o, _ in REFUSED])
def test_options_a_mode_cannot_honour_are_refused_by_the_parser(tmp_path, mode, option, line):
    out = tmp_path / "o.svg"
    r = run("morph", *MODES[mode], "-o", out, *option)
    assert r.exit_code == 2, r.output
    assert r.stderr.strip().splitlines()[-1] == f"Error: {line}"
    assert "Note:" not in r.stderr and not out.exists()
    # The parser refuses before any file is read: a missing input does not change the answer.
    missing = [tmp_path / "missing.svg" if str(a).endswith(".svg") else a for a in MODES[mode]]
    r = run("morph", *missing, "-o", out, *option)
    assert r.exit_code == 2 and r.stderr.strip().splitlines()[-1] == f"Error: {line}"


def with_data_diagonals(tmp_path: Path) -> list[Path]:
    out = []
    for name in ("snake-a.svg", "snake-b.svg"):
        p = tmp_path / name
        p.write_text((SAMPLES / name).read_text().replace('id="snake"', 'id="snake" data-diagonals="belly:back"'))
        out.append(p)
    return out


@pytest.mark.parametrize("option, line", [
    (["--crossings", "avoid"], f"--crossings avoid cannot be combined with data-diagonals: {NETWORK}"),
    (["--unpaired", "refuse"], "--unpaired refuse cannot be combined with data-diagonals: a network morphs "
     "one closed subpath into one"),
    (["--allow-flips"], "--allow-flips cannot be combined with data-diagonals: its inputs need one turning "
     "number"),
])
def test_a_network_the_file_asks_for_refuses_them_too(tmp_path, option, line):
    out = tmp_path / "o.svg"
    r = run("morph", *with_data_diagonals(tmp_path), "--correspondence", "anchors", "-o", out, *option)
    assert r.exit_code == 2, r.output
    assert r.stderr.strip().splitlines()[-1] == f"Error: {line}"
    assert not out.exists()


@pytest.mark.parametrize("mode, option", [
    ("diagonal", ["--crossings", "allow"]), ("diagonal", ["--correspondence", "anchors"]),
    ("bspline", ["--crossings", "allow"]), ("bspline", ["--correspondence", "nodes"]),
    ("bspline", ["--unpaired", "refuse"]),
])
def test_the_value_a_mode_uses_anyway_is_accepted(tmp_path, mode, option):
    """``--crossings allow`` and the mode's own correspondence change nothing: the same bytes."""
    plain, given = tmp_path / "plain.svg", tmp_path / "given.svg"
    morph(tmp_path, mode, "-o", plain)
    r = morph(tmp_path, mode, "-o", given, *option)
    assert "Note:" not in r.stderr
    assert given.read_bytes() == plain.read_bytes()


def test_samples_resample_a_network_between_its_anchors(tmp_path):
    counts = []
    for samples in ("60", "200"):
        r = morph(tmp_path, "diagonal", "-o", tmp_path / "o.svg", "--samples", samples, "--report", "-")
        data = json.loads(r.stdout)
        assert data["mode"] == "network" and data["all_regular"]
        counts.append(data["vertices"])
    # At least the samples asked for (corners and anchors are always added): 72 and 200 measured.
    assert 60 <= counts[0] < 200 <= counts[1] < 240


@pytest.mark.parametrize("mode", ["diagonal", "bspline"])
@pytest.mark.parametrize("strokes", ["outline", "centerline"])
def test_strokes_read_both_files_alike(tmp_path, mode, strokes):
    """The snake and the B-spline samples are filled: every --strokes reading is the same morph."""
    plain, given = tmp_path / "plain.svg", tmp_path / "given.svg"
    morph(tmp_path, mode, "-o", plain)
    morph(tmp_path, mode, "-o", given, "--strokes", strokes)
    assert given.read_bytes() == plain.read_bytes()


def test_data_diagonals_take_every_output_option(tmp_path):
    strip, out = tmp_path / "strip.svg", tmp_path / "o.svg"
    r = run("morph", *with_data_diagonals(tmp_path), "--correspondence", "anchors", "--frames", FRAMES, "-q",
            "-o", out, "--easing", "ease-in-out", "--loop", "pingpong", "--filmstrip", strip,
            "--filmstrip-frames", 3, "--report", "-")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["mode"] == "network"
    anims = d_animations(out)
    assert anims and all(a.get("calcMode") == "spline" and a.get("dur") == "4s" for a in anims)
    assert all(len(a.get("values").split(";")) == 2 * FRAMES - 1 for a in anims)
    labels = [t.text for t in ET.fromstring(strip.read_text()).iter(f"{SVG}text")]
    assert [lab for lab in labels if lab and lab.startswith("t = ")] == ["t = 0", "t = 0.5", "t = 1"]
