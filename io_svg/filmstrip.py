"""Filmstrips: frames of a morph side by side, coloured by correspondence.

Like the paper's figures, every frame is drawn over a light fill with its
edges coloured by the correspondence parameter s in [0, 1) on a hue wheel
(edge j takes the colour of its first vertex, s_j), so corresponding regions
of source, intermediate frames and target share a colour. Several rows share
one layout: ``compare`` draws one row per method, ``blend --grid`` one row per
grid row.

All frames of all rows are drawn at one scale in one cell size (the box that
covers every drawn frame), so sizes and positions compare across the strip.
Edges are grouped by hue bin into one ``<path>`` per colour, which keeps the
file small. Output is deterministic.
"""

from __future__ import annotations

import colorsys
import math

import numpy as np
from .svgtree import Drawing  # svgwrite-identical output without its import (io_svg.svgtree)

from .write import DEFAULT_PRECISION, decimals_for

__all__ = ["DEFAULT_COLUMNS", "HUE_BINS", "pick_frames", "hue_colours", "filmstrip_svg"]

#: Frames drawn by default (``--filmstrip-frames``).
DEFAULT_COLUMNS = 7
#: Colours of the hue wheel (edges are binned; more bins would not be visible).
HUE_BINS = 48
#: Side of one cell in the filmstrip's user units (pixels at 100 %).
CELL = 160.0
#: Space between cells, and the label column / caption row sizes.
GAP = 12.0
LABEL_WIDTH = 120.0
CAPTION_HEIGHT = 22.0
FONT_SIZE = 13.0


def pick_frames(count: int, columns: int | None) -> list[int]:
    """Indices of ``columns`` frames out of ``count``, evenly spaced, both ends included.

    Examples
    --------
    >>> pick_frames(60, 4)
    [0, 20, 39, 59]
    >>> pick_frames(3, 7)
    [0, 1, 2]
    >>> pick_frames(5, None)
    [0, 1, 2, 3, 4]
    """
    if count < 1:
        return []
    if columns is None or columns >= count:
        return list(range(count))
    if columns < 2:
        raise ValueError(f"a filmstrip needs at least 2 frames, not {columns}")
    return [int(math.floor(i * (count - 1) / (columns - 1) + 0.5)) for i in range(columns)]


def hue_colours(bins: int = HUE_BINS) -> list[str]:
    """``bins`` colours around the hue wheel as ``#rrggbb`` (bin b has hue b / bins).

    Examples
    --------
    >>> hue_colours(3)
    ['#e62626', '#26e626', '#2626e6']
    """
    out = []
    for b in range(bins):
        r, g, bl = colorsys.hsv_to_rgb(b / bins, 0.835, 0.9)
        out.append("#{:02x}{:02x}{:02x}".format(*(int(round(255 * c)) for c in (r, g, bl))))
    return out


def _bins(s: np.ndarray, bins: int) -> np.ndarray:
    s = np.mod(np.asarray(s, dtype=np.float64), 1.0)
    return np.minimum((s * bins).astype(np.int64), bins - 1)


def _box(rows, picks) -> tuple[np.ndarray, np.ndarray]:
    lo = np.array([np.inf, np.inf])
    hi = -lo
    for _, subpaths in rows:
        for F in subpaths:
            pts = np.asarray(F, dtype=np.float64)[picks].reshape(-1, 2)
            pts = pts[np.all(np.isfinite(pts), axis=1)]
            if len(pts):
                lo = np.minimum(lo, pts.min(axis=0))
                hi = np.maximum(hi, pts.max(axis=0))
    if not np.all(np.isfinite(lo)):
        lo, hi = np.zeros(2), np.ones(2)
    return lo, hi


def _caption(t: float) -> str:
    return "t = " + (f"{t:.3f}".rstrip("0").rstrip(".") if t else "0")


def filmstrip_svg(
    rows,
    s=None,
    times=None,
    *,
    columns: int | None = DEFAULT_COLUMNS,
    fill: str = "#e9e9ec",
    flags=None,
    precision: int = DEFAULT_PRECISION,
) -> str:
    """An SVG filmstrip: one row per entry of ``rows``, one column per picked frame.

    Parameters
    ----------
    rows : list of (label, subpaths)
        ``label`` is a str drawn left of the row (None or "" for none);
        ``subpaths`` is a list with one ``(T, n_i, 2)`` frame array per subpath
        (a compound shape has several). Every row has the same T and n_i.
        A morph: ``[("regmorph", [m.frames for m in morphs])]``; ``compare``:
        one row per method; a blend grid: one row per grid row with
        ``columns=None``.
    s : list of (n_i,) arrays, optional
        Correspondence parameter in [0, 1) of every vertex of each subpath
        (``Pair.s``); edge j is coloured by s_j. Default: j / n_i.
    times : (T,) array, optional
        Morph time of every frame, written under the columns ("t = 0.5").
    columns : int or None
        Number of frames to draw, picked evenly with both ends
        (:func:`pick_frames`); None draws every frame.
    fill : str
        Colour under the coloured outline.
    flags : list of (T,) bool arrays, optional
        One per row: frames to mark as failed (a red frame around the cell),
        e.g. frames of a baseline method with a cusp or a zero-length edge.
    precision : int
        Significant digits of the drawing's size kept in coordinates.

    Returns
    -------
    str
        The SVG document. Frames with non-finite coordinates are left out of
        the drawing (their cell says so).

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> frames = np.stack([sq, 2 * sq])
    >>> svg = filmstrip_svg([("morph", [frames])], times=[0.0, 1.0])
    >>> svg.count("t = "), svg.startswith("<svg")
    (2, True)
    """
    rows = [(label, [np.asarray(F, dtype=np.float64) for F in subpaths]) for label, subpaths in rows]
    if not rows or not rows[0][1]:
        raise ValueError("a filmstrip needs at least one row with one subpath")
    T = rows[0][1][0].shape[0]
    for label, subpaths in rows:
        if any(F.ndim != 3 or F.shape[0] != T or F.shape[2] != 2 for F in subpaths):
            raise ValueError(f"row {label!r}: every subpath should be a (T, n, 2) array with T = {T}")
    picks = pick_frames(T, columns)
    if s is None:
        s = [np.arange(F.shape[1]) / F.shape[1] for F in rows[0][1]]
    lo, hi = _box(rows, picks)
    size = max(float((hi - lo).max()), 1e-12)
    scale = CELL / size
    offset = (CELL - (hi - lo) * scale) / 2  # centre the box in the square cell
    labelled = any(label for label, _ in rows)
    # Wide enough for the longest label (about 0.6 em per character of sans-serif).
    longest = max((len(str(label)) for label, _ in rows if label), default=0)
    left = max(LABEL_WIDTH, 0.62 * FONT_SIZE * longest + 2 * GAP) if labelled else GAP
    top = CAPTION_HEIGHT + GAP if times is not None else GAP
    width = left + len(picks) * (CELL + GAP)
    height = top + len(rows) * (CELL + GAP)
    dec = decimals_for(max(width, height), precision)
    f = f"{{:.{dec}f}}".format
    dwg = Drawing(size=(f(width), f(height)), viewBox=f"0 0 {f(width)} {f(height)}",
                           profile="full", debug=False)
    dwg.add(dwg.rect((0, 0), (f(width), f(height)), fill="white"))
    text = dict(font_family="sans-serif", font_size=f"{FONT_SIZE:g}", fill="#333")
    if times is not None:
        times = np.asarray(times, dtype=np.float64)
        for c, fr in enumerate(picks):
            x = left + c * (CELL + GAP) + CELL / 2
            dwg.add(dwg.text(_caption(float(times[fr])), insert=(f(x), f(top - GAP - 6)),
                             text_anchor="middle", **text))
    colours = hue_colours()
    runs: list[list[str]] = [[] for _ in colours]
    fills = []
    stroke = CELL / 80
    for r, (label, subpaths) in enumerate(rows):
        y0 = top + r * (CELL + GAP)
        if label:
            dwg.add(dwg.text(str(label), insert=(f(left - GAP), f(y0 + CELL / 2 + FONT_SIZE / 3)),
                             text_anchor="end", **text))
        for c, fr in enumerate(picks):
            x0 = left + c * (CELL + GAP)
            origin = np.array([x0, y0]) + offset
            polys = [origin + (F[fr] - lo) * scale for F in subpaths]
            if flags is not None and bool(np.asarray(flags[r])[fr]):
                dwg.add(dwg.rect((f(x0 - 3), f(y0 - 3)), (f(CELL + 6), f(CELL + 6)), fill="none",
                                 stroke="#d62728", stroke_width="2"))
            if not all(np.all(np.isfinite(P)) for P in polys):
                dwg.add(dwg.text("not finite", insert=(f(x0 + CELL / 2), f(y0 + CELL / 2)),
                                 text_anchor="middle", **text))
                continue
            fills.append(_outline(polys, f))
            for P, sp in zip(polys, s):
                _add_runs(runs, P, _bins(sp, len(colours)), f)
    dwg.add(dwg.path(d="".join(fills), fill=fill, fill_rule="evenodd", stroke="none"))
    for colour, parts in zip(colours, runs):
        if parts:
            dwg.add(dwg.path(d="".join(parts), fill="none", stroke=colour, stroke_width=f"{stroke:g}",
                             stroke_linecap="round", stroke_linejoin="round"))
    return dwg.tostring() + "\n"


def _outline(polys, f) -> str:
    parts = []
    for P in polys:
        pts = [f"{f(x)} {f(y)}" for x, y in (np.round(P, 12) + 0.0).tolist()]
        parts.append("M" + pts[0] + "L" + " ".join(pts[1:]) + "Z")
    return "".join(parts)


def _add_runs(runs, P: np.ndarray, bins: np.ndarray, f) -> None:
    """Append maximal runs of consecutive edges with one hue bin as polylines."""
    n = len(P)
    pts = [f"{f(x)} {f(y)}" for x, y in (np.round(P, 12) + 0.0).tolist()]
    # Start at a colour change so that no run wraps around vertex 0 (unless one colour).
    change = np.flatnonzero(bins != np.roll(bins, 1))
    start = int(change[0]) if change.size else 0
    j = 0
    while j < n:
        a = (start + j) % n
        b = bins[a]
        k = j
        while k + 1 < n and bins[(start + k + 1) % n] == b:
            k += 1
        # edges a .. (start + k): vertices a .. start + k + 1
        verts = [pts[(start + i) % n] for i in range(j, k + 2)]
        runs[b].append("M" + verts[0] + "L" + " ".join(verts[1:]))
        j = k + 1
