"""One output path for every mode: networks and B-splines take every output option.

``--easing``, ``--loop``, GIF, PNG frames and filmstrips behave with
``--diagonal`` and ``--bspline`` exactly as with the plain morph; options that
have no meaning there (``--method``, ``--allow-flips``) are usage errors.
"""

from __future__ import annotations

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
