"""Files written the way editors export them (issue 11), morphed and compared with their rendering.

``tests/data/drawings``: Illustrator (CSS classes in a <style> sheet, an id
selector, a stroked frame), Figma (white background rect, nested groups, a
clip path, fill-opacity), Inkscape (layers with transforms, sodipodi and
inkscape namespaces, mm units, a viewBox not at 0 0, a hidden layer), a sprite
sheet (<symbol> + <use> with href and xlink:href, x/y, style on the use). Each is
morphed to and from a real icon; its end of the morph, rendered by cairosvg,
must match the file's own rendering in shape (alpha IoU) and in colour.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

from .render import colour_mismatch, in_box, iou, placed_target_box, rgba

pytest.importorskip("cairosvg", reason="the drawing tests render with cairosvg: pip install 'regmorph[raster]'")

DATA = Path(__file__).resolve().parents[1] / "data"
DRAWINGS = DATA / "drawings"
OTHER = DATA / "icons" / "mdi" / "account-music-outline.svg"
#: Silhouettes must overlap this well, and at most this share of pixels may differ in colour.
IOU_MIN = 0.98
COLOUR_MISMATCH_MAX = 0.02

#: (file, layers: fill of each output path in paint order)
CASES = [
    ("illustrator.svg", ["#e94e1b", "#ffffff", "#1d1d1b", "none"]),
    ("figma.svg", ["#ffffff", "#ff3b30", "#ffffff"]),
    ("inkscape.svg", ["#3465a4", "#73d216"]),
    ("sprite.svg", ["#f5c211", "#c01c28", "#1f66ad"]),
]


def _morph(tmp_path, a, b):
    frames, report = tmp_path / "f_%d.svg", tmp_path / "r.json"
    result = CliRunner().invoke(main, ["morph", str(a), str(b), "--frames", "2", "-o", str(frames),
                                       "--report", str(report)])
    assert result.exit_code == 0, result.output
    return (tmp_path / "f_0.svg").read_bytes(), (tmp_path / "f_1.svg").read_bytes(), \
        json.loads(report.read_text()), result.stderr


def _matches(ours: bytes, theirs: bytes):
    a, b = rgba(ours), rgba(theirs)
    return iou(a[..., 3] > 127, b[..., 3] > 127), colour_mismatch(a, b)


@pytest.mark.parametrize("name, fills", CASES, ids=[c[0] for c in CASES])
def test_a_drawing_as_source_and_as_target(tmp_path, name, fills):
    drawing = DRAWINGS / name
    first, _, report, stderr = _morph(tmp_path, drawing, OTHER)
    assert [layer["paint_source"]["fill"] for layer in report["layers"]] == fills
    said = [line for line in stderr.splitlines() if str(drawing) in line]
    # the reader skipped and repaired nothing (layers without partner shrink, with a note)
    assert all("has no partner" in line for line in said), said
    shape, colour = _matches(first, drawing.read_bytes())
    assert shape >= IOU_MIN and colour <= COLOUR_MISMATCH_MAX, (shape, colour)
    _, last, report, _ = _morph(tmp_path, OTHER, drawing)
    shape, colour = _matches(in_box(last, placed_target_box(report)), drawing.read_bytes())
    assert shape >= IOU_MIN and colour <= COLOUR_MISMATCH_MAX, (shape, colour)


def test_a_drawing_keeps_its_box():
    text = (DRAWINGS / "inkscape.svg").read_text()
    assert 'viewBox="10 20 30 30"' in text
    result = CliRunner().invoke(main, ["morph", str(DRAWINGS / "inkscape.svg"), str(OTHER), "--frames", "2",
                                       "-o", "-", "-q"])
    assert result.exit_code == 0, result.output
    head = result.stdout[:result.stdout.index(">")]
    assert 'viewBox="10 20 30 30"' in head and 'width="30mm"' in head and 'height="30mm"' in head
