"""Read what an SVG file draws as closed shapes, with their paint and anchors.

The document is parsed with :mod:`io_svg.xmlsafe` (entity bombs and external
entities refused) and walked as a renderer draws it (:mod:`io_svg.drawing`,
styles by :mod:`io_svg.styles`); :mod:`io_svg.selection` picks the visible
shapes (or what ``select`` names) and turns them into closed outlines
(:mod:`io_svg.outline`), and :mod:`io_svg.layers` groups them by paint. The
result is one :class:`Shape`: the drawing, with every subpath in paint order
and its layers. Nothing here prints; problems are :class:`InputError` naming
the file (``.source``) and the element (``<path id="p1">`` or ``path #3``);
what the reader chose on the user's behalf is in ``Shape.notes``.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field, replace

import numpy as np
from svgpathtools import Path

from morphcore.errors import InputError, RegmorphError

from .drawing import SHAPE_TAGS, SVG_NS, Document, Item, Walk, walk
from .layers import Layer, layers_of
from .outline import CLOSE_TOL, SNAP_TOL, Outline, raw_subpaths, subpath_room
from .pathdata import MAX_SEGMENTS
from .selection import parts_of, select_items
from .transform import apply_complex
from .units import length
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
    "outline_strokes",
    "STROKE_MODES",
]


@dataclass(frozen=True)
class Style:
    """Presentation of a shape (its first layer): colours as ``#rrggbb`` or ``none``."""

    fill: str = "#000000"
    fill_rule: str = "nonzero"
    stroke: str = "none"
    stroke_width: float = 1.0
    opacity: float = 1.0
    fill_opacity: float = 1.0


@dataclass(frozen=True)
class Anchor:
    """A ``data-anchor="NAME"`` marker at ``point`` (document coordinates)."""

    name: str
    point: np.ndarray
    element: str


@dataclass
class Shape:
    """What one SVG file draws, as closed subpaths grouped in layers.

    ``subpaths`` are closed svgpathtools Paths in document coordinates
    (transforms applied), layer by layer, in paint order; ``outlines`` the
    same subpaths with where they come from in the file; ``layers`` the
    :class:`io_svg.layers.Layer` groups (one per paint). ``anchors`` are the
    document's ``data-anchor`` markers; ``diagonals`` the shape's
    ``data-diagonals`` attribute (or None). ``notes`` say what the reader
    chose on the user's behalf.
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
    layers: list[Layer] = field(default_factory=list)
    outlines: list[Outline] = field(default_factory=list)
    reading: "Reading | None" = field(default=None, repr=False)


def style_of(layer: Layer) -> Style:
    """The :class:`Style` of a layer's paint."""
    from .styles import hex_colour

    p = layer.paint
    return Style(hex_colour(p.fill), p.fill_rule, hex_colour(p.stroke) if p.strokes else "none",
                 p.stroke_width, p.opacity, p.fill_opacity)


def _load(source, name: str | None) -> tuple[object, str]:
    if isinstance(source, (bytes, bytearray)):
        name = name or "<stdin>"
        return parse_xml(bytes(source), name), name
    name = name or os.fspath(source)
    return parse_xml(read_bytes(source), name), name


def read_document(source, *, name: str | None = None) -> tuple[object, str, Walk]:
    """Parse and walk a document: (root, display name, :class:`io_svg.drawing.Walk`)."""
    root, name = _load(source, name)
    try:
        return root, name, walk(root, name)
    except RegmorphError as exc:
        raise exc.with_source(name)


def read_anchors(items: list[Item], budget: list[int] | None = None) -> list[Anchor]:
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
            c = complex(length(it.elem.get("cx"), it.label, "cx", vw), length(it.elem.get("cy"), it.label, "cy", vh))
            p = apply_complex(it.ctm, c)
        else:
            raws = raw_subpaths(it, budget)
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
def read_shape(source, *, select: str | None = None, subpath: int | None = None, name: str | None = None,
               strokes: str = "centerline") -> Shape:
    """Read what an SVG file or bytes draws, as one (compound, layered) shape.

    Parameters
    ----------
    source : str, os.PathLike or bytes
        A file path, or the document's bytes (e.g. read from stdin).
    select : str, optional
        ``"#id"`` or ``"id"``: that element, or everything drawn inside that
        group (or use, or symbol); ``"N"``: the N-th visible shape (1-based,
        paint order). Default: every visible shape. Elements carrying
        ``data-anchor`` are markers, never shapes.
    subpath : int, optional
        Keep only subpath number ``subpath`` (0-based, paint order).
    name : str, optional
        Name used in error messages (default: the path, or ``<stdin>`` for bytes).
    strokes : {"centerline", "outline", "auto"}
        Stroked elements as their centrelines (open ones skipped), as the regions
        their strokes paint, or outlined only when the drawing has an open stroked
        path (see :data:`STROKE_MODES`).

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
    root, name, found = read_document(source, name=name)
    try:
        return _shape(name, found, select, subpath, strokes)
    except RegmorphError as exc:
        raise exc.with_source(name)


#: How stroked elements are read: as their centreline (drawn with the stroke), as the
#: region their stroke paints (io_svg/stroke_outline.py), or decided per layer pair
#: when two drawings are morphed (io_svg/inputs.py; alone, ``auto`` outlines a drawing
#: with an open stroked path and keeps the centrelines of one whose strokes are closed).
STROKE_MODES = ("auto", "outline", "centerline")


@dataclass
class Reading:
    """What the reader kept of one drawing to outline its strokes later (:func:`outline_strokes`)."""

    found: Walk
    items: list
    parts: list
    skipped: list
    notes: list[str]
    select: str | None
    subpath: int | None
    sel_label: str | None
    built: dict = field(default_factory=dict)  # Shapes already built, by the keys outlined
    parsed: dict = field(default_factory=dict)  # the stroked items' raw subpaths, by id(item)


def _shape(name: str, found: Walk, select: str | None, subpath: int | None, strokes: str = "centerline") -> Shape:
    if strokes not in STROKE_MODES:
        raise InputError(f"{strokes!r} is not a valid strokes option, must be one of {', '.join(STROKE_MODES)}")
    budget = [MAX_SEGMENTS]
    notes = list(found.notes)
    items, sel_label = select_items(found, select)
    single = select is not None and len(items) == 1
    parsed: dict = {}
    parts, skipped = parts_of(items, budget, notes, lenient=not single or strokes != "centerline", parsed=parsed)
    reading = Reading(found, items, parts, skipped, notes, select, subpath, sel_label, parsed=parsed)
    keys: set | None = set()
    if strokes == "outline" or (strokes == "auto" and skipped_strokes(reading)):
        keys = None
    return _build(name, reading, keys)


def skipped_strokes(r: Reading) -> list:
    """The stroked items a centreline reading leaves out: open, without area, or of zero
    length with round or square caps (a stroke draws them all the same)."""
    def dot(it) -> bool:  # a zero-length subpath draws its caps
        return it.props.get("stroke-linecap", "butt").strip().lower() in ("round", "square")

    return [it for it, why in r.skipped if it.paint.strokes
            and (why in ("an open stroked path", "zero area") or (why == "empty" and dot(it)))]


def outline_strokes(shape: Shape, keys=None) -> Shape:
    """``shape`` with the strokes of the elements whose paint key is in ``keys`` (None: all)
    read as the regions they paint (:mod:`io_svg.stroke_outline`)."""
    if shape.reading is None:
        return shape
    try:
        return replace(_build(shape.source, shape.reading, keys))  # a copy: the reading may be a batch's
    except RegmorphError as exc:
        raise exc.with_source(shape.source)


def _build(name: str, r: Reading, keys) -> Shape:
    """The Shape of a reading, the strokes whose paint key is in ``keys`` outlined (None: all)."""
    memo = None if keys is None else frozenset(keys)
    if memo not in r.built:
        r.built[memo] = _assemble(name, r, keys)
        from .filecache import built_grown

        built_grown(r)  # a batch worker's kept shape holds one more
    return r.built[memo]


def _assemble(name: str, r: Reading, keys) -> Shape:
    found, items, select, subpath, sel_label = r.found, r.items, r.select, r.subpath, r.sel_label
    parts, skipped, notes = r.parts, r.skipped, list(r.notes)
    outlined: set = set()
    region_keys: set = set()
    if keys is None or keys:
        from .stroke_outline import outlined_parts
        from .sample import DEFAULT_TOLERANCE

        eps = DEFAULT_TOLERANCE * _drawing_size(items, parts, r.parsed)
        parts, outlined, region_keys = outlined_parts(items, parts, keys, eps, r.parsed)
        skipped = [(it, why) for it, why in skipped if id(it) not in outlined]
    cannot = [f"{it.label} ({'an' if it.tag[0] in 'aeiou' else 'a'} <{it.tag}>)" for it in found.unmorphable] \
        if select is None else []
    cannot += [f"{it.label} ({why})" for it, why in skipped if why == "an open stroked path"]
    dropped = [f"{it.label} ({'empty' if why == 'empty' else 'no area'})" for it, why in skipped
               if why != "an open stroked path"]
    if not parts:
        _nothing(found, items, skipped, select)
    if cannot:
        notes.append(f"skipped what cannot be morphed: {', '.join(cannot)}")
    if dropped:
        notes.append(f"skipped what draws nothing: {', '.join(dropped)}")
    layers = layers_of(parts)
    for layer in layers:
        layer.strokes = "outline" if layer.paint.key() in region_keys else \
            "centerline" if layer.paint.strokes else "none"
    outlines = [o for layer in layers for o in layer.outlines]
    if subpath is not None:
        if not 0 <= subpath < len(outlines):
            what = sel_label or (parts[0].item.label if len(parts) == 1 else "the drawing")
            raise InputError(f"{what} has {len(outlines)} subpaths (0..{len(outlines) - 1}), not subpath {subpath}")
        keep = outlines[subpath]
        layers = [Layer(layer.paint, [keep], layer.labels, [keep], layer.strokes) for layer in layers
                  if any(o is keep for o in layer.outlines)]
        outlines = [keep]
    if len(parts) == 1:
        it = parts[0].item
        ident, tag, element = it.elem.get("id"), it.tag, sel_label or it.label
    else:
        ident = select.lstrip("#") if select is not None and not select.strip().isdigit() else None
        tag = "g"
        element = sel_label or f"the drawing ({len(parts)} shapes)"
    diagonals = next((p.item.elem.get("data-diagonals") for p in parts if p.item.elem.get("data-diagonals")), None)
    return Shape(
        id=ident, tag=tag, element=element, subpaths=[o.as_path() for o in outlines],
        style=style_of(layers[0]), document=found.document, source=name,
        anchors=read_anchors(found.markers, [MAX_SEGMENTS]), diagonals=diagonals, notes=notes,
        layers=layers, outlines=outlines, reading=r,
    )


def _drawing_size(items, parts, parsed: dict) -> float:
    """Largest side of the box of everything selected (stroked elements' centrelines included;
    ``parsed``: their raw subpaths, by ``id(item)``, as the reader parsed them)."""
    from .outline import outlines as outlines_of

    pts = [z for p in parts for o in p.outlines for seg in o.path for z in (seg.start, seg.end)]
    for it in items:
        if it.paint.strokes:
            try:
                pts.extend(z for o in outlines_of(it, [MAX_SEGMENTS], raws=parsed.get(id(it))) for seg in o.path for z in (seg.start, seg.end))
            except RegmorphError:
                continue
    if not pts:
        return 1.0
    z = np.array(pts)
    return float(max(np.ptp(z.real), np.ptp(z.imag))) or 1.0


def _nothing(found: Walk, items: list[Item], skipped, select) -> None:
    """The error for a drawing (or selection) with nothing to morph."""
    open_ = [it for it, why in skipped if why == "an open stroked path"]
    if open_:
        it = open_[0]
        if it.tag == "line":
            raise InputError(f"no closed shape; the file draws only {it.label}, a <line> (an open path): "
                             f"expected a path ending in Z, rect, circle, ellipse or polygon")
        raise InputError(f"{it.label} is an open path that is only stroked (it has no Z and no fill): "
                         f"regmorph morphs closed outlines; closing it silently would change the shape: "
                         f"add Z to close it, or convert the stroke to a path (Inkscape: Stroke to Path)")
    flat = [it for it, why in skipped if why == "zero area"]
    if flat:
        raise InputError(f"no closed shape; {flat[0].label} has zero area (all its points lie on a line): "
                         f"it draws nothing")
    empty = [it for it, why in skipped if why == "empty"]
    if empty:
        raise InputError(f"no closed shape; {empty[0].label} is empty: it draws no segment "
                         f"(empty path data, or a single point)")
    if found.unmorphable and select is None:
        it = found.unmorphable[0]
        raise InputError(f"no closed shape; the file draws {it.label}, a <{it.tag}> element, which "
                         f"regmorph cannot read: convert it to a path first")
    hidden = [it for it in found.shapes if not it.visible]
    if hidden:
        raise InputError(f"no visible shape: {hidden[0].label} draws nothing (no fill and no stroke, "
                         f"or hidden); give it a fill, or --select it by id")
    raise InputError("no closed shape: expected a path, rect, circle, ellipse, polygon or closed polyline")


@_quiet_overflow
def read_shapes(source, *, name: str | None = None) -> list[Shape]:
    """Every visible closed shape element of a document, one Shape each, in paint order.

    Open stroked shapes and ``data-anchor`` markers are left out; an element
    that cannot be read raises as in :func:`read_shape`. Useful to list what
    a file holds (and for conformance tests that draw every shape).
    """
    root, name, found = read_document(source, name=name)
    budget, room = [MAX_SEGMENTS], subpath_room()
    out = []
    try:
        for it in found.shapes:
            if not it.visible:
                continue
            parts, _ = parts_of([it], budget, [], room=room)
            if not parts:
                continue
            layers = layers_of(parts)
            outlines = layers[0].outlines
            out.append(Shape(it.elem.get("id"), it.tag, it.label, [o.as_path() for o in outlines],
                             style_of(layers[0]), found.document, name,
                             diagonals=it.elem.get("data-diagonals"), layers=layers, outlines=outlines))
    except RegmorphError as exc:
        raise exc.with_source(name)
    return out
