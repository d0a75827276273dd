"""Presentation properties as a browser computes them, and the paint they give.

The cascade, lowest to highest: presentation attributes (``fill="red"``),
rules of the document's ``<style>`` sheets (type, class, id, attribute and
descendant selectors, by specificity then order; parsed by tinycss2 and
matched by cssselect2), the ``style=""`` attribute, then ``!important``
declarations. Inherited properties (fill, stroke, their opacities, widths and
rules, visibility, color) flow down the tree; ``opacity`` multiplies down the
tree (a group's opacity applied to each child: exact for children that do not
overlap); ``display`` does not inherit but ``display="none"`` hides the whole
subtree. Colours are every CSS syntax tinycss2 reads (named, ``#rgb``,
``#rgba``, ``#rrggbb``, ``#rrggbbaa``, ``rgb()``, ``hsl()``, ``currentColor``,
``transparent``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from morphcore.errors import InputError

__all__ = ["DEFAULTS", "Paint", "StyleSheet", "cascade", "hex_colour", "hex_colours", "paint_frames", "parse_colour",
           "paint_of"]

#: Initial values of the properties regmorph reads (SVG 2 / CSS).
DEFAULTS = {
    "fill": "black", "fill-opacity": "1", "fill-rule": "nonzero", "stroke": "none",
    "stroke-opacity": "1", "stroke-width": "1", "visibility": "visible", "color": "black",
    "display": "inline", "opacity": "1",
    # how a stroke is drawn (read when it is morphed as its outline, io_svg/stroke_outline.py)
    "stroke-linecap": "butt", "stroke-linejoin": "miter", "stroke-miterlimit": "4",
    "stroke-dasharray": "none", "stroke-dashoffset": "0",
}
_INHERITED = ("fill", "fill-opacity", "fill-rule", "stroke", "stroke-opacity", "stroke-width",
              "visibility", "color", "stroke-linecap", "stroke-linejoin", "stroke-miterlimit",
              "stroke-dasharray", "stroke-dashoffset")
_PROPS = set(DEFAULTS) | {"transform-origin"}
#: Paint values equal to this many decimals of a colour channel count as the same paint.
_CHANNEL_DECIMALS = 3


#: A CSS hex colour (#rgb, #rgba, #rrggbb, #rrggbbaa).
_HEX = re.compile(r"#([0-9a-fA-F]{3,4}|[0-9a-fA-F]{6}|[0-9a-fA-F]{8})")
#: The keywords of the defaults (every other name goes to tinycss2's table).
_COMMON = {"black": (0, 0, 0), "white": (255, 255, 255)}


def parse_colour(text: str):
    """(r, g, b, alpha) with channels in 0..255 and alpha in 0..1; ``"currentcolor"``; or None.

    >>> parse_colour("hsl(120, 100%, 25%)")
    (0.0, 127.5, 0.0, 1.0)
    >>> parse_colour("#f008")[3] == 0x88 / 255
    True
    >>> parse_colour("nonsense") is None
    True
    """
    text = text.strip()
    low = text.lower()
    if low == "currentcolor":
        return "currentcolor"
    m = _HEX.fullmatch(text)
    if m or low in _COMMON:  # the common cases, without importing tinycss2 (0.05 s): its arithmetic exactly
        if m:
            digits = m.group(1)
            step = 1 if len(digits) in (3, 4) else 2
            channels = [int(digits[k:k + step] * (3 - step), 16) / 255 for k in range(0, len(digits), step)]
        else:
            channels = [v / 255 for v in _COMMON[low]]
        alpha = channels.pop() if len(channels) == 4 else 1
        return (255.0 * _clamp(channels[0]), 255.0 * _clamp(channels[1]), 255.0 * _clamp(channels[2]),
                _clamp(alpha))
    from tinycss2.color4 import parse_color

    c = parse_color(text)
    if c is None or isinstance(c, str):
        return c
    r, g, b = c.to("srgb").coordinates
    return (255.0 * _clamp(r), 255.0 * _clamp(g), 255.0 * _clamp(b), _clamp(c.alpha))


def _clamp(v: float) -> float:
    return min(max(float(v), 0.0), 1.0)


def _finite(key: str, value: float) -> float:
    """``value``, or an InputError when a style number is NaN or infinite (``1e999``)."""
    if not math.isfinite(value):
        raise InputError(f"{key}=\"{value:g}\" is not a finite number; fix or remove it")
    return value


def _number(text: str | None, default: float, key: str = "opacity") -> float:
    """An opacity-like number (``0.5`` or ``50%``), clamped to [0, 1]; NaN or inf is an InputError."""
    if text is None:
        return default
    t = text.strip()
    try:
        v = float(t[:-1]) / 100 if t.endswith("%") else float(t)
    except ValueError:
        return default
    return _clamp(_finite(key, v))


class StyleSheet:
    """The declarations every element gets from the document's ``<style>`` sheets."""

    def __init__(self, root) -> None:
        self._by_element: dict[int, list[tuple[str, str, bool]]] = {}
        texts = [_text_of(e) for e in root.iter() if _local(e.tag) == "style"
                 and (e.get("type") or "text/css").strip().lower() in ("text/css", "")]
        texts = [t for t in texts if t.strip()]
        if texts:
            self._match(root, "\n".join(texts))

    def _match(self, root, css: str) -> None:
        import cssselect2
        import tinycss2

        matcher = cssselect2.Matcher()
        order = 0
        for rule in tinycss2.parse_stylesheet(css, skip_whitespace=True, skip_comments=True):
            if rule.type != "qualified-rule":
                continue  # @media, @font-face, @import: not applied
            try:
                selectors = cssselect2.compile_selector_list(rule.prelude)
            except cssselect2.SelectorError:
                continue  # a selector a browser would also drop
            decls = []
            for d in tinycss2.parse_blocks_contents(rule.content, skip_whitespace=True, skip_comments=True):
                if d.type == "declaration" and d.lower_name in _PROPS:
                    decls.append((d.lower_name, tinycss2.serialize(d.value).strip(), bool(d.important)))
            if not decls:
                continue
            for sel in selectors:
                matcher.add_selector(sel, (order, decls))
            order += 1
        for wrapper in cssselect2.ElementWrapper.from_xml_root(root).iter_subtree():
            found = matcher.match(wrapper)
            if found:
                found.sort(key=lambda m: (m[0], m[3][0]))  # specificity, then rule order
                self._by_element[id(wrapper.etree_element)] = [d for m in found for d in m[3][1]]

    def declarations(self, elem) -> list[tuple[str, str, bool]]:
        """(property, value, important) from the sheets for ``elem``, lowest priority first."""
        return self._by_element.get(id(elem), [])


def _local(tag) -> str:
    return tag.rpartition("}")[2] if isinstance(tag, str) else ""


def _text_of(elem) -> str:
    return "".join(elem.itertext())


def _style_attr(text: str | None) -> list[tuple[str, str, bool]]:
    out = []
    for decl in (text or "").split(";"):
        key, sep, value = decl.partition(":")
        if sep:
            important = "!important" in value
            out.append((key.strip().lower(), value.replace("!important", "").strip(), important))
    return out


def own_declarations(elem, sheet: StyleSheet | None) -> dict[str, str]:
    """The element's specified values, the cascade applied (no inheritance yet)."""
    out: dict[str, str] = {}
    for key in _PROPS:
        v = elem.get(key)
        if v is not None:
            out[key] = v.strip()
    rules = sheet.declarations(elem) if sheet is not None else []
    inline = _style_attr(elem.get("style"))
    for important in (False, True):
        for key, value, imp in (*rules, *inline):
            if imp == important and key in _PROPS:
                out[key] = value
    return out


def cascade(parent: dict[str, str], elem, sheet: StyleSheet | None) -> dict[str, str]:
    """Computed properties of ``elem`` given its parent's (``{}`` at the root).

    ``opacity`` in the result is the product along the ancestors (group
    opacity); ``display`` is the element's own.
    """
    own = own_declarations(elem, sheet)
    out = {k: parent.get(k, DEFAULTS[k]) for k in _INHERITED}
    out["transform-origin"] = own.get("transform-origin", "")
    for key, value in own.items():
        low = value.lower()
        if key not in _INHERITED:
            continue
        if low == "inherit":
            continue
        if low in ("initial", "unset"):
            out[key] = parent.get(key, DEFAULTS[key]) if low == "unset" else DEFAULTS[key]
            continue
        if key in ("fill", "stroke", "color") and not _valid_paint(value, key):
            continue  # an invalid value is ignored, as a browser does
        out[key] = value
    display = own.get("display", "inline").lower()
    out["display"] = "none" if display == "none" else "inline"
    op = own.get("opacity")
    inherited = float(parent.get("opacity", "1"))
    out["opacity"] = repr(inherited * (_number(op, 1.0) if op and op.lower() != "inherit" else 1.0))
    return out


def _valid_paint(value: str, key: str) -> bool:
    low = value.strip().lower()
    if key != "color" and (low == "none" or low.startswith("url(")):
        return True
    return parse_colour(value) is not None


@dataclass(frozen=True)
class Paint:
    """What a layer is painted with; equal paints make one layer.

    ``fill``/``stroke`` are (r, g, b) in 0..255 or None for no paint;
    ``fill_opacity``/``stroke_opacity`` include the colour's own alpha;
    ``opacity`` is the element's opacity times its ancestors'.
    """

    fill: tuple[float, float, float] | None = (0.0, 0.0, 0.0)
    fill_opacity: float = 1.0
    stroke: tuple[float, float, float] | None = None
    stroke_opacity: float = 1.0
    stroke_width: float = 1.0
    opacity: float = 1.0
    fill_rule: str = "nonzero"
    #: The file paints with ``currentColor`` (kept in the output, so the page's colour applies).
    fill_current: bool = False
    stroke_current: bool = False

    @property
    def fills(self) -> bool:
        """True when the fill draws something."""
        return self.fill is not None and self.fill_opacity > 0 and self.opacity > 0

    @property
    def strokes(self) -> bool:
        """True when the stroke draws something."""
        return self.stroke is not None and self.stroke_opacity > 0 and self.stroke_width > 0 and self.opacity > 0

    @property
    def visible(self) -> bool:
        return self.fills or self.strokes

    def key(self) -> tuple:
        """Hashable, rounded: paints with equal keys form one layer.

        The fill rule is not part of it: a layer's subpaths are oriented so
        that the nonzero rule draws what each part's own rule drew
        (:mod:`io_svg.layers`), so parts of one colour share a layer whatever
        their rules.
        """
        r = lambda c: None if c is None else tuple(round(v, _CHANNEL_DECIMALS) for v in c)
        return (r(self.fill), round(self.fill_opacity, 4), r(self.stroke) if self.strokes else None,
                round(self.stroke_opacity, 4) if self.strokes else None,
                round(self.stroke_width, 6) if self.strokes else None, round(self.opacity, 4),
                self.fill_current, self.stroke_current and self.strokes)

    def attributes(self) -> dict[str, str]:
        """SVG presentation attributes that draw this paint (defaults left out)."""
        out = {"fill": "currentColor" if self.fill_current and self.fill is not None else hex_colour(self.fill)}
        if self.fill is not None and self.fill_opacity != 1:
            out["fill-opacity"] = f"{self.fill_opacity:.4g}"
        out["fill-rule"] = self.fill_rule
        if self.strokes:
            out["stroke"] = "currentColor" if self.stroke_current else hex_colour(self.stroke)
            out["stroke-width"] = f"{self.stroke_width:.6g}"
            if self.stroke_opacity != 1:
                out["stroke-opacity"] = f"{self.stroke_opacity:.4g}"
        if self.opacity != 1:
            out["opacity"] = f"{self.opacity:.4g}"
        return out


def hex_colour(rgb) -> str:
    """``#rrggbb`` for (r, g, b) in 0..255 (:func:`hex_colours` of one colour); ``none`` for None."""
    if rgb is None:
        return "none"
    return hex_colours(np.array(rgb, dtype=np.float64)[:, None])[0]


def hex_colours(rgb: np.ndarray) -> list[str]:
    """``#rrggbb`` of each column (r, g, b) of ``rgb`` (3, k): each channel clamped to 0..255
    and rounded half to even; each distinct colour formatted once."""
    v = np.rint(np.minimum(np.maximum(rgb, 0.0), 255.0)).astype(np.int64)
    return _texts(v[0] * 65536 + v[1] * 256 + v[2], "#{:06x}")


def paint_of(props: dict[str, str], resolve_url=None) -> Paint:
    """The :class:`Paint` of computed properties ``props`` (see :func:`cascade`).

    ``resolve_url(text)`` turns a ``url(#id) [fallback]`` paint into a colour
    text or ``"none"`` (gradients: their first stop); without it, such paints
    use their fallback, else black.
    """
    colour = parse_colour(props.get("color", "black"))
    if not isinstance(colour, tuple):
        colour = (0.0, 0.0, 0.0, 1.0)

    def resolve(text: str):
        low = text.strip().lower()
        if low == "none":
            return None, 1.0
        if low == "currentcolor":
            return colour[:3], colour[3]
        if low.startswith("url("):
            text = resolve_url(text) if resolve_url is not None else (text.partition(")")[2].strip() or "black")
            if text.strip().lower() == "none":
                return None, 1.0
        c = parse_colour(text)
        if c == "currentcolor":
            c = colour
        if not isinstance(c, tuple):
            c = (0.0, 0.0, 0.0, 1.0)
        return c[:3], c[3]

    fill, fa = resolve(props.get("fill", "black"))
    stroke, sa = resolve(props.get("stroke", "none"))
    from .units import length

    text = props.get("stroke-width", "1")
    try:
        width = length(text, "", "stroke-width", 100.0, 1.0)
    except InputError:  # an unreadable width is ignored, as a browser does
        try:
            number = float(text.strip().rstrip("%").rstrip("px"))
        except ValueError:
            number = 1.0
        _finite("stroke-width", number)
        width = 1.0
    rule = props.get("fill-rule", "nonzero").strip().lower()
    current = lambda key: props.get(key, "").strip().lower() == "currentcolor"
    return Paint(
        fill_current=current("fill"), stroke_current=current("stroke"),
        fill=fill, fill_opacity=fa * _number(props.get("fill-opacity"), 1.0, "fill-opacity"),
        stroke=stroke, stroke_opacity=sa * _number(props.get("stroke-opacity"), 1.0, "stroke-opacity"),
        stroke_width=max(float(width or 0.0), 0.0), opacity=_number(props.get("opacity"), 1.0),
        fill_rule=rule if rule in ("nonzero", "evenodd") else "nonzero",
    )


def paint_ends(p0: Paint, p1: Paint, what: str):
    """``((colour, opacity) of p0, of p1)`` of the ``"fill"`` or ``"stroke"`` that
    :func:`paint_frames` mixes, or None when neither side paints it; a side without
    it takes the other's colour at opacity 0 (it fades)."""
    c0, c1 = getattr(p0, what), getattr(p1, what)
    o0, o1 = getattr(p0, f"{what}_opacity"), getattr(p1, f"{what}_opacity")
    if what == "stroke":
        c0, c1 = (c0 if p0.strokes else None), (c1 if p1.strokes else None)
    if c0 is None and c1 is None:
        return None
    if c0 is None:
        c0, o0 = c1, 0.0
    if c1 is None:
        c1, o1 = c0, 0.0
    return (c0, o0), (c1, o1)


def paint_frames(p0: Paint, p1: Paint, times) -> tuple[dict[str, str], dict[str, list[str]]]:
    """A layer's paint from ``p0`` to ``p1`` over ``times`` in [0, 1].

    Returns (attributes at the first frame, per-frame values of the
    attributes that change). Colours are mixed in sRGB; a paint missing on one side ("none")
    fades: the other side's colour with its opacity going to 0. Each value is
    ``(1 - t) a + t b``, computed for every frame at once (the same IEEE operations as
    one frame at a time) and each distinct number written once.
    """
    t = np.array([float(v) for v in times], dtype=np.float64)
    u = 1 - t
    columns: dict[str, list[str]] = {}  # attribute -> its value in every frame

    def mixed(a: float, b: float, fmt: str) -> list[str]:
        return _texts(u * a + t * b, fmt)

    for what in ("fill", "stroke"):
        ends = paint_ends(p0, p1, what)
        if ends is None:
            columns[what] = ["none"] * len(t)
            continue
        (c0, o0), (c1, o1) = ends
        if getattr(p0, f"{what}_current") and getattr(p1, f"{what}_current"):
            columns[what] = ["currentColor"] * len(t)
        else:
            columns[what] = hex_colours(np.stack([u * x + t * y for x, y in zip(c0, c1)]))
        columns[f"{what}-opacity"] = mixed(o0, o1, "{:.4g}")
        if what == "stroke":
            w0 = p0.stroke_width if p0.strokes else p1.stroke_width
            w1 = p1.stroke_width if p1.strokes else p0.stroke_width
            columns["stroke-width"] = mixed(w0, w1, "{:.6g}")
    columns["opacity"] = mixed(p0.opacity, p1.opacity, "{:.4g}")
    columns["fill-rule"] = [p0.fill_rule if v < 0.5 else p1.fill_rule for v in t.tolist()]  # switches halfway
    const: dict[str, str] = {}
    varying: dict[str, list[str]] = {}
    if not len(t):
        return const, varying
    defaults = {"fill-opacity": "1", "stroke-opacity": "1", "opacity": "1", "stroke": "none", "fill-rule": "-"}
    for k, vals in columns.items():
        if all(v == vals[0] for v in vals):
            if defaults.get(k) != vals[0]:
                const[k] = vals[0]
        else:
            varying[k] = vals
            const[k] = vals[0]  # the static value: what a renderer without SMIL shows
    return const, varying


def _texts(values: np.ndarray, fmt: str) -> list[str]:
    """``fmt.format(v)`` for every value, each distinct value formatted once."""
    seen: dict = {}
    return [seen[v] if v in seen else seen.setdefault(v, fmt.format(v)) for v in values.tolist()]
