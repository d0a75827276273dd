"""The box: where the target is drawn relative to the source, and the output's frame.

The output is drawn in the source's viewBox with the source's width and
height, so that it can replace the source icon. The target is mapped into
the source's coordinates first (``fit``):

- ``viewbox`` (default): the target's viewBox onto the source's, as SVG's
  default ``preserveAspectRatio="xMidYMid meet"`` would (uniform scale, centred);
- ``bbox``: the target drawing's bounding box onto the source drawing's,
  aspect kept, centred;
- ``none``: document units as they are.

A document without a viewBox uses ``0 0 width height``; with neither (on
either side), ``viewbox`` keeps document units, as a browser would draw both.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from svgpathtools import Arc, Path

from .outline import Outline

__all__ = ["FIT_MODES", "Fit", "OutputBox", "fit_target", "output_box", "drawing_bounds"]

FIT_MODES = ("viewbox", "bbox", "none")
#: Smallest size of a placed drawing relative to its coordinates: below it float64 keeps
#: fewer than about 7 of the drawing's digits, and far below, its points coincide.
MIN_RELATIVE_SIZE = 1e-9


@dataclass(frozen=True)
class Fit:
    """How the target was placed: ``mode``, the 3x3 ``matrix`` applied to its
    coordinates, and the two rectangles it maps (x, y, width, height)."""

    mode: str
    matrix: np.ndarray
    source_box: tuple[float, float, float, float] | None
    target_box: tuple[float, float, float, float] | None

    def as_report(self) -> dict:
        M = self.matrix
        return {"mode": self.mode, "scale": float(M[0, 0]), "translate": [float(M[0, 2]), float(M[1, 2])],
                "source_box": None if self.source_box is None else [float(v) for v in self.source_box],
                "target_box": None if self.target_box is None else [float(v) for v in self.target_box]}


class OutputBox(tuple):
    """An output viewBox (x, y, width, height) that also carries the root's
    ``width``/``height`` attributes as written (None: left out) and its
    ``preserveAspectRatio``."""

    width: str | None
    height: str | None
    preserve_aspect_ratio: str | None

    def __new__(cls, box, width=None, height=None, preserve_aspect_ratio=None):
        self = super().__new__(cls, tuple(float(v) for v in box))
        self.width, self.height, self.preserve_aspect_ratio = width, height, preserve_aspect_ratio
        return self


def drawing_bounds(shape) -> tuple[float, float, float, float]:
    """(x, y, width, height) of every subpath of ``shape`` (document coordinates)."""
    lo = np.array([np.inf, np.inf])
    hi = -lo
    for path in shape.subpaths:
        xmin, xmax, ymin, ymax = path.bbox()
        lo = np.minimum(lo, [xmin, ymin])
        hi = np.maximum(hi, [xmax, ymax])
    return float(lo[0]), float(lo[1]), float(hi[0] - lo[0]), float(hi[1] - lo[1])


def _meet(src, tgt) -> np.ndarray:
    """Uniform scale and translation putting rectangle ``tgt`` centred inside ``src``."""
    sx = src[2] / tgt[2] if tgt[2] > 0 else np.inf
    sy = src[3] / tgt[3] if tgt[3] > 0 else np.inf
    s = min(sx, sy)
    if not np.isfinite(s) or s <= 0:
        s = 1.0
    tx = src[0] + (src[2] - s * tgt[2]) / 2 - s * tgt[0]
    ty = src[1] + (src[3] - s * tgt[3]) / 2 - s * tgt[1]
    return np.array([[s, 0.0, tx], [0.0, s, ty], [0.0, 0.0, 1.0]])


def fit_target(shape0, shape1, mode: str = "viewbox"):
    """(target shape mapped into the source's coordinates, :class:`Fit`)."""
    if mode not in FIT_MODES:
        from morphcore.errors import InputError

        raise InputError(f"{mode!r} is not a valid fit option, must be one of {', '.join(FIT_MODES)}")
    src = tgt = None
    if mode == "viewbox":
        src, tgt = shape0.document.user_box(), shape1.document.user_box()
        if src is None or tgt is None:  # no viewBox nor size: user units are px, as in a browser
            src = tgt = None
            mode = "none"
    if mode == "bbox":
        src, tgt = drawing_bounds(shape0), drawing_bounds(shape1)
    with np.errstate(all="ignore"):
        M = np.eye(3) if mode == "none" else _meet(src, tgt)
    _check_placed(shape1, M, mode, tgt if mode == "bbox" else None)
    fit = Fit(mode, M, src, tgt)
    if np.allclose(M, np.eye(3), rtol=0, atol=0):
        return shape1, fit
    return transform_shape(shape1, M), fit


def _check_placed(shape1, M: np.ndarray, mode: str, bounds=None) -> None:
    """LimitError when the fit puts the target where coordinates lose their precision.
    ``bounds``: ``drawing_bounds(shape1)``, when the fit computed it already."""
    from morphcore.errors import LimitError
    from morphcore.polygon import COORDINATE_LIMIT

    if bounds is None and _clearly_placed(shape1, M, COORDINATE_LIMIT):
        return
    x, y, w, h = drawing_bounds(shape1) if bounds is None else bounds
    with np.errstate(all="ignore"):
        corners = M @ np.array([[x, x + w], [y, y + h], [1.0, 1.0]])
        size = float(M[0, 0]) * max(w, h)
    big = float(np.max(np.abs(corners[:2])))
    if np.all(np.isfinite(M)) and big <= COORDINATE_LIMIT and 1 / COORDINATE_LIMIT <= size < big * MIN_RELATIVE_SIZE:
        raise LimitError(f"--fit {mode} puts the drawing {size:.3g} units across at coordinates up to {big:.3g}, "
                         f"where its points lose their precision (a drawing needs to be at least "
                         f"{MIN_RELATIVE_SIZE:g} of its coordinates across): check the viewBox, or use --fit bbox",
                         source=shape1.source)
    if not (np.all(np.isfinite(M)) and big <= COORDINATE_LIMIT and size >= 1 / COORDINATE_LIMIT):
        raise LimitError(f"--fit {mode} puts the drawing at coordinates up to {big:.3g} and {size:.3g} "
                         f"units across; regmorph needs sizes and coordinates between "
                         f"{1 / COORDINATE_LIMIT:g} and {COORDINATE_LIMIT:g}: check the viewBox, "
                         f"or use --fit bbox", source=shape1.source)


def _clearly_placed(shape1, M: np.ndarray, limit: float) -> bool:
    """True when :func:`_check_placed` passes for sure, from two boxes cheaper than the
    exact one: the box of the segments' control points (and of each arc's whole
    ellipse), which holds the drawing, and the box of their end points, which
    the drawing's holds. False: the exact test decides."""
    diagonal = M[0, 1] == 0 and M[1, 0] == 0 and M[1, 1] == M[0, 0] and M[2, 0] == 0 and M[2, 1] == 0 \
        and M[2, 2] == 1  # a uniform scale and a translation, as _meet makes
    if not (diagonal and np.all(np.isfinite(M))):
        return False
    outer, ends = [], []
    for path in shape1.subpaths:
        for seg in path:
            if isinstance(seg, Arc):
                r = max(abs(seg.radius.real), abs(seg.radius.imag))
                outer += [seg.center - r - r * 1j, seg.center + r + r * 1j]
                ends += [seg.start, seg.end]
            else:
                points = seg.bpoints()
                outer += points
                ends += (points[0], points[-1])
    if not ends:
        return False
    with np.errstate(all="ignore"):
        z, e = np.array(outer), np.array(ends)
        s, t = float(M[0, 0]), complex(M[0, 2], M[1, 2])
        corners = z * s + t
        big = max(float(np.abs(corners.real).max()), float(np.abs(corners.imag).max()))
        size = s * max(float(np.ptp(e.real)), float(np.ptp(e.imag)))
    return bool(big <= limit and size >= 1 / limit and size >= big * MIN_RELATIVE_SIZE)


def _map_segment(seg, s: float, t: complex):
    if isinstance(seg, Arc):
        return Arc(seg.start * s + t, seg.radius * s, seg.rotation, seg.large_arc, seg.sweep, seg.end * s + t)
    return type(seg)(*[z * s + t for z in seg.bpoints()])


def transform_shape(shape, M: np.ndarray):
    """``shape`` under the uniform scale + translation ``M`` (subpaths, outlines, layers, anchors)."""
    s, t = float(M[0, 0]), complex(M[0, 2], M[1, 2])
    mapped: dict[int, Outline] = {}

    def outline(o: Outline) -> Outline:
        if id(o) not in mapped:
            mapped[id(o)] = Outline([_map_segment(seg, s, t) for seg in o.path], o.closed, o.origin, o.label,
                                    M @ o.ctm, o.index, o.notes)
        return mapped[id(o)]

    layers = [replace(layer, outlines=[outline(o) for o in layer.outlines], oriented=[outline(o) for o in layer.oriented],
                      paint=replace(layer.paint, stroke_width=layer.paint.stroke_width * abs(s)))
              for layer in shape.layers]
    outlines = [outline(o) for o in shape.outlines]
    subpaths = [o.as_path() for o in outlines] if outlines else \
        [Path(*[_map_segment(seg, s, t) for seg in p]) for p in shape.subpaths]
    anchors = [replace(a, point=(M @ np.array([a.point[0], a.point[1], 1.0]))[:2]) for a in shape.anchors]
    return replace(shape, subpaths=subpaths, outlines=outlines, layers=layers, anchors=anchors)


def output_box(shape0) -> OutputBox | None:
    """The output's frame: the source's viewBox (or 0 0 width height) and its size attributes."""
    doc = shape0.document
    box = doc.user_box()
    if box is None:
        return None
    return OutputBox(box, doc.width_text, doc.height_text, doc.preserve_aspect_ratio)
