"""io_svg.filmstrip: layout, hue colouring by correspondence, rows, degenerate frames."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from io_svg.filmstrip import CELL, HUE_BINS, filmstrip_svg, hue_colours, pick_frames

SVG = "{http://www.w3.org/2000/svg}"
SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)


def frames_of(P, T=5):
    """T frames of P growing from 1x to 2x about the origin."""
    return np.stack([(1 + t) * P for t in np.linspace(0, 1, T)])


def circle(n, r=1.0):
    a = 2 * np.pi * np.arange(n) / n
    return r * np.column_stack([np.cos(a), np.sin(a)])


@pytest.mark.parametrize("count,columns,expected", [
    (60, 4, [0, 20, 39, 59]),
    (7, 7, list(range(7))),
    (3, 7, [0, 1, 2]),
    (5, None, [0, 1, 2, 3, 4]),
    (2, 2, [0, 1]),
    (0, 3, []),
    (11, 3, [0, 5, 10]),
])
def test_pick_frames(count, columns, expected):
    assert pick_frames(count, columns) == expected


def test_pick_frames_needs_two_columns():
    with pytest.raises(ValueError, match="at least 2 frames, not 1"):
        pick_frames(10, 1)


def test_hue_colours_are_distinct_and_start_at_red():
    colours = hue_colours()
    assert len(colours) == HUE_BINS == len(set(colours))
    assert colours[0] == "#e62626"
    assert all(re.fullmatch(r"#[0-9a-f]{6}", c) for c in colours)


def parse(svg):
    root = ET.fromstring(svg)
    paths = root.findall(f"{SVG}path")
    texts = [t.text for t in root.findall(f"{SVG}text")]
    return root, paths, texts


def test_one_row_layout_and_captions():
    svg = filmstrip_svg([("", [frames_of(SQUARE, 9)])], times=np.linspace(0, 1, 9), columns=5)
    root, paths, texts = parse(svg)
    assert texts == ["t = 0", "t = 0.25", "t = 0.5", "t = 0.75", "t = 1"]
    w = float(root.get("width"))
    assert w == pytest.approx(12 + 5 * (CELL + 12))  # no label column without labels
    fill = paths[0]
    assert fill.get("fill") == "#e9e9ec" and fill.get("fill-rule") == "evenodd"
    assert fill.get("d").count("M") == 5  # one closed outline per drawn frame


def test_colour_follows_s_so_corresponding_edges_share_a_colour():
    n = 96
    P = circle(n)
    s = (np.arange(n) / n + 0.3) % 1.0  # a start shift: colours follow s, not the index
    svg = filmstrip_svg([("", [frames_of(P, 3)])], [s], columns=None)
    _, paths, _ = parse(svg)
    strokes = {p.get("stroke"): p.get("d") for p in paths[1:]}
    colours = hue_colours()
    # Vertex 0 has s = 0.3: its edge is in bin floor(0.3 * bins), in every frame.
    b = int(0.3 * HUE_BINS)
    d = strokes[colours[b]]
    assert d.count("M") == 3  # one run per frame
    assert len(strokes) == HUE_BINS  # 96 edges cover every bin


def test_rows_with_labels_and_flags():
    rows = [("regmorph", [frames_of(SQUARE)]), ("linear", [frames_of(SQUARE)])]
    flags = [np.zeros(5, bool), np.array([False, False, True, False, False])]
    svg = filmstrip_svg(rows, columns=None, flags=flags)
    root, paths, texts = parse(svg)
    assert texts == ["regmorph", "linear"]
    marks = [r for r in root.findall(f"{SVG}rect") if r.get("stroke") == "#d62728"]
    assert len(marks) == 1
    assert float(root.get("height")) == pytest.approx(12 + 2 * (CELL + 12))


def test_compound_shapes_draw_every_subpath():
    outer, inner = circle(40, 2.0), circle(30, 1.0)[::-1]
    svg = filmstrip_svg([("", [frames_of(outer), frames_of(inner)])], columns=3)
    _, paths, _ = parse(svg)
    assert paths[0].get("d").count("M") == 6


def test_non_finite_frames_are_left_out_and_said_so():
    F = frames_of(SQUARE, 3)
    F[1, 2] = np.nan
    svg = filmstrip_svg([("angle-length", [F])], columns=None)
    _, paths, texts = parse(svg)
    assert "not finite" in texts
    assert paths[0].get("d").count("M") == 2


def test_all_frames_share_one_scale():
    F = frames_of(SQUARE, 2)  # 1x then 2x
    svg = filmstrip_svg([("", [F])], columns=None)
    _, paths, _ = parse(svg)
    subs = re.findall(r"M([^Z]*)Z", paths[0].get("d"))
    sizes = []
    for sub in subs:
        xy = np.array(re.split(r"[\sL]+", sub.strip()), float).reshape(-1, 2)
        sizes.append(np.ptp(xy[:, 0]))
    assert sizes[1] == pytest.approx(2 * sizes[0], rel=1e-3)


def test_deterministic():
    rows = [("a", [frames_of(circle(50))])]
    assert filmstrip_svg(rows, times=np.linspace(0, 1, 5)) == filmstrip_svg(rows, times=np.linspace(0, 1, 5))


@pytest.mark.parametrize("rows,match", [
    ([], "at least one row"),
    ([("a", [np.zeros((3, 4, 2))]), ("b", [np.zeros((2, 4, 2))])], "row 'b'.*T = 3"),
    ([("a", [np.zeros((4, 2))])], "row 'a'"),
])
def test_bad_rows(rows, match):
    with pytest.raises(ValueError, match=match):
        filmstrip_svg(rows)
