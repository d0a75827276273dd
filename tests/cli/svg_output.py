"""Reading regmorph's own SVG output back into polygons, for the CLI tests."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

SVG = "{http://www.w3.org/2000/svg}"


def polygons_of(d: str) -> list[np.ndarray]:
    """The closed polygons of a ``d`` written by regmorph (``m x y dx dy ... z``), read by io_svg's own parser."""
    from io_svg.pathdata import parse_path_data

    out = []
    for sub in parse_path_data(d):
        assert sub.closed and all(seg[0] == "L" for seg in sub.segments)
        pts = [sub.start] + [seg[-1] for seg in sub.segments]
        if len(pts) > 1 and pts[-1] == sub.start:  # z drew the closing edge as a segment
            pts = pts[:-1]
        out.append(np.array([[p.real, p.imag] for p in pts]))
    return out


def animation_frames(svg_text: str) -> list[list[np.ndarray]]:
    """Every frame's polygons from the ``values`` of the first path's ``d`` animation."""
    root = ET.fromstring(svg_text)
    anim = root.find(f".//{SVG}path/{SVG}animate[@attributeName='d']")
    assert anim is not None
    return [polygons_of(d) for d in anim.get("values").split(";")]
