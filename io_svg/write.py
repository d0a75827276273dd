"""SVG out: animated SVG (SMIL), static frames, and the formatting they share.

Every frame of a shape becomes one ``d`` string with the same commands, so a
browser can interpolate between consecutive frames; the ``<animate>`` element
steps through them at the frames' times. Output is deterministic: the same
frames and options give byte-identical files (coordinates are written with a
fixed number of decimals derived from the drawing's size and ``precision``).
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from morphcore.distinct import distinct, median
from morphcore.polygon import ring_neighbours
from morphcore.tolerances import GAP_CHUNK_PAIRS, GAP_CHUNK_VERTICES

from .svgtree import Drawing  # svgwrite-identical output without its import (io_svg.svgtree)

__all__ = [
    "DEFAULT_PRECISION",
    "ShapeFrames",
    "decimals_for",
    "units",
    "path_d",
    "path_ds",
    "view_box",
    "animated_svg",
    "static_svg",
]

#: Significant digits of the drawing's size kept in every coordinate with --precision;
#: None (the default): the decimals follow from the sampling tolerance (:func:`decimals_for`).
DEFAULT_PRECISION: int | None = None
#: Decimals when the drawing has no size to derive them from.
FALLBACK_DECIMALS = 6
#: Displayed size (px) of the longer side of the drawing; the viewBox keeps the
#: input's coordinates.
DISPLAY_SIZE = 400


@dataclass
class ShapeFrames:
    """The frames of one output ``<path>``: a list of subpath frame arrays.

    ``subpaths[i]`` is ``(T, n_i, 2)``; ``style`` holds SVG presentation
    attributes (fill, stroke, stroke-width, fill-rule, ...); ``fill_values``
    optionally gives a fill colour per frame (interpolated fills). ``draw``
    turns one frame's subpaths and the decimals into ``d`` (default
    :func:`path_d`, closed polygons); other geometry, such as the Bezier
    pieces of a B-spline ``(T, n, D+1, 2)``, comes with its own ``draw``. The
    viewBox covers every point of ``subpaths`` either way, unless ``box`` is
    set: the output's frame (an :class:`io_svg.fit.OutputBox`: the source's
    viewBox, width and height), which :func:`view_box` then returns.
    ``values`` holds per-frame values of other attributes (``{"fill-opacity": [...]}``).
    """

    subpaths: list
    style: dict = field(default_factory=dict)
    fill_values: list | None = None
    id: str | None = None
    draw: Callable[[list, int], str] | None = None
    values: dict | None = None
    box: tuple | None = None

    def d(self, frame: int, decimals: int) -> str:
        """``d`` of frame ``frame``."""
        return (self.draw or path_d)([F[frame] for F in self.subpaths], decimals)

    def ds(self, decimals: int) -> list[str]:
        """``d`` of every frame (polygons: all formatted at once, :func:`path_ds`)."""
        if self.draw is None:
            return path_ds(self.subpaths, decimals)
        return [self.d(f, decimals) for f in range(self.subpaths[0].shape[0])]


#: Share of the sampling tolerance that rounding may add to a sampled polygon (which is
#: already up to the whole tolerance from its curve): rounding moves straight edges, and
#: a tenth keeps the silhouettes of axis-aligned bars within 0.995 IoU at 512 px. Exact
#: curves (B-splines) may use the whole tolerance.
POLYGON_ROUNDING_SHARE = 0.1


def decimals_for(extent: float, precision: int | None = DEFAULT_PRECISION, *, share: float = POLYGON_ROUNDING_SHARE
                 ) -> int:
    """Decimals of the coordinates of a drawing whose longer side is ``extent``.

    With ``precision``: those that keep ``precision`` significant digits of
    ``extent``. Without (the default): the fewest that keep every written point
    within ``share`` of the sampling tolerance (:data:`io_svg.sample.DEFAULT_TOLERANCE`,
    a pixel at four times the display size) of the exact one: rounding to d
    decimals moves a point by at most sqrt(2)/2 10^-d, so d is the smallest with
    10^-d <= sqrt(2) share tolerance extent. A star 16 units wide gets 3
    decimals, a glyph 2,048 units tall 1, a B-spline drawing 122 units wide (an
    exact curve, share 1) 1.

    >>> decimals_for(16.0), decimals_for(2384.0), decimals_for(122.4, share=1), decimals_for(16.0, 6)
    (3, 1, 1, 4)
    """
    if not extent > 0 or not math.isfinite(extent):
        return FALLBACK_DECIMALS if precision is None else precision
    if precision is not None:
        return max(0, precision - 1 - math.floor(math.log10(extent)))
    from .sample import DEFAULT_TOLERANCE

    step = math.sqrt(2) * share * DEFAULT_TOLERANCE * extent
    return max(0, math.ceil(-math.log10(step) - 1e-12))


def path_d(polygons, decimals: int) -> str:
    """``d`` for closed polygons (each ``(n, 2)``): one frame of :func:`path_ds`."""
    return path_ds([np.asarray(P, dtype=np.float64)[None] for P in polygons], decimals)[0]


def path_ds(subpaths, decimals: int) -> list[str]:
    """``d`` of every frame: ``subpaths[i]`` is ``(T, n_i, 2)``; one string per frame.

    Mostly relative coordinates: each polygon is ``M`` (its first vertex), then
    ``l`` and the moves to the next vertices, every :data:`RELATIVE_RUN`-th
    vertex again absolute (``L``), then ``z``; numbers in the fewest characters
    (:mod:`io_svg.numbers`). The moves are differences of the vertices rounded
    to ``decimals`` (as integers), so the written vertices are the rounded ones
    exactly, with no drift along the polygon. A frame in
    which rounding could change what touches what (:func:`safe_decimals`) is
    written with more decimals. Every frame has the same commands, so SMIL
    interpolates between them (moves interpolate as the vertices do).

    >>> path_ds([np.array([[[0, 0], [1.5, 0], [1.5, 2]]])], 1)
    ['M0 0l1.5 0 0 2z']
    """
    from .numbers import compact_rows, compact_text

    arrays = [np.asarray(F, dtype=np.float64) for F in subpaths]
    if not arrays:
        return []
    for F in arrays:
        if not np.isfinite(F).all():
            raise ValueError("path data needs finite coordinates")
    T = arrays[0].shape[0]
    dec = safe_decimals(arrays, decimals)
    prefix = np.concatenate([_marks(F.shape[1])[0] for F in arrays])
    suffix = np.concatenate([_marks(F.shape[1])[1] for F in arrays])
    out: list = [None] * T
    for D in distinct(dec).tolist():
        frames = np.flatnonzero(dec == D)
        moves = _moves(arrays, frames, D)
        texts = None if moves.dtype == object else compact_rows(moves, D, prefix, suffix)
        if texts is None:  # beyond exact integers: Python integers, one frame at a time
            texts = [compact_text(row, D, prefix, suffix) for row in moves]
        for f, text in zip(frames.tolist(), texts):
            out[f] = text
    return out


#: Decimals added at most, one at a time, to a frame whose rounding is not safe.
MAX_EXTRA_DECIMALS = 9
#: Vertices (over all frames) up to which the rounding of every frame is checked; a
#: bigger job is written with :data:`UNCHECKED_EXTRA` more decimals instead, unchecked.
MAX_CHECKED_VERTICES = 2_000_000
UNCHECKED_EXTRA = 3
#: Frame vertices of a job above which :func:`safe_decimals` tries the block bounds before the
#: vertex bounds: below, both are a few dozen array passes of a few microseconds each, and the
#: vertex bounds alone cost about what the block bounds do (and leave the grid less to do).
BLOCK_BOUNDS_VERTICES = 1 << 15


def safe_decimals(arrays, decimals: int) -> np.ndarray:
    """(T,) decimals per frame of the closed polygons ``arrays`` (each (T, n_i, 2)).

    Rounding to d decimals moves every vertex by at most r = sqrt(2)/2 10^-d, and
    every point of an edge by no more (along the straight path from the exact
    to the rounded polygons). If every vertex is farther than 2r from every edge
    not ending at it, in all polygons of the frame together, no vertex meets an
    edge along the way: the rounded frame has the same crossings, the same
    nesting and no new zero-length edge or fold. A frame where some vertex is
    nearer gets one more decimal until it is safe (at most
    :data:`MAX_EXTRA_DECIMALS`).

    Most frames are decided at once for every step by bounds on their clearance:
    in a job of more than :data:`BLOCK_BOUNDS_VERTICES` frame vertices the block
    bounds first (:func:`io_svg.clearance.block_clearance`, which decide smooth
    frames whole), then per vertex (:func:`io_svg.vertex_clearance.vertex_clearance`)
    on the frames they leave open; in a smaller one (a morph of two icons, whose
    sharp corners leave most frames open to the block bounds) the vertex bounds
    alone. Each other frame is decided from the step the bounds leave open on by
    its least vertex-edge gap (``g``): it is near for 2r exactly when ``g < (2r)**2``,
    ``g`` found by one grid (:func:`_least_gaps`) of the vertices and edges the
    bounds do not clear, every such frame side by side, the same exact test for
    every step.
    """
    T = arrays[0].shape[0]
    dec = np.full(T, decimals, dtype=np.int64)
    total = sum(F.shape[1] for F in arrays)
    if T * total > MAX_CHECKED_VERTICES:
        return dec + UNCHECKED_EXTRA
    from .clearance import block_clearance
    from .vertex_clearance import vertex_clearance

    reach = [math.sqrt(2) * 10.0 ** -(decimals + extra) for extra in range(MAX_EXTRA_DECIMALS + 1)]  # 2r
    by_blocks = T * total > BLOCK_BOUNDS_VERTICES
    if by_blocks:
        safe, unsafe, block_safe, block_sizes = block_clearance(arrays)
    else:  # reach[0], the largest step, bounds every step's pairs
        safe, unsafe, vertex_safe = vertex_clearance(arrays, reach[0])
    todo = np.arange(T)
    opened, since = [], []  # frames the bounds leave open, and the step from which
    for extra, r in enumerate(reach):
        near = unsafe[todo] < r * r
        open_ = ~near & ~(safe[todo] >= r)
        if open_.any():
            opened.append(todo[open_])
            since.append(np.full(int(open_.sum()), extra))
        todo = todo[near]
        if not todo.size or extra == MAX_EXTRA_DECIMALS:
            break
        dec[todo] += 1
    if opened:
        frames, since = np.concatenate(opened), np.concatenate(since)
        order = np.argsort(frames)
        frames, since = frames[order], since[order]
        r_open = np.asarray(reach)[since]
        if by_blocks:
            keep = np.repeat(block_safe[frames] < r_open[:, None], block_sizes, axis=1)  # blocks not cleared
            if keep.any():  # of those, the vertices whose own bounds do not clear them either
                keep &= vertex_clearance([F[frames] for F in arrays], float(r_open.max()))[2] < r_open[:, None]
        else:
            keep = vertex_safe[frames] < r_open[:, None]  # the vertices whose bounds do not clear them
        gaps = _least_gaps(arrays, frames, float(r_open.max()), keep)
        # One more decimal for each step from `since` on (all but the last) at which the frame is near.
        steps = np.asarray(reach[:-1])
        dec[frames] += ((gaps[:, None] < steps * steps) & (np.arange(len(steps)) >= since[:, None])).sum(axis=1)
    return dec


def _least_gaps(arrays, frames: np.ndarray, reach: float, keep: np.ndarray | None = None) -> np.ndarray:
    """(k,) per frame of ``frames``: the least squared distance from a vertex to an edge not
    ending at it, among those within ``reach`` (inf if there is none).

    ``keep`` (k, N) limits the vertices and the edges (edge i from vertex i) to the
    ones it marks. A uniform grid (cells about an edge long): each vertex in its
    cell, each edge in the cells its box (grown by ``reach``) covers; the pairs
    that share a cell get the exact point-segment distance. All in arrays,
    O(vertices + covered cells) and a sort of the vertices. Frames go in blocks of about
    :data:`~morphcore.tolerances.GAP_CHUNK_VERTICES` such vertices (one grid each), so the
    temporaries stay bounded; each frame's pairs within ``reach`` are the same in any block.
    """
    k = frames.size
    out = np.full(k, np.inf)
    if not k:
        return out
    kept = np.full(k, sum(F.shape[1] for F in arrays)) if keep is None else keep.sum(axis=1)
    cuts = np.flatnonzero(np.diff(np.cumsum(kept) // GAP_CHUNK_VERTICES)) + 1
    if cuts.size:
        parts = np.split(np.arange(k), cuts)
        return np.concatenate([_least_gaps(arrays, frames[i], reach, None if keep is None else keep[i])
                               for i in parts])
    V = np.concatenate([F[frames] for F in arrays], axis=1) if len(arrays) > 1 else arrays[0][frames]
    N = V.shape[1]
    offs = np.cumsum([0] + [F.shape[1] for F in arrays])
    nxt = ring_neighbours(np.diff(offs))[0]
    if keep is None:
        sel = np.arange(k * N)
    else:
        sel = np.flatnonzero(keep)
        if not sel.size:
            return out
    frame = sel // N
    own = sel - frame * N  # the vertex (and edge) index in its frame
    A = V.reshape(-1, 2)[sel]
    B = V[frame, nxt[own]]
    Ax, Ay, Bx, By = A[:, 0], A[:, 1], B[:, 0], B[:, 1]
    lox, loy = Ax.min() - 2 * reach, Ay.min() - 2 * reach
    span = max(Ax.max() + 2 * reach - lox, Ay.max() + 2 * reach - loy)
    h = max(median(np.hypot(Bx - Ax, By - Ay)), reach, span * 1e-9)
    lo = (np.minimum(Ax, Bx) - reach - lox, np.minimum(Ay, By) - reach - loy)
    hi = (np.maximum(Ax, Bx) + reach - lox, np.maximum(Ay, By) + reach - loy)
    M = sel.size
    while True:
        ny = int(math.floor((Ay.max() + 2 * reach - loy) / h)) + 3
        nx = int(math.floor((Ax.max() + 2 * reach - lox) / h)) + 3
        e0x, e0y = np.floor(lo[0] / h).astype(np.int64), np.floor(lo[1] / h).astype(np.int64)
        wx = np.floor(hi[0] / h).astype(np.int64) - e0x + 1
        wy = np.floor(hi[1] / h).astype(np.int64) - e0y + 1
        covered = wx * wy
        cells = int(covered.sum())
        if cells <= 64 * M + 1024:
            break
        h *= 2  # long edges cover too many cells: coarser cells
    vkey = (frame * nx + np.floor((Ax - lox) / h).astype(np.int64)) * ny + np.floor((Ay - loy) / h).astype(np.int64)
    eid = np.repeat(np.arange(M), covered)  # edge of each covered cell, in order
    local = np.arange(cells) - np.repeat(np.cumsum(covered) - covered, covered)
    ekey = np.repeat((frame * nx + e0x) * ny + e0y, covered)
    wide = covered[eid] > 1
    w = wx[eid[wide]]
    ekey[wide] += (local[wide] % w) * ny + local[wide] // w
    # The vertices by cell, in a hash table of their keys (a pair needs equal keys, checked).
    size = 1 << max(4, (4 * M).bit_length())
    hv = vkey & (size - 1)
    order = np.argsort(hv, kind="stable")
    count = np.bincount(hv, minlength=size)
    first = np.cumsum(count) - count
    he = ekey & (size - 1)
    hits = count[he]
    run = (np.cumsum(hits) - hits) // GAP_CHUNK_PAIRS  # cells in runs of about that many candidate pairs
    cuts = np.concatenate([[0], np.flatnonzero(np.diff(run)) + 1, [cells]])
    for c0, c1 in zip(cuts[:-1].tolist(), cuts[1:].tolist()):
        h_ = hits[c0:c1]
        cell = c0 + np.repeat(np.arange(c1 - c0), h_)
        pv = order[np.repeat(first[he[c0:c1]] - np.cumsum(h_) + h_, h_) + np.arange(cell.size)]
        pe = eid[cell]
        ok = vkey[pv] == ekey[cell]
        ov, oe = own[pv], own[pe]
        ok &= (ov != oe) & (ov != nxt[oe])
        pv, pe = pv[ok], pe[ok]
        a, d, p = A[pe], B[pe] - A[pe], A[pv]
        dd = np.einsum("ij,ij->i", d, d)
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.clip(np.where(dd > 0, np.einsum("ij,ij->i", p - a, d) / dd, 0.0), 0.0, 1.0)
        gap = p - a - t[:, None] * d
        gap2 = np.einsum("ij,ij->i", gap, gap)
        if gap2.size:  # pairs in the order of their edges, so of their frames
            f = frame[pe]
            starts = np.flatnonzero(np.concatenate([[True], f[1:] != f[:-1]]))
            f = f[starts]
            out[f] = np.minimum(out[f], np.minimum.reduceat(gap2, starts))
    return out


def _moves(arrays, frames, D: int):
    """The numbers of every polygon's ``M x y l dx dy ... L x y l ... z`` as integers in units of
    10^-D, one row per frame (see :func:`_marks`): int64, or Python integers (dtype object)
    when some is not exact in an int64 array (:func:`io_svg.numbers.rounded_ints`).
    """
    from .numbers import rounded_ints

    every = frames.size == arrays[0].shape[0]  # all frames, in order: no copy
    rows = []
    for F in arrays:
        K = rounded_ints(F if every else F[frames], D)
        out = np.empty_like(K)
        np.subtract(K[:, 1:], K[:, :-1], out=out[:, 1:])
        out[:, ::RELATIVE_RUN] = K[:, ::RELATIVE_RUN]  # these are written absolute
        rows.append(out.reshape(len(frames), -1))
    return rows[0] if len(rows) == 1 else np.concatenate(rows, axis=1)


#: Vertices per run of relative moves: every RELATIVE_RUN-th vertex is written absolute
#: (``L x y``), so that a renderer that adds moves in fixed point (cairo, 1/256 pixel)
#: drifts over at most this many of them (an eighth of a pixel).
RELATIVE_RUN = 64


@functools.lru_cache(maxsize=64)
def _marks(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Bytes before and after each of the 2n numbers of a polygon: ``Mx yldx dy ... Lx yldx dy ... z``."""
    prefix = np.zeros(2 * n, dtype=np.uint8)
    j = np.arange(n)
    prefix[0::2][j % RELATIVE_RUN == 0] = ord("L")
    prefix[0::2][j % RELATIVE_RUN == 1] = ord("l")
    prefix[0] = ord("M")
    suffix = np.zeros(2 * n, dtype=np.uint8)
    suffix[-1] = ord("z")
    return prefix, suffix


def view_box(shapes: list[ShapeFrames], margin: float = 0.02) -> tuple[float, float, float, float]:
    """(x, y, width, height) covering every frame of every shape, plus a margin;
    the shapes' own ``box`` (the source's frame) when they carry one."""
    for shape in shapes:
        if getattr(shape, "box", None) is not None:
            return shape.box
    lo = np.array([np.inf, np.inf])
    hi = -lo
    for shape in shapes:
        for F in shape.subpaths:
            F = np.asarray(F)
            x, y = F[..., 0], F[..., 1]  # planes apart: a reduction over an axis of two is slow
            lo = np.minimum(lo, [x.min(), y.min()])
            hi = np.maximum(hi, [x.max(), y.max()])
    size = hi - lo
    pad = margin * max(size.max(), 1e-12)
    width = max(float(size[0] + 2 * pad), 1e-12)
    height = max(float(size[1] + 2 * pad), 1e-12)
    return float(lo[0] - pad), float(lo[1] - pad), width, height


def units(box, precision: int | None = DEFAULT_PRECISION, *, exact_curves: bool = False) -> tuple[float, int]:
    """(scale, decimals) of the numbers written for a drawing in ``box``.

    In the source's frame (an :class:`io_svg.fit.OutputBox`) coordinates are
    the source's, with :func:`decimals_for` decimals (``exact_curves``: a
    drawing of exact curves only, which may round to the whole tolerance). Exact
    curves (B-splines) in a frame regmorph chose itself (a plain tuple:
    :func:`view_box` of the frames) are written in units of the rounding step
    instead: everything is scaled by 10^decimals and written as integers (no
    decimal points), the viewBox with it, so the drawing looks the same at the
    same width and height. Polygons keep the input's units (blend output is
    read back in them).
    """
    dec = decimals_for(max(box[2], box[3]), precision, share=1.0 if exact_curves else POLYGON_ROUNDING_SHARE)
    if hasattr(box, "preserve_aspect_ratio") or dec == 0 or not exact_curves:
        return 1.0, dec
    return 10.0 ** dec, 0


def _exact_curves(shapes) -> bool:
    """Every shape draws exact curves of its own (B-spline pieces), none a sampled polygon."""
    return bool(shapes) and all(s.draw is not None for s in shapes)


def scaled(shapes: list[ShapeFrames], box, scale: float):
    """``shapes`` and ``box`` in units ``1 / scale`` of the original ones (lengths too: stroke widths)."""
    if scale == 1.0:
        return shapes, box
    import dataclasses

    def length(value):
        return f"{float(value) * scale:.6g}"

    out = []
    for shape in shapes:
        style = dict(shape.style)
        if style.get("stroke-width") is not None:
            style["stroke-width"] = length(style["stroke-width"])
        values = dict(shape.values or {}) or None
        if values and "stroke-width" in values:
            values["stroke-width"] = [length(v) for v in values["stroke-width"]]
        out.append(dataclasses.replace(shape, subpaths=[np.asarray(F) * scale for F in shape.subpaths],
                                       style=style, values=values))
    return out, tuple(float(v) * scale for v in box)


def _drawing(box, decimals):
    x, y, w, h = box
    if hasattr(box, "preserve_aspect_ratio"):  # the source's frame (io_svg.fit.OutputBox), as written
        g = "{:.10g}".format
        extra = {"preserveAspectRatio": box.preserve_aspect_ratio} if box.preserve_aspect_ratio else {}
        dwg = Drawing(size=None, viewBox=f"{g(x)} {g(y)} {g(w)} {g(h)}", profile="full", debug=False,
                               **extra)
        if box.width is not None:
            dwg["width"] = box.width
        if box.height is not None:
            dwg["height"] = box.height
        return dwg
    f = f"{{:.{decimals}f}}".format
    k = DISPLAY_SIZE / max(w, h)
    dwg = Drawing(
        size=(f"{w * k:.0f}", f"{h * k:.0f}"), viewBox=f"{f(x)} {f(y)} {f(w)} {f(h)}",
        profile="full", debug=False,
    )
    return dwg


def _times_list(times: np.ndarray) -> str:
    return ";".join(f"{t:.6f}".rstrip("0").rstrip(".") if t else "0" for t in times)


def animated_svg(
    shapes: list[ShapeFrames],
    times: np.ndarray,
    *,
    duration: float = 2.0,
    repeat: str = "indefinite",
    precision: int | None = DEFAULT_PRECISION,
    key_splines: str | None = None,
    box: tuple[float, float, float, float] | None = None,
) -> str:
    """An SVG document whose paths step through their frames with SMIL ``<animate>``.

    ``times`` (T,) in [0, 1] become ``keyTimes`` (left out when they are evenly
    spaced and the animation is linear: SMIL then spaces the values so itself);
    ``duration`` is in seconds.
    With ``key_splines`` (one spline per interval) the animation eases with
    ``calcMode="spline"``. ``box`` overrides the viewBox computed from the frames
    (the streaming writer, :mod:`io_svg.stream`, knows it before the frames).
    """
    box = view_box(shapes) if box is None else box
    scale, dec = units(box, precision, exact_curves=_exact_curves(shapes))
    shapes, box = scaled(shapes, box, scale)
    dwg = _drawing(box, dec)
    times = np.asarray(times)
    key_times = _times_list(times)
    # Linear animation with evenly spaced values: SMIL spaces them so without keyTimes.
    timing = {} if not key_splines and key_times == _times_list(np.linspace(0.0, 1.0, len(times))) \
        else {"keyTimes": key_times}
    raw: list = []  # every frame's d: put in after serialising (see _svg_text)
    for shape in shapes:
        ds = shape.ds(dec)
        path = dwg.path(d=ds[0], **_style_attrs(shape.style))
        if shape.id:
            path["id"] = shape.id
        anim = dict(attributeName="d", values=_raw_value(ds, raw), **timing,
                    dur=f"{duration:g}s", repeatCount=repeat, fill="freeze")
        if key_splines:
            anim.update(calcMode="spline", keySplines=key_splines)
        path.add(dwg.animate(**anim))
        if shape.fill_values:
            path.add(dwg.animate(attributeName="fill", values=";".join(shape.fill_values),
                                 **timing, dur=f"{duration:g}s", repeatCount=repeat,
                                 fill="freeze"))
        for name, vals in (shape.values or {}).items():  # the layer's paint, animated
            path.add(dwg.animate(attributeName=name, values=";".join(vals), **timing,
                                 dur=f"{duration:g}s", repeatCount=repeat, fill="freeze"))
        dwg.add(path)
    return _svg_text(dwg, raw)


#: What the drawing writes that these documents do not use (no links, no events, no defs).
_UNUSED = (' baseProfile="full"', ' xmlns:ev="http://www.w3.org/2001/xml-events"',
           ' xmlns:xlink="http://www.w3.org/1999/xlink"', '<defs />')


def _trimmed(text: str) -> str:
    """``text`` without what it does not use, in the root's start tag and the empty defs after it."""
    head = text.index(">") + len("<defs />") + 1
    top = text[:head]
    for unused in _UNUSED:
        top = top.replace(unused, "")
    return top + text[head:]


#: Placeholder of the i-th raw attribute value in the serialised document.
_RAW = "regmorph-raw-{}-value"
_RAW_SPLIT = re.compile(r"regmorph-raw-(\d+)-value")


def _raw_value(texts: list[str], raw: list) -> str:
    """The value ``";".join(texts)``, or a placeholder for it (``texts`` kept in ``raw``)
    when it needs no XML escaping."""
    if any(c in t for t in texts for c in '&<>"\n\r\t'):
        return ";".join(texts)
    raw.append(texts)
    return _RAW.format(len(raw) - 1)


def _svg_text(dwg, raw: list = ()) -> str:
    """The document as text, each placeholder i replaced by ``";".join(raw[i])``.

    Megabytes of frames would otherwise go through the drawing's ``tostring``
    (UTF-8 encoded and decoded back), ElementTree's escaping and string
    buffer, and a join of their own; they need no escaping, so they are
    spliced into the small serialised document, all in one join.
    """
    from xml.etree import ElementTree

    text = _trimmed(ElementTree.tostring(dwg.get_xml(), encoding="unicode"))
    if not raw:
        return text + "\n"
    parts = _RAW_SPLIT.split(text)
    out = []
    for k, part in enumerate(parts):
        if k % 2 == 0:
            out.append(part)
            continue
        texts = raw[int(part)]
        sep = [";"] * (2 * len(texts) - 1)
        sep[::2] = texts
        out.extend(sep)
    out.append("\n")
    return "".join(out)


def static_svg(shapes: list[ShapeFrames], frame: int, *, box=None,
               precision: int | None = DEFAULT_PRECISION) -> str:
    """One frame of every shape as a static SVG (for frame sequences)."""
    box = view_box(shapes) if box is None else box
    scale, dec = units(box, precision, exact_curves=_exact_curves(shapes))
    shapes, box = scaled(shapes, box, scale)
    dwg = _drawing(box, dec)
    for shape in shapes:
        style = dict(shape.style)
        if shape.fill_values:
            style["fill"] = shape.fill_values[frame]
        for name, vals in (shape.values or {}).items():
            style[name] = vals[frame]
        path = dwg.path(d=shape.d(frame, dec), **_style_attrs(style))
        if shape.id:
            path["id"] = shape.id
        dwg.add(path)
    return _trimmed(dwg.tostring()) + "\n"


def _style_attrs(style: dict) -> dict:
    """SVG presentation attributes as svgwrite keyword arguments (- becomes _)."""
    out = {}
    for key, value in style.items():
        if value is None:
            continue
        out[key.replace("-", "_")] = str(value)
    return out
