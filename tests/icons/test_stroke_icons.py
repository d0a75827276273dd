"""Stroke-only icon families, as a user morphs them: strokes are morphed as the regions they paint.

Random pairs within and across Lucide, Tabler (outline) and Ionicons (outline),
the fixed sample of ``tests/data/icons`` (README there): ``regmorph morph`` with
default options (two frames); frame 0 rendered by cairosvg at 128 px must match
the source rendered in its own viewBox (alpha silhouettes, IoU), the last frame,
seen through the box the target was fitted into, the target. Every layer that
strokes is read as its outline (``layers[].strokes`` in the report).

The icons' own renderings are made with their rounded ``<rect>`` elements written
as the path SVG defines for them (lines and quarter-ellipse arcs): cairosvg draws
a rounded rect with the second control point of every corner misplaced (``ry``
where ``ry - c`` belongs, cairosvg/shapes.py), which moves the stroke of a
rounded corner by about a fifth of a pixel at 128 px; Chromium draws those corners
where regmorph's outline puts them (IoU 0.997 at 512 px on feather toggle-left,
cairosvg's 0.971).
"""

from __future__ import annotations

import random
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from .pairs import morph_pairs, summary

pytest.importorskip("cairosvg", reason="the stroke-icon test renders with cairosvg: pip install 'regmorph[raster]'")

pytestmark = pytest.mark.icons

ICONS = Path(__file__).resolve().parents[1] / "data" / "icons"
FAMILIES = ("lucide", "tabler", "ionicons")
#: Pairs per run, drawn with this seed (the seed of the icon sample).
PAIRS, SEED = 60, 2026
#: Both ends must match their icon this well (intersection over union of 128 px silhouettes).
IOU_MIN = 0.99
SVG = "http://www.w3.org/2000/svg"


def _reference(path: Path) -> bytes:
    """The icon with every rounded rect written as its path (see the module docstring)."""
    ET.register_namespace("", SVG)
    root = ET.fromstring(path.read_bytes())
    for e in root.iter():
        if e.tag != f"{{{SVG}}}rect" or (e.get("rx") is None and e.get("ry") is None):
            continue
        x, y = float(e.get("x", 0)), float(e.get("y", 0))
        w, h = float(e.get("width")), float(e.get("height"))
        rx = float(e.get("rx", e.get("ry")))
        ry = float(e.get("ry", e.get("rx")))
        rx, ry = min(rx, w / 2), min(ry, h / 2)
        e.tag = f"{{{SVG}}}path"
        for k in ("x", "y", "width", "height", "rx", "ry"):
            e.attrib.pop(k, None)
        arc = f"A{rx} {ry} 0 0 1"
        e.set("d", f"M{x + rx} {y}H{x + w - rx}{arc} {x + w} {y + ry}V{y + h - ry}{arc} {x + w - rx} {y + h}"
                   f"H{x + rx}{arc} {x} {y + h - ry}V{y + ry}{arc} {x + rx} {y}Z")
    return ET.tostring(root)


def _pairs():
    files = {f: sorted((ICONS / f).glob("*.svg")) for f in FAMILIES}
    rng = random.Random(SEED)
    return [(rng.choice(files[a]), rng.choice(files[b]))
            for a, b in ((rng.choice(FAMILIES), rng.choice(FAMILIES)) for _ in range(PAIRS))]


def _outlined(report) -> str | None:
    strokes = {layer["strokes"] for layer in report["layers"]}
    return f"a layer kept its centreline ({sorted(strokes)})" if "centerline" in strokes else None


def test_stroke_icon_pairs_morph_and_both_ends_look_like_the_icons(tmp_path):
    failures, ends = morph_pairs(_pairs(), tmp_path, IOU_MIN, reference=_reference, check=_outlined)
    print(summary("stroke icons", PAIRS, failures, ends, IOU_MIN))
    assert not failures, "\n".join(failures)
