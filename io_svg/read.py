"""Read closed shapes, their style and anchors from an SVG document.

The document is parsed with :mod:`io_svg.xmlsafe` (entity bombs and external
entities refused), walked with group and element transforms composed by
:mod:`io_svg.transform`, and every shape element is turned into svgpathtools
segments in document coordinates (transforms applied). Path data is parsed by
:mod:`io_svg.pathdata`. Nothing here prints; problems are :class:`InputError`
naming the file (``.source``) and the element (``<path id="p1">`` or
``path #3``).
"""

from __future__ import annotations

import functools
import math
import os
import re
from dataclasses import dataclass, field
from typing import Iterator

import numpy as np
from svgpathtools import Arc, CubicBezier, Line, Path, QuadraticBezier

from morphcore.errors import InputError, RegmorphError

from .pathdata import MAX_SEGMENTS, RawSubpath, parse_path_data
from .transform import IDENTITY, apply_complex, parse_transform, viewport_transform
from .arcs import flat_arc
from .xmlsafe import parse_xml, read_bytes

__all__ = [
    "SVG_NS",
    "CLOSE_TOL",
    "SNAP_TOL",
    "SHAPE_TAGS",
    "Style",
    "Document",
    "Anchor",
    "Shape",
    "read_document",
    "read_shape",
    "read_shapes",
    "read_anchors",
]

SVG_NS = "http://www.w3.org/2000/svg"
#: A subpath without Z whose end is this close to its start (relative to its size) is closed.
CLOSE_TOL = 1e-9
#: A closing gap (Z) up to this fraction of the subpath's size is closed by moving the
#: last point onto the first, not by a tiny extra segment (which would double back).
SNAP_TOL = 1e-4
#: Elements regmorph reads as shapes.
SHAPE_TAGS = ("path", "rect", "circle", "ellipse", "polygon", "polyline", "line")
#: Containers whose children are drawn.
_CONTAINERS = ("svg", "g", "a", "switch")
#: Elements that draw something regmorph cannot read as a curve.
_UNSUPPORTED = ("text", "image", "use", "foreignObject")
#: Elements whose content is never drawn directly (skipped entirely).
_SKIPPED = (
    "defs", "clipPath", "mask", "symbol", "marker", "pattern", "linearGradient",
    "radialGradient", "filter", "style", "title", "desc", "metadata", "script",
)
_STYLE_PROPS = ("fill", "fill-rule", "stroke", "stroke-width", "opacity", "display")
_UNITS = {"": 1.0, "px": 1.0, "pt": 4 / 3, "pc": 16.0, "mm": 96 / 25.4, "cm": 96 / 2.54,
          "in": 96.0, "em": 16.0, "ex": 8.0}
_LENGTH = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(px|pt|pc|mm|cm|in|em|ex|%)?\s*$")
_POINTS = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


@dataclass(frozen=True)
class Style:
    """Presentation properties of a shape, after inheritance through groups."""

    fill: str = "black"
    fill_rule: str = "nonzero"
    stroke: str = "none"
    stroke_width: float = 1.0
    opacity: float = 1.0


@dataclass(frozen=True)
class Document:
    """Size of the SVG document: ``viewbox`` (min-x, min-y, width, height) or None,
    ``width``/``height`` in px when given, ``preserve_aspect_ratio`` of the root."""

    viewbox: tuple[float, float, float, float] | None
    width: float | None
    height: float | None
    preserve_aspect_ratio: str | None = None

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


@dataclass(frozen=True)
class Anchor:
    """A ``data-anchor="NAME"`` marker at ``point`` (document coordinates)."""

    name: str
    point: np.ndarray
    element: str


@dataclass
class Shape:
    """One closed shape read from an SVG file.

    ``subpaths`` are closed svgpathtools Paths in document coordinates
    (transforms applied), in document order. ``anchors`` are the document's
    ``data-anchor`` markers; ``diagonals`` the shape's ``data-diagonals``
    attribute (or None). ``notes`` say what the reader chose on the user's behalf.
    """

    id: str | None
    tag: str
    element: str
    subpaths: list[Path]
    style: Style
    document: Document
    source: str
    anchors: list[Anchor] = field(default_factory=list)
    diagonals: str | None = None
    notes: list[str] = field(default_factory=list)


# ----------------------------------------------------------------------------- helpers



def _arc(*args) -> Arc:
    """svgpathtools' Arc, without the numpy warnings it prints for extreme radii.

    Its constructor divides and multiplies radii freely; for absurd values that
    overflows and only warns. The shape is validated afterwards (non-finite
    coordinates are an InputError), so the warnings would only add noise to
    the one-line error on stderr.
    """
    with np.errstate(all="ignore"):
        return Arc(*args)

def _local(tag: object) -> tuple[str, bool]:
    """(local name, is in the SVG namespace or none)."""
    if not isinstance(tag, str):  # comments, processing instructions
        return "", False
    if tag.startswith("{"):
        ns, _, name = tag[1:].partition("}")
        return name, ns == SVG_NS
    return tag, True


def _parse_style_attr(text: str | None) -> dict[str, str]:
    out: dict[str, str] = {}
    for decl in (text or "").split(";"):
        key, sep, value = decl.partition(":")
        if sep:
            out[key.strip()] = value.replace("!important", "").strip()
    return out


def _length(text: str | None, where: str, attr: str, ref: float = 100.0, default: float | None = 0.0) -> float | None:
    """A length attribute in px; ``%`` is relative to ``ref``."""
    if text is None or not str(text).strip():
        return default
    m = _LENGTH.match(str(text))
    if m is None:
        raise InputError(f"{where} has {attr}={text!r}; expected a number with an optional unit")
    value = float(m.group(1))
    unit = m.group(2) or ""
    if not math.isfinite(value):
        raise InputError(f"{where} has {attr}={text!r}, which is not finite")
    if unit == "%":
        return value / 100.0 * ref
    return value * _UNITS[unit]


def _viewbox(text: str | None, where: str) -> tuple[float, float, float, float] | None:
    if text is None or not text.strip():
        return None
    nums = _POINTS.findall(text)
    if len(nums) != 4:
        raise InputError(f"{where} has viewBox={text!r}; expected four numbers")
    vb = tuple(float(v) for v in nums)
    if not all(math.isfinite(v) for v in vb) or vb[2] <= 0 or vb[3] <= 0:
        return None  # a viewBox with zero or negative size is ignored (SVG 1.1)
    return vb  # type: ignore[return-value]


def _label(tag: str, elem, counters: dict[str, int]) -> str:
    counters[tag] = counters.get(tag, 0) + 1
    eid = elem.get("id")
    return f'<{tag} id="{eid}">' if eid else f"{tag} #{counters[tag]}"


def _merge_style(parent: dict[str, str], elem) -> dict[str, str]:
    own = {k: elem.get(k) for k in _STYLE_PROPS if elem.get(k) is not None}
    own.update({k: v for k, v in _parse_style_attr(elem.get("style")).items() if k in _STYLE_PROPS})
    merged = dict(parent)
    merged.pop("display", None)  # display does not inherit
    for key, value in own.items():
        value = value.strip()
        if value == "inherit":
            continue
        if key == "opacity":
            try:
                number = float(value)
            except ValueError:
                continue
            op = min(max(_finite_number(key, number), 0.0), 1.0)
            merged["opacity"] = repr(float(merged.get("opacity", "1")) * op)
        else:
            merged[key] = value
    return merged


def _finite_number(key: str, value: float) -> float:
    """``value``, or an InputError when a style number is NaN or infinite (``1e999``)."""
    if not math.isfinite(value):
        raise InputError(f"{key}=\"{value:g}\" is not a finite number; fix or remove it")
    return value


def _to_style(props: dict[str, str]) -> Style:
    try:
        sw = float(_LENGTH.match(props.get("stroke-width", "1")).group(1))  # type: ignore[union-attr]
    except (AttributeError, ValueError):
        sw = 1.0
    _finite_number("stroke-width", sw)
    rule = props.get("fill-rule", "nonzero")
    return Style(
        fill=props.get("fill", "black"),
        fill_rule=rule if rule in ("nonzero", "evenodd") else "nonzero",
        stroke=props.get("stroke", "none"),
        stroke_width=sw,
        opacity=float(props.get("opacity", "1")),
    )


@dataclass
class _Item:
    elem: object
    tag: str
    label: str
    ctm: np.ndarray
    props: dict[str, str]
    viewport: tuple[float, float]


def _walk(root, name: str) -> tuple[list[_Item], list[_Item]]:
    """Shape elements (and unsupported drawables) in document order, with their CTM."""
    shapes: list[_Item] = []
    unsupported: list[_Item] = []
    counters: dict[str, int] = {}
    rtag, is_svg = _local(root.tag)
    if rtag == "svg" and not is_svg:
        ns = root.tag[1:].partition("}")[0]
        raise InputError(f"the root <svg> element is in the namespace {ns!r}, not the SVG namespace "
                         f"'http://www.w3.org/2000/svg'; fix its xmlns", source=name)
    if rtag != "svg" or not is_svg:
        raise InputError(f"expected an <svg> root element, not <{rtag or root.tag}>", source=name)

    def visit(elem, ctm: np.ndarray, props: dict[str, str], vp: tuple[float, float], depth: int) -> None:
        tag, ok = _local(elem.tag)
        if not ok or tag in _SKIPPED:
            return
        if depth > 200:
            raise InputError("elements are nested more than 200 deep", source=name)
        label = _label(tag, elem, counters)
        merged = _merge_style(props, elem)
        if merged.get("display") == "none":
            return
        with np.errstate(all="ignore"):
            here = ctm @ _element_transform(elem, label, vp)
        if not np.all(np.isfinite(here)):
            raise InputError(f"{label} has transforms whose product overflows to a NaN or infinite value")
        if tag == "svg" and depth > 0:
            w = _length(elem.get("width"), label, "width", vp[0], None)
            h = _length(elem.get("height"), label, "height", vp[1], None)
            vb = _viewbox(elem.get("viewBox"), label)
            w = vp[0] if w is None else w
            h = vp[1] if h is None else h
            x = _length(elem.get("x"), label, "x", vp[0])
            y = _length(elem.get("y"), label, "y", vp[1])
            here = here @ viewport_transform(vb, w, h, elem.get("preserveAspectRatio"), x, y)
            vp = (vb[2], vb[3]) if vb else (w, h)
        if tag in _CONTAINERS:
            for child in elem:
                visit(child, here, merged, vp, depth + 1)
        elif tag in SHAPE_TAGS:
            shapes.append(_Item(elem, tag, label, here, merged, vp))
        elif tag in _UNSUPPORTED:
            unsupported.append(_Item(elem, tag, label, here, merged, vp))

    doc = _document(root, name)
    vb = doc.viewbox
    vp = (vb[2], vb[3]) if vb else doc.size()
    visit(root, IDENTITY.copy(), {}, vp, 0)
    return shapes, unsupported


def _element_transform(elem, label: str, vp: tuple[float, float]) -> np.ndarray:
    M = parse_transform(elem.get("transform"), label)
    origin = elem.get("transform-origin") or _parse_style_attr(elem.get("style")).get("transform-origin")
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
            x = _length(w, label, "transform-origin", vp[0])
        else:
            y = _length(w, label, "transform-origin", vp[1])
    return (x if x is not None else 0.5 * vp[0], y if y is not None else 0.5 * vp[1])


def _document(root, name: str) -> Document:
    vb = _viewbox(root.get("viewBox"), "<svg>")
    width = height = None
    try:
        width = _length(root.get("width"), "<svg>", "width", vb[2] if vb else 100.0, None)
        height = _length(root.get("height"), "<svg>", "height", vb[3] if vb else 100.0, None)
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
    return Document(vb, width, height, root.get("preserveAspectRatio"))


# ----------------------------------------------------------------------- element geometry


def _raw_subpaths(item: _Item, budget: list[int]) -> list[RawSubpath]:
    """The element's outline as raw subpaths in its own coordinates."""
    e, tag, where = item.elem, item.tag, item.label
    vw, vh = item.viewport
    diag = math.hypot(vw, vh) / math.sqrt(2)
    if tag == "path":
        return parse_path_data(e.get("d"), where, budget)
    if tag in ("polygon", "polyline"):
        text = e.get("points") or ""
        nums = _POINTS.findall(text)
        leftover = _POINTS.sub(" ", text).replace(",", " ").strip()
        if leftover:
            raise InputError(f"{where} has points={text[:40]!r} with text that is not a number")
        if len(nums) % 2:
            raise InputError(f"{where} has an odd number of coordinates ({len(nums)}); expected x,y pairs")
        vals = [float(v) for v in nums]
        if not all(math.isfinite(v) for v in vals):
            raise InputError(f"{where} has a NaN or infinite coordinate")
        pts = [complex(vals[i], vals[i + 1]) for i in range(0, len(vals), 2)]
        if not pts:
            return []
        budget[0] -= len(pts)
        _check_budget(budget, where)
        sub = RawSubpath(start=pts[0])
        for a, b in zip(pts[:-1], pts[1:]):
            sub.segments.append(("L", a, b))
        if tag == "polygon":
            if pts[-1] != pts[0]:
                sub.segments.append(("L", pts[-1], pts[0]))
            sub.closed = True
        return [sub]
    if tag == "line":
        a = complex(_length(e.get("x1"), where, "x1", vw), _length(e.get("y1"), where, "y1", vh))
        b = complex(_length(e.get("x2"), where, "x2", vw), _length(e.get("y2"), where, "y2", vh))
        return [RawSubpath(start=a, segments=[("L", a, b)])]
    if tag == "rect":
        x = _length(e.get("x"), where, "x", vw)
        y = _length(e.get("y"), where, "y", vh)
        w = _length(e.get("width"), where, "width", vw, None)
        h = _length(e.get("height"), where, "height", vh, None)
        if w is None or h is None or w <= 0 or h <= 0:
            raise InputError(
                f"{where} has width={e.get('width')!r} and height={e.get('height')!r}; "
                f"expected both positive"
            )
        rx = _length(e.get("rx"), where, "rx", vw, None)
        ry = _length(e.get("ry"), where, "ry", vh, None)
        if rx is not None and rx < 0:
            rx = None
        if ry is not None and ry < 0:
            ry = None
        if rx is None:
            rx = ry if ry is not None else 0.0
        if ry is None:
            ry = rx
        rx, ry = min(rx, w / 2), min(ry, h / 2)
        return [_rounded_rect(x, y, w, h, rx, ry)]
    if tag in ("circle", "ellipse"):
        cx = _length(e.get("cx"), where, "cx", vw)
        cy = _length(e.get("cy"), where, "cy", vh)
        if tag == "circle":
            rx = ry = _length(e.get("r"), where, "r", diag, None)
        else:
            rx = _length(e.get("rx"), where, "rx", vw, None) if e.get("rx") != "auto" else None
            ry = _length(e.get("ry"), where, "ry", vh, None) if e.get("ry") != "auto" else None
            if rx is None:
                rx = ry
            if ry is None:
                ry = rx
        if rx is None or ry is None or rx <= 0 or ry <= 0:
            what = f"r={e.get('r')!r}" if tag == "circle" else f"rx={e.get('rx')!r} and ry={e.get('ry')!r}"
            raise InputError(f"{where} has {what}; expected a positive radius")
        return [_ellipse(cx, cy, rx, ry)]
    raise InputError(f"{where} is not a shape element")  # pragma: no cover


def _check_budget(budget: list[int], where: str) -> None:
    if budget[0] < 0:
        from morphcore.errors import LimitError

        raise LimitError(f"{where}: the document has more than the limit of {MAX_SEGMENTS} path segments; simplify it")


def _rounded_rect(x: float, y: float, w: float, h: float, rx: float, ry: float) -> RawSubpath:
    p = [complex(x + rx, y), complex(x + w - rx, y), complex(x + w, y + ry), complex(x + w, y + h - ry),
         complex(x + w - rx, y + h), complex(x + rx, y + h), complex(x, y + h - ry), complex(x, y + ry)]
    sub = RawSubpath(start=p[0], closed=True)
    round_ = rx > 0 and ry > 0
    for i in range(0, 8, 2):
        a, b, c = p[i], p[i + 1], p[(i + 2) % 8]
        if a != b:
            sub.segments.append(("L", a, b))
        if round_:
            sub.segments.append(("A", b, rx, ry, 0.0, False, True, c))
        elif b != c:
            sub.segments.append(("L", b, c))
    return sub


def _ellipse(cx: float, cy: float, rx: float, ry: float) -> RawSubpath:
    pts = [complex(cx + rx, cy), complex(cx, cy + ry), complex(cx - rx, cy), complex(cx, cy - ry)]
    sub = RawSubpath(start=pts[0], closed=True)
    for i in range(4):
        sub.segments.append(("A", pts[i], rx, ry, 0.0, False, True, pts[(i + 1) % 4]))
    return sub


def _affine_arc(M: np.ndarray, p0: complex, rx: float, ry: float, rot: float, large: bool, sweep: bool,
                p1: complex):
    """The image of an elliptical arc under an affine map, as an svgpathtools segment."""
    q0, q1 = apply_complex(M, p0), apply_complex(M, p1)
    if q0 == q1:
        return None
    if rx == 0 or ry == 0:
        return Line(q0, q1)
    a = math.radians(rot)
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    E = M[:2, :2] @ R @ np.diag([rx, ry])
    flat = flat_arc(M[:2, :2] @ R @ np.diag([abs(rx), abs(ry)]), q0, q1, bool(large), bool(sweep))
    if flat is not None:  # radii huge against the chord: built without the centre (io_svg/arcs.py)
        return flat
    U, S, _ = np.linalg.svd(E)
    if not S[1] > 0:
        return Line(q0, q1)
    new_rot = math.degrees(math.atan2(U[1, 0], U[0, 0]))
    det = np.linalg.det(M[:2, :2])
    new_sweep = sweep if det > 0 else not sweep
    return _arc(q0, complex(S[0], S[1]), new_rot, bool(large), bool(new_sweep), q1)


def _segments(raw: RawSubpath, M: np.ndarray, where: str) -> list:
    """svgpathtools segments of a raw subpath under ``M``; zero-length pieces dropped."""
    out = []
    # Numbers near the float range overflow under the transform; the result is checked
    # just below (a NaN or infinite coordinate is an InputError), so no warning is due.
    with np.errstate(over="ignore", invalid="ignore"):
        for seg in raw.segments:
            kind = seg[0]
            try:
                if kind == "A":
                    s = _affine_arc(M, *seg[1:])
                else:
                    pts = [apply_complex(M, z) for z in seg[1:]]
                    if all(p == pts[0] for p in pts):
                        s = None
                    elif kind == "L":
                        s = Line(*pts)
                    elif kind == "Q":
                        s = QuadraticBezier(*pts)
                    else:
                        s = CubicBezier(*pts)
            except InputError:  # already worded (InputError is a ValueError too)
                raise
            except (ValueError, ZeroDivisionError, ArithmeticError) as exc:
                raise InputError(f"{where} has a segment that cannot be built ({exc})") from None
            if s is not None:
                out.append(s)
    for s in out:
        for z in _points_of(s):
            if not (math.isfinite(z.real) and math.isfinite(z.imag)):
                raise InputError(f"{where} has a NaN or infinite coordinate after its transforms")
    return out


def _move_end(seg, end: complex):
    """``seg`` with its end point moved to ``end`` (a Bezier's last control point moves along)."""
    delta = end - seg.end
    if isinstance(seg, Line):
        return Line(seg.start, end) if seg.start != end else None
    if isinstance(seg, QuadraticBezier):
        return QuadraticBezier(seg.start, seg.control, end)
    if isinstance(seg, CubicBezier):
        return CubicBezier(seg.start, seg.control1, seg.control2 + delta, end)
    if seg.start == end:
        return None
    return _arc(seg.start, seg.radius, seg.rotation, seg.large_arc, seg.sweep, end)


def _points_of(seg) -> list[complex]:
    if isinstance(seg, Arc):
        return [seg.start, seg.end, seg.center]
    return list(seg.bpoints())


def _subpaths(item: _Item, budget: list[int]) -> list[tuple[Path, bool]]:
    """(Path in document coordinates, closed?) for every non-empty subpath of the element."""
    result = []
    for raw in _raw_subpaths(item, budget):
        segs = _segments(raw, item.ctm, item.label)
        if not segs:
            continue  # a lone moveto or a zero-length subpath draws nothing
        pts = np.array([[z.real, z.imag] for s in segs for z in _points_of(s)])
        size = float(np.ptp(pts, axis=0).max()) if len(pts) else 0.0
        gap = abs(segs[-1].end - segs[0].start)
        closed = raw.closed or gap <= CLOSE_TOL * size
        if closed and len(segs) > 1 and isinstance(segs[-1], Line) and gap == 0:
            tail = abs(segs[-1].end - segs[-1].start)
            if tail <= SNAP_TOL * size:  # the tiny line Z added: take it out, snap below
                segs.pop()
                gap = abs(segs[-1].end - segs[0].start)
        if closed and 0 < gap <= SNAP_TOL * size:
            # A Z that closes a rounding-sized gap (minified icons: "...4.225-13.94z"
            # ending 0.001 from the start) would add a tiny segment that usually
            # doubles back: a cusp. Move the last point onto the first instead.
            snapped = _move_end(segs[-1], segs[0].start)
            if snapped is None:
                segs.pop()
            else:
                segs[-1] = snapped
        elif closed and gap > 0:
            segs.append(Line(segs[-1].end, segs[0].start))
        if not segs:
            continue
        result.append((Path(*segs), closed))
    return result


# ------------------------------------------------------------------------------ public API


def _load(source, name: str | None) -> tuple[object, str]:
    if isinstance(source, (bytes, bytearray)):
        name = name or "<stdin>"
        return parse_xml(bytes(source), name), name
    name = name or os.fspath(source)
    return parse_xml(read_bytes(source), name), name


def read_document(source, *, name: str | None = None):
    """Parse a document: (root, display name, Document, shape items, unsupported items)."""
    root, name = _load(source, name)
    try:
        shapes, unsupported = _walk(root, name)
        doc = _document(root, name)
    except RegmorphError as exc:
        raise exc.with_source(name)
    return root, name, doc, shapes, unsupported


def read_anchors(items: list[_Item], budget: list[int] | None = None) -> list[Anchor]:
    """Every element with ``data-anchor`` among ``items``, as an :class:`Anchor`."""
    budget = budget if budget is not None else [MAX_SEGMENTS]
    out = []
    for it in items:
        name = it.elem.get("data-anchor")
        if name is None:
            continue
        name = name.strip()
        if not name:
            raise InputError(f"{it.label} has an empty data-anchor; expected a name")
        if it.tag in ("circle", "ellipse"):
            vw, vh = it.viewport
            c = complex(_length(it.elem.get("cx"), it.label, "cx", vw), _length(it.elem.get("cy"), it.label, "cy", vh))
            p = apply_complex(it.ctm, c)
        else:
            raws = _raw_subpaths(it, budget)
            if not raws:
                raise InputError(f"{it.label} marks anchor {name!r} but has no points")
            p = apply_complex(it.ctm, raws[0].start)
        from morphcore.polygon import COORDINATE_LIMIT

        if not max(abs(p.real), abs(p.imag)) <= COORDINATE_LIMIT:  # NaN, inf or absurd: not a point of the shape
            raise InputError(f"{it.label} marks anchor {name!r} at ({p.real:.3g}, {p.imag:.3g}); anchor "
                             f"coordinates must lie within {COORDINATE_LIMIT:g}: move it onto the shape")
        out.append(Anchor(name, np.array([p.real, p.imag]), it.label))
    return out


def _quiet_overflow(fn):
    """Run ``fn`` with numpy's overflow and invalid-value warnings off.

    Numbers near the float range overflow while segments are built and
    measured; every such result is then refused (NaN/inf coordinates, the
    coordinate limit), so the warnings would only be noise on stderr.
    """
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with np.errstate(over="ignore", invalid="ignore"):
            return fn(*args, **kwargs)

    return wrapper


@_quiet_overflow
def read_shape(source, *, select: str | None = None, subpath: int | None = None, name: str | None = None) -> Shape:
    """Read one closed shape from an SVG file or bytes.

    Parameters
    ----------
    source : str, os.PathLike or bytes
        A file path, or the document's bytes (e.g. read from stdin).
    select : str, optional
        The id of the element to read; default the first closed shape element
        (path, rect, circle, ellipse, polygon, closed polyline) in document
        order. Elements carrying ``data-anchor`` are markers, never the shape.
    subpath : int, optional
        Keep only closed subpath number ``subpath`` (0-based, document order).
    name : str, optional
        Name used in error messages (default: the path, or ``<stdin>`` for bytes).

    Returns
    -------
    Shape

    Raises
    ------
    InputError
        With ``.source`` set to the file name; see the module docstring.

    Examples
    --------
    >>> s = read_shape(b'<svg xmlns="http://www.w3.org/2000/svg"><rect width="2" height="1"/></svg>')
    >>> s.tag, len(s.subpaths), len(s.subpaths[0])
    ('rect', 1, 4)
    """
    root, name, doc, items, unsupported = read_document(source, name=name)
    try:
        return _select(name, doc, items, unsupported, select, subpath)
    except RegmorphError as exc:
        raise exc.with_source(name)


def _select(name, doc, items, unsupported, select, subpath) -> Shape:
    budget = [MAX_SEGMENTS]
    notes: list[str] = []
    markers = [it for it in items if it.elem.get("data-anchor") is not None]
    candidates = [it for it in items if it.elem.get("data-anchor") is None]
    chosen: _Item | None = None
    subs: list[tuple[Path, bool]] = []
    if select is not None:
        for it in candidates + unsupported:
            if it.elem.get("id") == select:
                chosen = it
                break
        if chosen is None:
            ids = [it.elem.get("id") for it in candidates if it.elem.get("id")]
            hint = f"; shape ids in the file: {', '.join(ids[:10])}" if ids else "; no shape in the file has an id"
            raise InputError(f"no shape element with id {select!r}{hint}")
        if chosen.tag in _UNSUPPORTED:
            raise InputError(f"{chosen.label} is a <{chosen.tag}> element, which regmorph cannot read; "
                             f"convert it to a path first (e.g. Inkscape: Object to Path)")
        subs = _subpaths(chosen, budget)
        if not subs:
            raise InputError(f"{chosen.label} is empty: it draws no segment")
    else:
        first_open: tuple[_Item, int] | None = None
        first_empty: _Item | None = None
        for it in candidates:
            try:
                subs = _subpaths(it, budget)
            except InputError:
                raise
            if not subs:
                first_empty = first_empty or it
                continue
            if all(c for _, c in subs) or (subpath is not None and subpath < len(subs) and subs[subpath][1]):
                chosen = it
                break
            if first_open is None:
                first_open = (it, next(i for i, (_, c) in enumerate(subs) if not c))
        if chosen is None:
            if first_open is not None:
                it, k = first_open
                if it.tag == "line":
                    raise InputError(f"no closed shape; the file draws only {it.label}, a <line> (an open path): "
                                     f"expected a path ending in Z, rect, circle, ellipse or polygon")
                raise InputError(
                    f"{it.label} is an open path (subpath {k} does not end where it starts and has no Z); "
                    f"closing it silently would change the shape: add Z to close it"
                )
            if first_empty is not None:
                raise InputError(f"no closed shape; {first_empty.label} is empty: it draws no segment "
                                 f"(empty path data, or a single point)")
            if unsupported:
                it = unsupported[0]
                raise InputError(f"no closed shape; the file draws {it.label}, a <{it.tag}> element, which "
                                 f"regmorph cannot read: convert it to a path first")
            raise InputError("no closed shape: expected a path, rect, circle, ellipse, polygon or closed polyline")
        if first_open is not None:
            notes.append(f"skipped the open {first_open[0].label}; using {chosen.label}")
    for k, (_, closed) in enumerate(subs):
        if not closed and (subpath is None or subpath == k):
            raise InputError(
                f"{chosen.label} has an open subpath {k} (it does not end where it starts and has no Z); "
                f"closing it silently would change the shape: add Z to close it"
            )
    paths = [p for p, _ in subs]
    if subpath is not None:
        if not 0 <= subpath < len(paths):
            raise InputError(f"{chosen.label} has {len(paths)} subpaths (0..{len(paths) - 1}), not subpath {subpath}")
        paths = [paths[subpath]]
    for k, p in enumerate(paths):
        _check_not_degenerate(p, f"{chosen.label} subpath {k}" if len(paths) > 1 else chosen.label)
    anchors = read_anchors(markers, [MAX_SEGMENTS])
    return Shape(
        id=chosen.elem.get("id"),
        tag=chosen.tag,
        element=chosen.label,
        subpaths=paths,
        style=_to_style(chosen.props),
        document=doc,
        source=name,
        anchors=anchors,
        diagonals=chosen.elem.get("data-diagonals"),
        notes=notes,
    )


#: A subpath whose area is below this fraction of its bounding box's squared size is flat.
ZERO_AREA_TOL = 1e-9


def _check_not_degenerate(path: Path, where: str) -> None:
    """Refuse single points and flat (zero-area) subpaths."""
    pts = []
    # Coordinates near the float range overflow while the points are evaluated;
    # they are refused just below by the coordinate limit, so no warning is due.
    with np.errstate(over="ignore", invalid="ignore"):
        for seg in path:
            for t in np.linspace(0.0, 1.0, 9)[:-1]:
                pts.append(seg.point(t))
        z = np.array(pts)
        x, y = z.real, z.imag
        size = max(float(np.ptp(x)), float(np.ptp(y)))
        big = float(np.max(np.maximum(np.abs(x), np.abs(y))))
    from morphcore.polygon import COORDINATE_LIMIT

    if big <= COORDINATE_LIMIT and not size > 0:
        raise InputError(f"{where} is a single point; expected a shape with an inside")
    if not big <= COORDINATE_LIMIT or not size >= 1 / COORDINATE_LIMIT:
        from morphcore.errors import LimitError

        raise LimitError(f"{where} spans {size:.3g} units with coordinates up to {big:.3g}; "
                         f"regmorph needs sizes and coordinates between {1 / COORDINATE_LIMIT:g} "
                         f"and {COORDINATE_LIMIT:g}: rescale the drawing")
    # Flat means every point on one line: the second singular value of the centred
    # points vanishes. (Signed area would wrongly call a figure-eight flat.)
    c = np.column_stack([x - x.mean(), y - y.mean()])
    sv = np.linalg.svd(c, compute_uv=False)
    if sv[1] <= ZERO_AREA_TOL * sv[0]:
        raise InputError(f"{where} has zero area (all its points lie on a line); expected a shape with an inside")


def iter_closed(shape: Shape) -> Iterator[tuple[int, Path]]:
    """(index, path) for every subpath of ``shape``."""
    yield from enumerate(shape.subpaths)


@_quiet_overflow
def read_shapes(source, *, name: str | None = None) -> list[Shape]:
    """Every closed shape element of a document, in document order.

    Open shapes and ``data-anchor`` markers are left out; an element that
    cannot be read raises as in :func:`read_shape`. Useful to list what a file
    holds (and for conformance tests that draw every shape).
    """
    root, name, doc, items, unsupported = read_document(source, name=name)
    budget = [MAX_SEGMENTS]
    out = []
    try:
        for it in items:
            if it.elem.get("data-anchor") is not None:
                continue
            subs = _subpaths(it, budget)
            if not subs or not all(c for _, c in subs):
                continue
            paths = [p for p, _ in subs]
            for k, p in enumerate(paths):
                _check_not_degenerate(p, f"{it.label} subpath {k}" if len(paths) > 1 else it.label)
            out.append(Shape(it.elem.get("id"), it.tag, it.label, paths, _to_style(it.props), doc, name,
                             diagonals=it.elem.get("data-diagonals")))
    except RegmorphError as exc:
        raise exc.with_source(name)
    return out
