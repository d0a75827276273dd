"""Walk an SVG document the way a renderer draws it: every element in paint order.

The walk goes through groups, nested ``<svg>`` viewports and ``<use>``
references (``href`` or ``xlink:href``, to a ``<symbol>``, an ``<svg>`` or any
element, with the use's x/y), composing transforms (:mod:`io_svg.transform`)
and computing styles (:mod:`io_svg.styles`). It never descends into what is
not drawn directly (``<defs>``, ``<clipPath>``, ``<mask>``, ``<marker>``,
``<pattern>``, ``<symbol>`` except through a use, gradients, metadata, other
namespaces such as Inkscape's ``sodipodi:namedview``) nor below
``display="none"`` or zero opacity.

The result lists every shape element reached (visible or not, with its
paint), the visible elements regmorph cannot morph (text, images), the
``data-anchor`` markers, and notes for what it skipped.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from morphcore.errors import InputError, LimitError

from .styles import Paint, StyleSheet, cascade, paint_of
from .transform import IDENTITY, parse_transform, viewport_transform
from .units import length, viewbox

__all__ = ["SVG_NS", "XLINK_NS", "SHAPE_TAGS", "MAX_DEPTH", "MAX_INSTANCES", "Document", "Item", "Walk",
           "walk", "document_of", "local_name"]

SVG_NS = "http://www.w3.org/2000/svg"
XLINK_NS = "http://www.w3.org/1999/xlink"
#: Elements whose outline regmorph reads.
SHAPE_TAGS = ("path", "rect", "circle", "ellipse", "polygon", "polyline", "line")
#: Containers whose children are drawn.
_CONTAINERS = ("svg", "g", "a", "switch")
#: Drawn elements that are not outlines.
UNMORPHABLE = ("text", "image", "foreignObject")
#: Deepest element nesting (uses included) the walk follows.
MAX_DEPTH = 200
#: Most elements drawn through ``<use>`` in one document (nested uses multiply).
MAX_INSTANCES = 20_000


@dataclass(frozen=True)
class Document:
    """Size of the SVG document: ``viewbox`` (min-x, min-y, width, height) or None,
    ``width``/``height`` in px when given, ``preserve_aspect_ratio`` of the root;
    ``width_text``/``height_text`` are the root's attributes as written."""

    viewbox: tuple[float, float, float, float] | None
    width: float | None
    height: float | None
    preserve_aspect_ratio: str | None = None
    width_text: str | None = None
    height_text: str | None = None

    def size(self) -> tuple[float, float]:
        """Viewport size in px (falls back on the viewBox, then 100 x 100)."""
        vb = self.viewbox
        w = self.width if self.width else (vb[2] if vb else 100.0)
        h = self.height if self.height else (vb[3] if vb else 100.0)
        if self.width and not self.height and vb:
            h = w * vb[3] / vb[2]
        if self.height and not self.width and vb:
            w = h * vb[2] / vb[3]
        return float(w), float(h)

    def to_viewport(self) -> np.ndarray:
        """3x3 matrix from document (user) coordinates to viewport pixels."""
        w, h = self.size()
        return viewport_transform(self.viewbox, w, h, self.preserve_aspect_ratio)

    def user_box(self) -> tuple[float, float, float, float] | None:
        """The user-space rectangle the document shows: its viewBox, else 0 0 width height."""
        if self.viewbox is not None:
            return self.viewbox
        if self.width and self.height:
            return (0.0, 0.0, float(self.width), float(self.height))
        return None


@dataclass
class Item:
    """One element reached by the walk.

    ``label`` names it for messages (``<path id="a">`` or ``path #3``: the
    third ``<path>`` of the file); ``ctm`` maps its coordinates to the
    document's; ``ids`` holds the ids of the element and of every group or
    use it was reached through (for selection); ``visible`` is False when it
    draws nothing (no fill and no stroke, ``visibility="hidden"``).
    """

    elem: object
    tag: str
    label: str
    ctm: np.ndarray
    props: dict[str, str]
    viewport: tuple[float, float]
    paint: Paint
    ids: tuple[str, ...] = ()
    visible: bool = True


@dataclass
class Walk:
    """Everything :func:`walk` found, in paint order."""

    document: Document
    shapes: list[Item] = field(default_factory=list)
    unmorphable: list[Item] = field(default_factory=list)
    markers: list[Item] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    ids: list[str] = field(default_factory=list)


def local_name(tag: object) -> tuple[str, bool]:
    """(local name, is in the SVG namespace or none)."""
    if not isinstance(tag, str):  # comments, processing instructions
        return "", False
    if tag.startswith("{"):
        ns, _, name = tag[1:].partition("}")
        return name, ns == SVG_NS
    return tag, True


def document_of(root) -> Document:
    """The root's viewBox and size."""
    vb = viewbox(root.get("viewBox"), "<svg>")
    width = height = None
    try:
        width = length(root.get("width"), "<svg>", "width", vb[2] if vb else 100.0, None)
        height = length(root.get("height"), "<svg>", "height", vb[3] if vb else 100.0, None)
    except InputError:
        pass
    if width is not None and width <= 0:
        width = None
    if height is not None and height <= 0:
        height = None
    if root.get("width", "").strip().endswith("%"):
        width = None
    if root.get("height", "").strip().endswith("%"):
        height = None
    return Document(vb, width, height, root.get("preserveAspectRatio"),
                    root.get("width"), root.get("height"))


def _labels(root) -> dict[int, str]:
    """``path #k`` (k-th element of its tag in the file) or ``<path id="x">`` per element."""
    counters: dict[str, int] = {}
    out = {}
    for elem in root.iter():
        tag, ok = local_name(elem.tag)
        if not ok or not tag:
            continue
        counters[tag] = counters.get(tag, 0) + 1
        eid = elem.get("id")
        out[id(elem)] = f'<{tag} id="{eid}">' if eid else f"{tag} #{counters[tag]}"
    return out


def walk(root, name: str) -> Walk:
    """Walk the document ``root`` (file name ``name`` for errors)."""
    rtag, is_svg = local_name(root.tag)
    if rtag == "svg" and not is_svg:
        ns = root.tag[1:].partition("}")[0]
        raise InputError(f"the root <svg> element is in the namespace {ns!r}, not the SVG namespace "
                         f"'http://www.w3.org/2000/svg'; fix its xmlns", source=name)
    if rtag != "svg" or not is_svg:
        raise InputError(f"expected an <svg> root element, not <{rtag or root.tag}>", source=name)
    doc = document_of(root)
    out = Walk(doc)
    labels = _labels(root)
    by_id = {}
    for e in root.iter():
        eid = e.get("id") if isinstance(e.tag, str) else None
        if eid and eid not in by_id:
            by_id[eid] = e
            out.ids.append(eid)
    sheet = StyleSheet(root)
    instances = [0]

    def resolve_url(text: str) -> str:
        ref, _, fallback = text.strip()[4:].partition(")")
        target = by_id.get(ref.strip().strip("'\"").lstrip("#"))
        if target is not None:
            tag, _ = local_name(target.tag)
            if tag in ("linearGradient", "radialGradient"):
                for stop in target.iter():
                    if local_name(stop.tag)[0] == "stop":
                        colour = _style_value(stop.get("style"), "stop-color") or stop.get("stop-color")
                        return colour or "black"
            return "black"  # a pattern: drawn, in no single colour
        return fallback.strip() or "none"

    def visit(elem, ctm, props, vp, depth, ids, active) -> None:
        tag, ok = local_name(elem.tag)
        if not ok or tag in _NOT_DRAWN:
            return
        if depth > MAX_DEPTH:
            raise InputError(f"elements are nested more than {MAX_DEPTH} deep", source=name)
        label = labels.get(id(elem), tag)
        merged = cascade(props, elem, sheet)
        if merged["display"] == "none" or float(merged["opacity"]) <= 0:
            return
        with np.errstate(all="ignore"):
            here = ctm @ _element_transform(elem, label, vp, merged.get("transform-origin"))
        if not np.all(np.isfinite(here)):
            raise InputError(f"{label} has transforms whose product overflows to a NaN or infinite value")
        eid = elem.get("id")
        ids = (*ids, eid) if eid else ids
        if tag == "svg" and depth > 0:
            here, vp = _viewport(elem, label, here, vp, None, None)
        if tag in _CONTAINERS:
            for child in elem:
                visit(child, here, merged, vp, depth + 1, ids, active)
        elif tag == "use":
            _use(elem, label, here, merged, vp, depth, ids, active)
        elif tag in SHAPE_TAGS:
            paint = paint_of(merged, resolve_url)
            scale = float(np.sqrt(abs(np.linalg.det(here[:2, :2]))))
            if paint.stroke is not None and scale != 1.0:  # the stroke width in document units
                paint = replace(paint, stroke_width=paint.stroke_width * scale)
            item = Item(elem, tag, label, here, merged, vp, paint, ids)
            if elem.get("data-anchor") is not None:
                out.markers.append(item)
                return
            drawn = item.paint.strokes if tag == "line" else item.paint.visible  # a line has no inside to fill
            item.visible = drawn and merged["visibility"] not in ("hidden", "collapse")
            out.shapes.append(item)
        elif tag in UNMORPHABLE:
            if merged["visibility"] not in ("hidden", "collapse"):
                out.unmorphable.append(Item(elem, tag, label, here, merged, vp, paint_of(merged), ids))

    def _use(elem, label, here, merged, vp, depth, ids, active) -> None:
        href = elem.get("href") or elem.get(f"{{{XLINK_NS}}}href") or ""
        ref = href.strip().lstrip("#")
        target = by_id.get(ref) if href.strip().startswith("#") else None
        if target is None:
            out.notes.append(f"skipped {label}: it refers to {href!r}, which is not an element of this file")
            return
        if ref in active:
            raise InputError(f"{label} refers to #{ref}, which contains the use itself (a reference cycle)")
        instances[0] += 1
        if instances[0] > MAX_INSTANCES:
            raise LimitError(f"{label}: <use> references draw more than the limit of {MAX_INSTANCES} "
                             f"elements; simplify the file", source=name)
        x = length(elem.get("x"), label, "x", vp[0])
        y = length(elem.get("y"), label, "y", vp[1])
        here = here @ np.array([[1.0, 0, x], [0, 1.0, y], [0, 0, 1.0]])
        ttag, ok = local_name(target.tag)
        active = active | {ref}
        if ttag in ("symbol", "svg") and ok:
            w = length(elem.get("width"), label, "width", vp[0], None)
            h = length(elem.get("height"), label, "height", vp[1], None)
            tlabel = labels.get(id(target), ttag)
            sym_props = cascade(merged, target, sheet)
            if sym_props["display"] == "none" and ttag == "svg":
                return
            sym_here = here @ _element_transform(target, tlabel, vp, sym_props.get("transform-origin"))
            sym_here, sym_vp = _viewport(target, tlabel, sym_here, vp, w, h, origin=(ttag == "svg"))
            tid = target.get("id")
            for child in target:
                visit(child, sym_here, sym_props, sym_vp, depth + 2, (*ids, tid) if tid else ids, active)
        else:
            visit(target, here, merged, vp, depth + 1, ids, active)

    vb = doc.viewbox
    vp = (vb[2], vb[3]) if vb else doc.size()
    root_props = cascade({}, root, sheet)
    if root_props["display"] == "none" or float(root_props["opacity"]) <= 0:
        return out
    rid = root.get("id")
    for child in root:
        visit(child, IDENTITY.copy(), root_props, vp, 1, (rid,) if rid else (), frozenset())
    return out


#: Elements whose content is never drawn where it stands.
_NOT_DRAWN = (
    "defs", "clipPath", "mask", "symbol", "marker", "pattern", "linearGradient",
    "radialGradient", "filter", "style", "title", "desc", "metadata", "script",
)


def _style_value(style: str | None, key: str) -> str | None:
    for decl in (style or "").split(";"):
        k, sep, v = decl.partition(":")
        if sep and k.strip() == key:
            return v.strip()
    return None


def _viewport(elem, label, here, vp, w, h, origin=True):
    """CTM and viewport size inside a nested ``<svg>`` or an instanced ``<symbol>``."""
    if w is None:
        w = length(elem.get("width"), label, "width", vp[0], None)
    if h is None:
        h = length(elem.get("height"), label, "height", vp[1], None)
    vb = viewbox(elem.get("viewBox"), label)
    w = vp[0] if w is None else w
    h = vp[1] if h is None else h
    x = length(elem.get("x"), label, "x", vp[0]) if origin else 0.0
    y = length(elem.get("y"), label, "y", vp[1]) if origin else 0.0
    here = here @ viewport_transform(vb, w, h, elem.get("preserveAspectRatio"), x, y)
    return here, ((vb[2], vb[3]) if vb else (w, h))


def _element_transform(elem, label: str, vp: tuple[float, float], origin: str | None) -> np.ndarray:
    M = parse_transform(elem.get("transform"), label)
    if origin and elem.get("transform"):
        ox, oy = _origin(origin, label, vp)
        T = np.array([[1.0, 0, ox], [0, 1.0, oy], [0, 0, 1.0]])
        Ti = np.array([[1.0, 0, -ox], [0, 1.0, -oy], [0, 0, 1.0]])
        M = T @ M @ Ti
    return M


def _origin(text: str, label: str, vp: tuple[float, float]) -> tuple[float, float]:
    words = text.split()
    keywords = {"left": ("x", 0.0), "right": ("x", 1.0), "top": ("y", 0.0), "bottom": ("y", 1.0), "center": (None, 0.5)}
    x = y = None
    rest: list[str] = []
    for w in words:
        if w in keywords:
            axis, frac = keywords[w]
            if axis == "x":
                x = frac * vp[0]
            elif axis == "y":
                y = frac * vp[1]
            else:
                rest.append(w)
        else:
            rest.append(w)
    for w in rest:
        if w == "center":
            if x is None:
                x = 0.5 * vp[0]
            else:
                y = 0.5 * vp[1]
        elif x is None:
            x = length(w, label, "transform-origin", vp[0])
        else:
            y = length(w, label, "transform-origin", vp[1])
    return (x if x is not None else 0.5 * vp[0], y if y is not None else 0.5 * vp[1])
