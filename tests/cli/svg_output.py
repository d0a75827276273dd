"""Reading regmorph's own SVG output back into polygons, for the CLI tests."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np

SVG = "{http://www.w3.org/2000/svg}"


def polygons_of(d: str) -> list[np.ndarray]:
    """The closed polygons of a ``d`` written by regmorph (M x y L x y ... Z)."""
    out = []
    for sub in re.findall(r"M([^Z]*)Z", d):
        nums = np.array(re.split(r"[\s,L]+", sub.strip()), dtype=float)
        out.append(nums.reshape(-1, 2))
    return out


def animation_frames(svg_text: str) -> list[list[np.ndarray]]:
    """Every frame's polygons from the ``values`` of the first path's ``d`` animation."""
    root = ET.fromstring(svg_text)
    anim = root.find(f".//{SVG}path/{SVG}animate[@attributeName='d']")
    assert anim is not None
    return [polygons_of(d) for d in anim.get("values").split(";")]
