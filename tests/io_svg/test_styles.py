"""Styles as a browser reads them (issue 11): the cascade, inheritance, colours, opacities."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from io_svg.read import read_shape
from io_svg.styles import Paint, paint_frames, parse_colour

from .iosvg_common import svg

SQUARE = 'd="M0 0 h10 v10 h-10 z"'


def paint(body: str, head: str = "") -> dict:
    """Attributes of the first layer's paint for a document ``head + body``."""
    return read_shape(svg(head + body)).layers[0].paint.attributes()


@pytest.mark.parametrize("text, rgba", [
    ("red", (255.0, 0.0, 0.0, 1.0)),
    ("#0f0", (0.0, 255.0, 0.0, 1.0)),
    ("#0000ff80", (0.0, 0.0, 255.0, 128 / 255)),
    ("rgb(10, 20, 30)", (10.0, 20.0, 30.0, 1.0)),
    ("rgb(10 20 30 / 50%)", (10.0, 20.0, 30.0, 0.5)),
    ("hsl(120, 100%, 25%)", (0.0, 127.5, 0.0, 1.0)),
    ("rebeccapurple", (102.0, 51.0, 153.0, 1.0)),
    ("transparent", (0.0, 0.0, 0.0, 0.0)),
])
def test_every_css_colour_syntax(text, rgba):
    assert parse_colour(text) == pytest.approx(rgba)


CASCADE = [
    # (document body, expected paint attributes)
    ("<style>.a{fill:#E94E1B}</style>" f'<path class="a" {SQUARE}/>', {"fill": "#e94e1b"}),
    ("<style>#p{fill:red} .a{fill:blue}</style>" f'<path id="p" class="a" {SQUARE}/>', {"fill": "#ff0000"}),
    ("<style>g .a{fill:red}</style>" f'<g><path class="a" {SQUARE}/></g>', {"fill": "#ff0000"}),
    ("<style>path{fill:red}</style>" f'<path fill="blue" {SQUARE}/>', {"fill": "#ff0000"}),  # CSS beats attribute
    ("<style>path{fill:red}</style>" f'<path style="fill:blue" {SQUARE}/>', {"fill": "#0000ff"}),
    ("<style>path{fill:red !important}</style>" f'<path style="fill:blue" {SQUARE}/>', {"fill": "#ff0000"}),
    ('<style type="text/less">path{fill:red}</style>' f'<path {SQUARE}/>', {"fill": "#000000"}),
    (f'<g fill="green"><path {SQUARE}/></g>', {"fill": "#008000"}),
    (f'<g fill="green"><path fill="inherit" {SQUARE}/></g>', {"fill": "#008000"}),
    (f'<g color="#123456"><path fill="currentColor" {SQUARE}/></g>', {"fill": "currentColor"}),
    (f'<path fill="nonsense" {SQUARE}/>', {"fill": "#000000"}),  # an invalid value is ignored
    (f'<g opacity="0.5"><path opacity="0.5" fill-opacity="0.4" {SQUARE}/></g>',
     {"fill": "#000000", "fill-opacity": "0.4", "opacity": "0.25"}),
    (f'<path fill="#ff000080" {SQUARE}/>', {"fill": "#ff0000", "fill-opacity": "0.502"}),
    (f'<path fill="none" stroke="red" stroke-width="2" {SQUARE}/>',
     {"fill": "none", "stroke": "#ff0000", "stroke-width": "2"}),
    (f'<g transform="scale(3)"><path fill="none" stroke="red" {SQUARE}/></g>',
     {"fill": "none", "stroke": "#ff0000", "stroke-width": "3"}),  # widths in document units
]


@pytest.mark.parametrize("body, expected", CASCADE, ids=[c[0][:50] for c in CASCADE])
def test_cascade_and_inheritance(body, expected):
    got = paint(body)
    got.pop("fill-rule")
    assert got == expected


@pytest.mark.parametrize("body, n", [
    (f'<path {SQUARE}/><path fill="none" {SQUARE}/>', 1),
    (f'<path {SQUARE}/><g display="none"><path {SQUARE}/></g>', 1),
    (f'<path {SQUARE}/><g visibility="hidden"><path {SQUARE}/></g>', 1),
    (f'<path {SQUARE}/><g visibility="hidden"><path visibility="visible" {SQUARE}/></g>', 2),
    (f'<path {SQUARE}/><path opacity="0" {SQUARE}/>', 1),
    (f'<path {SQUARE}/><path fill-opacity="0" {SQUARE}/>', 1),
    (f'<path {SQUARE}/><mask><path {SQUARE}/></mask><marker><path {SQUARE}/></marker>', 1),
])
def test_invisible_things_are_skipped(body, n):
    assert len(read_shape(svg(body)).subpaths) == n


def test_layers_by_paint_in_paint_order():
    body = (f'<path fill="red" {SQUARE}/><path fill="blue" d="M20 0 h5 v5 h-5 z"/>'
            f'<path fill="#f00" d="M40 0 h5 v5 h-5 z"/>')
    shape = read_shape(svg(body))
    assert [(layer.paint.attributes()["fill"], len(layer.oriented)) for layer in shape.layers] == [
        ("#ff0000", 2), ("#0000ff", 1)]


def test_use_symbol_nested_svg_positions():
    body = ('<defs><symbol id="s" viewBox="0 0 10 10"><rect width="10" height="10"/></symbol></defs>'
            '<use href="#s" x="20" y="30" width="5" height="5"/>'
            '<svg x="50" y="50" width="20" height="20" viewBox="0 0 10 10"><rect width="10" height="10"/></svg>')
    shape = read_shape(svg(body))
    boxes = [tuple(round(v, 9) for v in p.bbox()) for p in shape.subpaths]
    assert boxes == [(20, 25, 30, 35), (50, 70, 50, 70)]  # (xmin, xmax, ymin, ymax)


def test_paint_frames_animate_only_what_differs():
    const, varying = paint_frames(Paint(fill=(255, 0, 0)), Paint(fill=(0, 0, 255), fill_opacity=0.5), [0, 0.5, 1])
    assert const == {"fill": "#ff0000", "fill-opacity": "1", "fill-rule": "nonzero"}
    assert varying == {"fill": ["#ff0000", "#800080", "#0000ff"], "fill-opacity": ["1", "0.75", "0.5"]}


def test_hex_colour_clamps_and_rounds_half_to_even():
    """One colour and many (paint_frames' columns) are the one formula: clamped to 0..255,
    rounded half to even (as Python's round and np.rint), two hex digits a channel."""
    from io_svg.styles import hex_colour, hex_colours

    assert hex_colour((254.5, 0.5, 1.5)) == "#fe0002"
    assert hex_colour([-3.0, 300.0, 127.5]) == "#00ff80"
    assert hex_colour((float("inf"), -float("inf"), 15.499999999999998)) == "#ff000f"
    assert hex_colour(None) == "none"
    assert hex_colours(np.array([[254.5, 0.0], [0.5, 16.0], [1.5, 255.0]])) == ["#fe0002", "#0010ff"]


def frame_by_frame(p0, p1, times):
    """paint_frames as its definition reads: every frame's attributes one at a time, then
    what stays the same (unless it is the default) and what changes."""
    from io_svg.styles import hex_colour, paint_ends

    frames = []
    for t in map(float, times):
        attrs = {}
        for what in ("fill", "stroke"):
            ends = paint_ends(p0, p1, what)
            if ends is None:
                attrs[what] = "none"
                continue
            (c0, o0), (c1, o1) = ends
            same = getattr(p0, f"{what}_current") and getattr(p1, f"{what}_current")
            attrs[what] = "currentColor" if same else hex_colour([(1 - t) * x + t * y for x, y in zip(c0, c1)])
            attrs[f"{what}-opacity"] = f"{(1 - t) * o0 + t * o1:.4g}"
            if what == "stroke":
                w0, w1 = (p0 if p0.strokes else p1).stroke_width, (p1 if p1.strokes else p0).stroke_width
                attrs["stroke-width"] = f"{(1 - t) * w0 + t * w1:.6g}"
        attrs["opacity"] = f"{(1 - t) * p0.opacity + t * p1.opacity:.4g}"
        attrs["fill-rule"] = p0.fill_rule if t < 0.5 else p1.fill_rule
        frames.append(attrs)
    defaults = {"fill-opacity": "1", "stroke-opacity": "1", "opacity": "1", "stroke": "none", "fill-rule": "-"}
    const, varying = {}, {}
    for k in dict.fromkeys(k for f in frames for k in f):
        vals = [f[k] for f in frames]
        if len(set(vals)) > 1:
            varying[k] = vals
            const[k] = vals[0]
        elif defaults.get(k) != vals[0]:
            const[k] = vals[0]
    return const, varying


colours = st.one_of(st.none(), st.tuples(*[st.sampled_from([0.0, 0.5, 25.5, 127.5, 254.5, 255.0, 17.0])] * 3),
                    st.tuples(*[st.floats(-10, 270)] * 3))
paints = st.builds(Paint, fill=colours, fill_opacity=st.floats(0, 1), stroke=colours, stroke_opacity=st.floats(0, 1),
                   stroke_width=st.sampled_from([0.0, 1.0, 2.5]), opacity=st.floats(0, 1),
                   fill_rule=st.sampled_from(["nonzero", "evenodd"]), fill_current=st.booleans(),
                   stroke_current=st.booleans())


@settings(max_examples=150, deadline=None)
@given(p0=paints, p1=paints, times=st.lists(st.floats(-0.3, 1.3), max_size=40), same=st.booleans())
def test_property_paint_frames_are_frame_by_frame(p0, p1, times, same):
    """All frames at once give every frame's values as one frame at a time does (half-way colours,
    times past the ends as overshooting easings give)."""
    p1 = p0 if same else p1
    assert paint_frames(p0, p1, times) == frame_by_frame(p0, p1, times)


def test_hex_colours_without_tinycss2_are_exactly_tinycss2s():
    """parse_colour reads hex colours, black, white and currentColor itself (no tinycss2 import): the same
    values as tinycss2, every form."""
    import random

    from tinycss2.color4 import parse_color

    rng = random.Random(11)
    texts = [f"#{v:03x}" for v in range(0x1000)] + [f"#{v:04X}" for v in range(0, 0x10000, 97)]
    texts += [f"#{rng.getrandbits(24):06x}" for _ in range(2000)] + [f"#{rng.getrandbits(32):08X}" for _ in range(2000)]
    texts += [" #abc ", "#abcde", "#ab", "#abcdefg", "#ggg", "#1234567", "currentColor", " CURRENTCOLOR",
              "currentcolour", "red", "transparent", "black", "White", " BLACK "]
    for text in texts:
        c = parse_color(text.strip())
        want = c if c is None or isinstance(c, str) else tuple(
            [255.0 * min(max(float(v), 0.0), 1.0) for v in c.to("srgb").coordinates]
            + [min(max(float(c.alpha), 0.0), 1.0)])
        assert parse_colour(text) == want, text
