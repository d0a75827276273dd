"""SVG out for the section-8 extensions: blend grids, B-spline frames, diagonals.

Builds on :mod:`io_svg.write` (same number formatting and display size):

- :func:`grid_svg`: shapes laid out in an R x C grid of equal cells (Figure 13);
- :func:`spline_d`: ``d`` of closed Bezier pieces (``c``/``s`` for cubic, ``q``/``t`` for quadratic);
- :func:`segments_d`: ``d`` of straight segments (the diagonals of a network).

Animated and static output of splines and diagonals goes through
:mod:`io_svg.write` like every other morph: a ``ShapeFrames`` whose ``draw``
is :func:`spline_d` or :func:`segments_d`.
"""

from __future__ import annotations

import numpy as np

from .numbers import compact_rows, compact_text, rounded_ints
from .write import DEFAULT_PRECISION, _drawing, decimals_for, path_d  # _drawing: the one root element

__all__ = ["spline_d", "segments_d", "grid_svg"]


#: A joint is smooth when the next piece's first control point is the reflection of
#: this piece's last one to within this share of the curve's size (exact for a
#: uniform B-spline, Lemma 8.1's output, up to float rounding).
SMOOTH_TOL = 1e-9


def _ints(values: np.ndarray, decimals: int) -> np.ndarray:
    """``values`` rounded to ``decimals`` as integers in units of 10^-decimals (Python ints if large)."""
    if not np.isfinite(np.asarray(values, dtype=np.float64) * 10.0 ** decimals).all():
        raise ValueError("path data needs finite coordinates")
    return rounded_ints(values, decimals)


def _text(numbers, decimals: int, prefix: list[int]) -> str:
    """Numbers (integers in units of 10^-decimals) after their command letters (``prefix``, 0 for none)."""
    ints = np.asarray(numbers).reshape(1, -1)
    pre = np.asarray(prefix, dtype=np.uint8)
    no_suffix = np.zeros(ints.shape[1], dtype=np.uint8)
    rows = compact_rows(ints, decimals, pre, no_suffix) if ints.dtype != object else None
    return rows[0] if rows is not None else compact_text(ints[0], decimals, pre, no_suffix)


def spline_d(segments: np.ndarray, decimals: int) -> str:
    """``d`` of one closed piecewise Bezier curve, ``segments`` (n, D+1, 2), D in {2, 3}.

    ``M`` at the start (absolute, so subpaths can follow each other), then the
    pieces relative to their start points (``c``/``q``), in the short forms
    ``s``/``t`` from the second piece on when every joint is smooth (the first
    control point mirrors the previous piece's last one, as for a uniform
    B-spline), and ``z``. The relative numbers are differences of the rounded
    points, so every written point is the rounded one.

    >>> seg = np.array([[[0, 0], [1, 0], [1, 1]], [[1, 1], [0, 1], [0, 0]]], float)
    >>> spline_d(seg, 0)
    'M0 0q1 0 1 1-1 0-1-1z'
    >>> seg = np.array([[[0, 0], [1, 0], [2, 1]], [[2, 1], [3, 2], [2, 3]], [[2, 3], [1, 4], [0, 0]]], float)
    >>> spline_d(seg, 0)
    'M0 0q1 0 2 1t0 2-2-3z'
    """
    seg = np.asarray(segments, dtype=np.float64)
    n, k, _ = seg.shape
    cmd = {3: "q", 4: "c"}.get(k)
    if cmd is None:
        raise ValueError(f"SVG draws quadratic and cubic pieces only, not degree {k - 1}")
    mirror = 2 * seg[:, -1] - seg[:, -2]  # the reflection of each piece's last control point
    size = max(1.0, float(np.abs(seg).max(initial=0)))
    smooth = n > 1 and bool(np.all(np.abs(mirror[:-1] - seg[1:, 1]) <= SMOOTH_TOL * size))
    K = _ints(seg, decimals)
    numbers = [K[0, 0]]
    prefix = [ord("M"), 0, ord(cmd)] + [0] * (2 * (k - 1) - 1)
    numbers += [K[0, 1:] - K[0, 0]]
    for i in range(1, n):
        rel = K[i, (2 if smooth else 1):] - K[i, 0]  # the short form leaves out the mirrored point
        numbers.append(rel)
        letter = {"c": "s", "q": "t"}[cmd] if smooth and i == 1 else 0
        prefix += [ord(letter) if letter else 0] + [0] * (rel.size - 1)
    text = _text(np.concatenate([np.asarray(x).reshape(-1) for x in numbers]), decimals, prefix)
    return text + "z"


def segments_d(P: np.ndarray, pairs: np.ndarray, decimals: int) -> str:
    """``d`` of straight segments between vertices ``pairs`` (D, 2) of polygon ``P``: ``Mx yldx dy`` each."""
    if len(pairs) == 0:
        return ""
    K = _ints(np.asarray(P, dtype=np.float64)[np.asarray(pairs).reshape(-1)], decimals).reshape(-1, 2, 2)
    numbers = np.concatenate([K[:, 0], K[:, 1] - K[:, 0]], axis=1).reshape(-1)
    prefix = [ord("M"), 0, ord("l"), 0] * len(K)
    return _text(numbers, decimals, prefix)


def _attrs(style: dict) -> dict:
    return {k.replace("-", "_"): str(v) for k, v in style.items() if v is not None}


def grid_svg(cells: list, rows: int, cols: int, style: dict, *, gap: float = 0.08,
             precision: int | None = DEFAULT_PRECISION) -> str:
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
