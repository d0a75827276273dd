"""io_svg.svgtree writes exactly the bytes svgwrite wrote, for every document regmorph makes."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import svgwrite

import io_svg.filmstrip
import io_svg.write
import io_svg.write_ext
from io_svg.filmstrip import filmstrip_svg
from io_svg.fit import OutputBox
from io_svg.svgtree import Drawing
from io_svg.write import ShapeFrames, animated_svg, static_svg
from io_svg.write_ext import grid_svg

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
#: Attribute values and text that need escaping in XML, and non-ASCII text.
AWKWARD = 'a&b<c>"d\' é ✓'


def _shapes():
    T = 4
    grow = np.stack([(1 + t) * SQUARE + [0.25, -3.5] for t in np.linspace(0, 1, T)])
    hole = np.stack([0.5 * F + 0.2 for F in grow])[:, ::-1]
    return [
        ShapeFrames([grow, hole], style={"fill": "#336699", "fill-rule": "evenodd", "stroke": None,
                                         "stroke-width": 0.5}, id="part-1"),
        ShapeFrames([grow * 2], style={"fill": "none", "stroke": "black"}, fill_values=None, id=AWKWARD,
                    values={"fill-opacity": ["1", "0.5", "0.25", "0"]}),
        ShapeFrames([grow + 1], style={}, fill_values=["#000000", "#111111", "#222222", "#333333"]),
    ], np.linspace(0, 1, T)


def _with_svgwrite(monkeypatch, make):
    """``make()`` once with io_svg.svgtree and once with svgwrite's Drawing in its place."""
    ours = make()
    for module in (io_svg.write, io_svg.filmstrip):  # write_ext draws its root with io_svg.write's
        monkeypatch.setattr(module, "Drawing", svgwrite.Drawing)
    theirs = make()
    monkeypatch.undo()
    return ours, theirs


@pytest.mark.parametrize("box", [
    None,
    OutputBox((0, 0, 24, 24)),
    OutputBox((-1.5, 2, 30, 10.25), width="30mm", height="10.25mm", preserve_aspect_ratio="xMinYMin meet"),
    OutputBox((0, 0, 24, 24), width="", height=None),
])
@pytest.mark.parametrize("splines", [None, "0.42 0 0.58 1;0.42 0 0.58 1;0.42 0 0.58 1"])
def test_animated_svg_bytes_as_svgwrite(monkeypatch, box, splines):
    shapes, times = _shapes()
    ours, theirs = _with_svgwrite(monkeypatch, lambda: animated_svg(
        shapes, times, duration=1.5, repeat="1", precision=5, key_splines=splines, box=box))
    assert ours == theirs
    assert ours.startswith("<svg ") and ours.endswith("</svg>\n")


@pytest.mark.parametrize("frame", [0, 3])
def test_static_svg_bytes_as_svgwrite(monkeypatch, frame):
    shapes, _ = _shapes()
    ours, theirs = _with_svgwrite(monkeypatch, lambda: static_svg(shapes, frame, precision=4))
    assert ours == theirs


def test_filmstrip_bytes_as_svgwrite(monkeypatch):
    T = 9
    frames = np.stack([(1 + t) * SQUARE for t in np.linspace(0, 1, T)])
    bad = frames.copy()
    bad[4] = np.nan  # a "not finite" cell
    rows = [(AWKWARD, [frames]), ("", [bad, 0.5 * frames])]
    flags = [np.zeros(T, bool), np.arange(T) % 3 == 0]
    ours, theirs = _with_svgwrite(monkeypatch, lambda: filmstrip_svg(rows, times=np.linspace(0, 1, T),
                                                                     columns=5, flags=flags))
    assert ours == theirs


def test_grid_bytes_as_svgwrite(monkeypatch):
    cells = [[SQUARE * (k + 1)] for k in range(6)]
    style = {"fill": "#e9e9ec", "stroke": "black", "stroke-width": "0.1"}
    ours, theirs = _with_svgwrite(monkeypatch, lambda: grid_svg(cells, 2, 3, style))
    assert ours == theirs


def test_factory_calls_as_svgwrite():
    """Each element call regmorph uses, one by one, against svgwrite's."""
    for make in (svgwrite.Drawing, Drawing):
        dwg = make(size=("12", "8"), viewBox="0 0 12 8", profile="full", debug=False, class_="x")
        dwg["width"] = "12px"
        dwg.add(dwg.rect((0, 0), ("12", "8"), fill="white"))
        dwg.add(dwg.text(AWKWARD, insert=("1.5", "2"), text_anchor="middle", font_size="11"))
        p = dwg.path(d="M0 0L1 1Z", fill_rule="evenodd", stroke_linejoin="round", stroke="")
        p.add(dwg.animate(attributeName="d", values="M0 0L1 1Z;M0 0L2 2Z", keyTimes="0;1", dur="2s",
                          repeatCount="indefinite", fill="freeze", calcMode="spline", keySplines="0 0 1 1"))
        p["id"] = AWKWARD
        dwg.add(p)
        dwg.add(dwg.path())
        if make is svgwrite.Drawing:
            expected = dwg.tostring()
    assert dwg.tostring() == expected


def test_a_morph_does_not_import_svgwrite(tmp_path):
    """The writers never import svgwrite (about 0.2 s of start-up)."""
    code = ("import sys; from regmorph_cli.main import main; sys.argv = ['regmorph', 'morph', *sys.argv[1:]]\n"
            "try:\n    main()\nexcept SystemExit as e:\n    assert not e.code, e.code\n"
            "assert 'svgwrite' not in sys.modules")
    src = tmp_path / "a.svg"
    src.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><path d="M1 1H9V9H1Z"/></svg>')
    tgt = tmp_path / "b.svg"
    tgt.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><path d="M5 1L9 9H1Z"/></svg>')
    r = subprocess.run([sys.executable, "-c", code, str(src), str(tgt), "-o", str(tmp_path / "o.svg"), "-q",
                        "--filmstrip", str(tmp_path / "f.svg")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "o.svg").exists() and (tmp_path / "f.svg").exists()
