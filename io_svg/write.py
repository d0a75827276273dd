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
from .svgtree import Drawing  # svgwrite-identical output without its import (io_svg.svgtree)

__all__ = [
    "DEFAULT_PRECISION",
    "ShapeFrames",
    "decimals_for",
    "path_d",
    "path_ds",
    "view_box",
    "animated_svg",
    "static_svg",
]

#: Significant digits of the drawing's size kept in every coordinate.
DEFAULT_PRECISION = 6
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


def decimals_for(extent: float, precision: int = DEFAULT_PRECISION) -> int:
    """Decimals that keep ``precision`` significant digits of ``extent``."""
    if not extent > 0 or not math.isfinite(extent):
        return precision
    return max(0, precision - 1 - math.floor(math.log10(extent)))


def _fmt(values: np.ndarray, decimals: int) -> list[str]:
    """Format numbers with fixed decimals, normalising -0 to 0."""
    r = np.round(values, decimals) + 0.0  # + 0.0 turns -0.0 into 0.0
    f = f"{{:.{decimals}f}}".format
    return [f(v) for v in r.tolist()]


def path_d(polygons, decimals: int) -> str:
    """``d`` for closed polygons (each ``(n, 2)``): ``M x y L x y ... Z`` per polygon."""
    return path_ds([np.asarray(P)[None] for P in polygons], decimals)[0]


def path_ds(subpaths, decimals: int) -> list[str]:
    """``d`` of every frame: ``subpaths[i]`` is ``(T, n_i, 2)``; one string per frame.

    The same text as :func:`path_d` frame by frame (fixed decimals, -0 as 0, a
    polygon whose neighbours would round onto each other written with more
    decimals), formatted for all frames at once (:mod:`io_svg.numbers`).
    """
    from .numbers import coincident_neighbours, fixed_rows

    arrays = [np.asarray(F, dtype=np.float64) for F in subpaths]
    T = arrays[0].shape[0] if arrays else 0
    # A polygon far smaller than the drawing (a subpath shrunk to a point by
    # --unpaired shrink) can have neighbours that round onto each other: a
    # zero-length edge in the file. Frames with such a polygon are written
    # polygon by polygon, that one with more decimals.
    slow = np.zeros(T, dtype=bool)
    for F in arrays:
        if F.shape[1] < 2:
            slow[:] = True
            break
        slow |= coincident_neighbours(F, decimals)
    out = [None] * T
    fast = np.flatnonzero(~slow)
    if fast.size:
        rows = [F.reshape(T, -1) if fast.size == T else F[fast].reshape(fast.size, -1) for F in arrays]
        values = rows[0] if len(rows) == 1 else np.concatenate(rows, axis=1)  # no copy for one polygon
        prefix = np.concatenate([_marks(F.shape[1])[0] for F in arrays])
        suffix = np.concatenate([_marks(F.shape[1])[1] for F in arrays])
        texts = fixed_rows(values, decimals, prefix, suffix)
        if texts is None:  # non-finite or huge numbers: one by one
            slow[:] = True
        else:
            for f, text in zip(fast.tolist(), texts):
                out[f] = text
    for f in np.flatnonzero(slow).tolist():
        out[f] = "".join(_polygon_d(F[f], decimals) for F in arrays)
    return out


@functools.lru_cache(maxsize=64)
def _marks(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Bytes before and after each of the 2n numbers of a polygon: ``Mx yLx y ... x yZ``."""
    prefix = np.zeros(2 * n, dtype=np.uint8)
    prefix[0] = ord("M")
    suffix = np.full(2 * n, ord(" "), dtype=np.uint8)
    suffix[1] = ord("L")
    suffix[-1] = ord("Z")
    return prefix, suffix


def _polygon_d(P: np.ndarray, decimals: int) -> str:
    """One polygon's ``M ... Z`` number by number, with more decimals if neighbours coincide."""
    dec = decimals
    while dec < decimals + 9:
        R = np.round(P, dec)
        if not np.any(np.all(R == np.roll(R, -1, axis=0), axis=1)):
            break
        dec += 1
    # One %-format call per polygon (same text as _fmt: fixed decimals, -0 as 0).
    r = np.round(P.reshape(-1), dec) + 0.0
    return _polygon_template(len(P), dec) % tuple(r.tolist())


@functools.lru_cache(maxsize=64)
def _polygon_template(n: int, decimals: int) -> str:
    """``M%.Nf %.NfL%.Nf %.Nf ... Z`` for a polygon of ``n`` vertices."""
    pt = f"%.{decimals}f %.{decimals}f"
    return "M" + pt + "L" + " ".join([pt] * (n - 1)) + "Z"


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
    precision: int = DEFAULT_PRECISION,
    key_splines: str | None = None,
    box: tuple[float, float, float, float] | None = None,
) -> str:
    """An SVG document whose paths step through their frames with SMIL ``<animate>``.

    ``times`` (T,) in [0, 1] become ``keyTimes``; ``duration`` is in seconds.
    With ``key_splines`` (one spline per interval) the animation eases with
    ``calcMode="spline"``. ``box`` overrides the viewBox computed from the frames
    (the streaming writer, :mod:`io_svg.stream`, knows it before the frames).
    """
    box = view_box(shapes) if box is None else box
    dec = decimals_for(max(box[2], box[3]), precision)
    dwg = _drawing(box, dec)
    key_times = _times_list(np.asarray(times))
    raw: list = []  # every frame's d: put in after serialising (see _svg_text)
    for shape in shapes:
        ds = shape.ds(dec)
        path = dwg.path(d=ds[0], **_style_attrs(shape.style))
        if shape.id:
            path["id"] = shape.id
        anim = dict(attributeName="d", values=_raw_value(ds, raw), keyTimes=key_times,
                    dur=f"{duration:g}s", repeatCount=repeat, fill="freeze")
        if key_splines:
            anim.update(calcMode="spline", keySplines=key_splines)
        path.add(dwg.animate(**anim))
        if shape.fill_values:
            path.add(dwg.animate(attributeName="fill", values=";".join(shape.fill_values),
                                 keyTimes=key_times, dur=f"{duration:g}s", repeatCount=repeat,
                                 fill="freeze"))
        for name, vals in (shape.values or {}).items():  # the layer's paint, animated
            path.add(dwg.animate(attributeName=name, values=";".join(vals), keyTimes=key_times,
                                 dur=f"{duration:g}s", repeatCount=repeat, fill="freeze"))
        dwg.add(path)
    return _svg_text(dwg, raw)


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

    text = ElementTree.tostring(dwg.get_xml(), encoding="unicode")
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
               precision: int = DEFAULT_PRECISION) -> str:
    """One frame of every shape as a static SVG (for frame sequences)."""
    box = view_box(shapes) if box is None else box
    dec = decimals_for(max(box[2], box[3]), precision)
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
    return dwg.tostring() + "\n"


def _style_attrs(style: dict) -> dict:
    """SVG presentation attributes as svgwrite keyword arguments (- becomes _)."""
    out = {}
    for key, value in style.items():
        if value is None:
            continue
        out[key.replace("-", "_")] = str(value)
    return out
