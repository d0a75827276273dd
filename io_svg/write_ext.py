"""SVG out for the section-8 extensions: blend grids, B-spline frames, diagonals.

Builds on :mod:`io_svg.write` (same number formatting and display size):

- :func:`grid_svg`: shapes laid out in an R x C grid of equal cells (Figure 13);
- :func:`spline_d`: ``d`` of closed Bezier pieces (``C`` for cubic, ``Q`` for quadratic);
- :func:`segments_d`: ``d`` of straight segments (the diagonals of a network).

Animated and static output of splines and diagonals goes through
:mod:`io_svg.write` like every other morph: a ``ShapeFrames`` whose ``draw``
is :func:`spline_d` or :func:`segments_d`.
"""

from __future__ import annotations

import numpy as np
from .svgtree import Drawing  # svgwrite-identical output without its import (io_svg.svgtree)

from .write import DISPLAY_SIZE, DEFAULT_PRECISION, decimals_for, path_d

__all__ = ["spline_d", "segments_d", "grid_svg"]


def _fmt(values: np.ndarray, decimals: int) -> list[str]:
    r = np.round(np.asarray(values, dtype=np.float64), decimals) + 0.0  # -0.0 -> 0.0
    f = f"{{:.{decimals}f}}".format
    return [f(v) for v in r.ravel().tolist()]


def _pt(s: list[str], i: int) -> str:
    return f"{s[2 * i]} {s[2 * i + 1]}"


def spline_d(segments: np.ndarray, decimals: int) -> str:
    """``d`` of one closed piecewise Bezier curve, ``segments`` (n, D+1, 2), D in {2, 3}.

    >>> seg = np.array([[[0, 0], [1, 0], [1, 1]], [[1, 1], [0, 1], [0, 0]]], float)
    >>> spline_d(seg, 0)
    'M0 0Q1 0 1 1Q0 1 0 0Z'
    """
    seg = np.asarray(segments, dtype=np.float64)
    n, k, _ = seg.shape
    cmd = {3: "Q", 4: "C"}.get(k)
    if cmd is None:
        raise ValueError(f"SVG draws quadratic and cubic pieces only, not degree {k - 1}")
    s = _fmt(seg, decimals)
    parts = ["M" + _pt(s, 0)]
    for i in range(n):
        base = i * k
        parts.append(cmd + " ".join(_pt(s, base + r) for r in range(1, k)))
    return "".join(parts) + "Z"


def segments_d(P: np.ndarray, pairs: np.ndarray, decimals: int) -> str:
    """``d`` of straight segments between vertices ``pairs`` (D, 2) of polygon ``P``."""
    if len(pairs) == 0:
        return ""
    pts = np.asarray(P, dtype=np.float64)[np.asarray(pairs).reshape(-1)]
    s = _fmt(pts, decimals)
    return "".join(f"M{_pt(s, 2 * d)}L{_pt(s, 2 * d + 1)}" for d in range(len(pairs)))


def _drawing(box, decimals: int) -> Drawing:
    x, y, w, h = box
    f = f"{{:.{decimals}f}}".format
    k = DISPLAY_SIZE / max(w, h)
    return Drawing(size=(f"{w * k:.0f}", f"{h * k:.0f}"),
                            viewBox=f"{f(x)} {f(y)} {f(w)} {f(h)}", profile="full", debug=False)


def _attrs(style: dict) -> dict:
    return {k.replace("-", "_"): str(v) for k, v in style.items() if v is not None}


def grid_svg(cells: list, rows: int, cols: int, style: dict, *, gap: float = 0.08,
             precision: int = DEFAULT_PRECISION) -> str:
    """Static SVG of ``rows * cols`` shapes in reading order, each centred in an equal cell.

    ``cells[r * cols + c]`` is a list of closed polygons (the subpaths of one
    shape, each (n, 2)). Cells are as large as the largest shape's bounding box
    plus ``gap`` of it; the shapes keep their own scale.
    """
    if len(cells) != rows * cols:
        raise ValueError(f"expected {rows * cols} cells, not {len(cells)}")
    boxes = [(np.min(np.concatenate(c), axis=0), np.max(np.concatenate(c), axis=0)) for c in cells]
    cw = max(float(hi[0] - lo[0]) for lo, hi in boxes)
    ch = max(float(hi[1] - lo[1]) for lo, hi in boxes)
    pad = gap * max(cw, ch)
    cw, ch = cw + pad, ch + pad
    W, H = cols * cw, rows * ch
    dec = decimals_for(max(W, H), precision)
    dwg = _drawing((0.0, 0.0, W, H), dec)
    for idx, polys in enumerate(cells):
        r, c = divmod(idx, cols)
        lo, hi = boxes[idx]
        shift = np.array([c * cw + cw / 2, r * ch + ch / 2]) - (lo + hi) / 2
        dwg.add(dwg.path(d=path_d([np.asarray(P) + shift for P in polys], dec), **_attrs(style)))
    return dwg.tostring() + "\n"
