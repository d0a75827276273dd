"""Every note and error of reading whole drawings (issue 11), through the CLI.

Each case writes a small SVG, runs ``regmorph morph`` and checks the exit code,
the exact line on stderr, and that nothing is written on error.
"""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

HEAD = '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" viewBox="0 0 20 20">'
SQUARE = '<path d="M2 2 H18 V18 H2 Z"/>'
CIRCLE = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 20"><circle cx="10" cy="10" r="8"/></svg>'


def _files(tmp_path, body):
    src, tgt = tmp_path / "a.svg", tmp_path / "b.svg"
    src.write_text(HEAD + body + "</svg>")
    tgt.write_text(CIRCLE)
    return src, tgt


def _run(*argv):
    return CliRunner().invoke(main, ["morph", *map(str, argv)])


NOTES = [
    ("no Z, filled", '<path d="M2 2 H18 V18 H2"/>',
     "path #1: closed subpath 0 (no Z) as a renderer fills it"),
    ("text, image", SQUARE + '<text x="1" y="5">hi</text><image href="x.png" width="2" height="2"/>'
     '<path d="M1 1 L5 5" fill="none" stroke="red"/>',
     "skipped what cannot be morphed: text #1 (a <text>), image #1 (an <image>)"),
    ("a subpath without area", '<path d="M2 2 H18 V18 H2 Z M3 3 L6 6 Z"/>',
     "path #1: dropped subpath 1, which encloses no area"),
    ("an element without area", SQUARE + '<path d="M1 1 L9 9 Z"/>',
     "skipped what draws nothing: path #2 (no area)"),
    ("an overshoot before Z", '<path d="M2 2 H18 V18 H2 V1.99 Z"/>',
     "path #1: removed segment 5 at (2, 1.99), a 0.01-unit spike that doubles back (rounding)"),
    ("a spike mid-path", '<path d="M2 2 H18 V18.01 V18 H2 Z"/>',
     "path #1: removed segment 3 at (18, 18.01), a 0.01-unit spike that doubles back (rounding)"),
    ("a use without target", SQUARE + '<use href="#nope"/>',
     "skipped use #1: it refers to '#nope', which is not an element of this file"),
    ("an element a renderer leaves out", SQUARE + '<circle cx="5" cy="5"/>',
     "skipped circle #1, which cannot be drawn: it has no r; expected a positive radius"),
    ("a hair that runs back along the outline", '<path d="M2 2 L18 2 L18 18 L18 10 L2 10 Z"/>',
     "path #1: removed segment 3 at (18, 18), a 8-unit hair that runs back along the outline (it encloses no "
     "area)"),
    ("a longer piece back over a hair", '<path d="M2 2 H18 V10 H21 H14 V18 H2 Z"/>',
     "path #1: removed segment 3 at (21, 10), a 3-unit hair that runs back along the outline (it encloses no "
     "area)"),
    ("a subpath of nothing but hairs", '<path d="M2 2 H18 V18 H2 Z M5 5 L10 5 L5 5 L5 9 Z"/>',
     "path #1: dropped subpath 1, which encloses no area"),
    ("a spike inside a cubic", '<path d="M18 2 C18.001 2 10 2.01 2 2 V18 H18 Z"/>',
     "path #1: removed a spike inside segment 1 near (18, 2), where it doubles back by less than 0.016 units "
     "(rounding)"),
    ("a layer without partner", '<rect x="2" y="2" width="16" height="16"/>'
     '<rect x="5" y="5" width="4" height="4" fill="red"/>',
     "the layer painted #ff0000 (rect #2) has no partner in the target; it shrinks into its centre, "
     "fading out"),
]


@pytest.mark.parametrize("body, note", [c[1:] for c in NOTES], ids=[c[0] for c in NOTES])
def test_note(tmp_path, body, note):
    src, tgt = _files(tmp_path, body)
    out = tmp_path / "o.svg"
    result = _run(src, tgt, "-o", out, "--frames", "3")
    assert result.exit_code == 0, result.output
    assert f"Note: {src}: {note}" in result.stderr.splitlines()
    assert out.exists()


ERRORS = [
    ("only stroked, open", '<path d="M2 2 L18 2 L18 18" fill="none" stroke="black"/>', ("--strokes", "centerline"),
     "path #1 is an open path that is only stroked (it has no Z and no fill): regmorph morphs closed "
     "outlines; closing it silently would change the shape: add Z to close it, or convert the stroke to a "
     "path (Inkscape: Stroke to Path)"),
    ("a real cusp", '<path d="M2 10 L10 10 A4 4 0 0 1 10 2 L2 2 Z"/>', (),
     "path #1, segment 2 at (10, 10) is a cusp: the outline turns back on itself there; regmorph morphs "
     "outlines without cusps: round the point or remove the back-and-forth, or pass --cusps cut to cut its "
     "tip off"),
    ("a real cusp inside a cubic", '<path d="M2 12 C18 20 2 20 18 12 V2 H2 Z"/>', (),
     "path #1, segment 1 at (10, 18) has a cusp inside the segment: its direction reverses there; regmorph "
     "morphs outlines without cusps: smooth it or split it there, or pass --cusps cut to cut its tip off"),
    ("nothing visible", '<path d="M2 2 H18 V18 H2 Z" fill="none"/>', (),
     "no visible shape: path #1 draws nothing (no fill and no stroke, or hidden); give it a fill, "
     "or --select it by id"),
    ("a use cycle", '<g id="a"><use href="#a"/></g>', (),
     "use #1 refers to #a, which contains the use itself (a reference cycle)"),
    ("an unknown id", SQUARE + '<g id="g"><rect width="3" height="3"/></g>', ("--select", "zz"),
     "no element with id 'zz' draws a shape; the file has ids g and 2 visible shapes (1..2)"),
    ("a shape number too big", SQUARE, ("--source-select", "3"),
     "no visible shape number 3; the file has no ids and 1 visible shape"),
    ("a text by id", SQUARE + '<text id="t">x</text>', ("--source-select", "#t"),
     '<text id="t"> is a <text> element, which regmorph cannot read; convert it to a path first '
     "(e.g. Inkscape: Object to Path)"),
    ("a selected open stroke", SQUARE + '<path id="o" d="M1 1 L5 5" fill="none" stroke="red"/>',
     ("--source-select", "o", "--strokes", "centerline"),
     '<path id="o"> is an open path that is only stroked (subpath 0 has no Z and no fill): regmorph morphs '
     "closed outlines; closing it silently would change the shape: add Z to close it, or convert the "
     "stroke to a path (Inkscape: Stroke to Path)"),
]


def test_open_stroke_skipped_as_centerline(tmp_path):
    """``--strokes centerline``: an open stroked path is skipped with a note (the default outlines it)."""
    body = SQUARE + '<text x="1" y="5">hi</text><path d="M1 1 L5 5" fill="none" stroke="red"/>'
    src, tgt = _files(tmp_path, body)
    out = tmp_path / "o.svg"
    result = _run(src, tgt, "-o", out, "--frames", "3", "--strokes", "centerline")
    assert result.exit_code == 0, result.output
    assert (f"Note: {src}: skipped what cannot be morphed: text #1 (a <text>), path #2 (an open stroked path)"
            in result.stderr.splitlines())
    result = _run(src, tgt, "-o", out, "--frames", "3")
    assert result.exit_code == 0, result.output
    assert (f"Note: {src}: the layer painted #ff0000 (path #2) has no partner in the target; "
            f"it shrinks into its centre, fading out") in result.stderr.splitlines()


@pytest.mark.parametrize("body, options, error", [c[1:] for c in ERRORS], ids=[c[0] for c in ERRORS])
def test_error(tmp_path, body, options, error):
    src, tgt = _files(tmp_path, body)
    out = tmp_path / "o.svg"
    result = _run(src, tgt, "-o", out, *options)
    assert result.exit_code == 1, result.output
    assert result.stderr.splitlines() == [f"Error: {src}: {error}"]
    assert not out.exists()


@pytest.mark.parametrize("view_box, body, error", [
    ("1e300 0 20 20", '<circle cx="10" cy="10" r="8"/>',
     "--fit viewbox puts the drawing at coordinates up to 1e+300 and 16 units across; "
     "regmorph needs sizes and coordinates between 1e-100 and 1e+100: check the viewBox, or use --fit bbox"),
    # 1e23 from the origin: within the coordinate limit, but the 16-unit drawing placed there
    # keeps no digit of its own (its points coincide): refused, as too far.
    ("1e23 0 24 24", '<path d="M1 1 H23 V23 A 2 2 0 0 1 21 23 H1 Z"/>',
     "--fit viewbox puts the drawing 18.6 units across at coordinates up to 8.33e+22, where its "
     "points lose their precision (a drawing needs to be at least 1e-09 of its coordinates across): check the "
     "viewBox, or use --fit bbox"),
])
def test_fit_that_loses_precision(tmp_path, view_box, body, error):
    far = tmp_path / "far.svg"
    far.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{view_box}">{body}</svg>')
    src, _ = _files(tmp_path, SQUARE)
    out = tmp_path / "o.svg"
    result = _run(src, far, "-o", out)
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [f"Error: {far}: {error}"]
    assert not out.exists()


def test_select_a_group_a_number_and_per_file(tmp_path):
    body = ('<path id="p" d="M2 2 H18 V18 H2 Z"/><g id="g"><rect x="1" y="1" width="3" height="3" fill="red"/>'
            '<circle cx="15" cy="15" r="3" fill="red"/></g>')
    src, tgt = _files(tmp_path, body)
    for sel, subpaths, element in [("g", 2, '<g id="g">'), ("#g", 2, '<g id="g">'), ("p", 1, '<path id="p">'),
                                   ("3", 1, "circle #1")]:
        report = tmp_path / f"r{sel.strip('#')}.json"
        result = _run(src, tgt, "--source-select", sel, "-o", tmp_path / "o.svg", "--frames", "2", "-q",
                      "--report", report)
        assert result.exit_code == 0, result.output
        import json

        data = json.loads(report.read_text())
        assert (data["inputs"]["source"]["subpaths"], data["inputs"]["source"]["element"]) == (subpaths, element)
        assert data["inputs"]["target"]["element"] == "circle #1"
    # --select applies to both files; --target-select overrides it for the target
    result = _run(src, src, "--select", "g", "--target-select", "p", "-o", tmp_path / "o.svg", "--frames", "2",
                  "-q", "--report", tmp_path / "both.json")
    assert result.exit_code == 0, result.output
    data = json.loads((tmp_path / "both.json").read_text())
    assert (data["inputs"]["source"]["element"], data["inputs"]["target"]["element"]) == ('<g id="g">', '<path id="p">')


def test_fit_modes_and_the_box(tmp_path):
    import json
    import re

    big = tmp_path / "big.svg"  # the same circle in a 100-unit box, off-centre
    big.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64" viewBox="-50 -50 100 100">'
                   '<circle cx="0" cy="0" r="40"/></svg>')
    src, _ = _files(tmp_path, SQUARE)
    for fit, scale in [("viewbox", 0.2), ("bbox", 0.2), ("none", 1.0)]:
        out, report = tmp_path / f"{fit}.svg", tmp_path / f"{fit}.json"
        result = _run(src, big, "--fit", fit, "-o", out, "--frames", "2", "-q", "--report", report)
        assert result.exit_code == 0, result.output
        data = json.loads(report.read_text())
        assert data["fit"]["mode"] == fit and data["fit"]["scale"] == pytest.approx(scale)
        head = out.read_text()[:out.read_text().index(">")]
        assert 'viewBox="0 0 20 20"' in head  # the source's box, whatever the fit
        assert not re.search(r'\swidth=', head)  # the source has no width: none is written
    # viewbox: the target's box centred onto the source's: (0, 0) -> (10, 10)
    data = json.loads((tmp_path / "viewbox.json").read_text())
    assert data["fit"]["translate"] == pytest.approx([10.0, 10.0])


def test_cusp_inside_a_segment_names_its_file_either_way(tmp_path):
    """The file with the cusp is named, and its segment numbered as in its path data, whether
    it is the source or the target (the matching meets the cusp first either way)."""
    cusp, plain = tmp_path / "cusp.svg", tmp_path / "plain.svg"
    cusp.write_text(HEAD + '<path d="M2 12 C18 20 2 20 18 12 V2 H2 Z"/><path d="M3 3 H5 V5 H3 Z"/></svg>')
    plain.write_text(HEAD + '<path d="M2 2 H18 V18 H2 Z"/><path d="M3 3 H6 V6 H3 Z"/></svg>')
    line = (f"Error: {cusp}: path #1, segment 1 at (10, 18) has a cusp inside the segment: its direction "
            f"reverses there; regmorph morphs outlines without cusps: smooth it or split it there, or pass "
            f"--cusps cut to cut its tip off")
    for a, b in ((cusp, plain), (plain, cusp)):
        out = tmp_path / "o.svg"
        result = _run(a, b, "-o", out)
        assert result.exit_code == 1, result.output
        assert result.stderr.splitlines() == [line]
        assert not out.exists()


CUTS = [
    ("at joints", '<path d="M2 10 L10 10 A4 4 0 0 1 10 2 L2 2 Z"/>',
     ["path #1: cut the tip off the cusp of segment 2 at (10, 10), 0.04 units deep (--cusps cut)",
      "path #1: cut the tip off the cusp of segment 3 at (10, 2), 0.04 units deep (--cusps cut)"]),
    ("inside a cubic", '<path d="M2 12 C18 20 2 20 18 12 V2 H2 Z"/>',
     ["path #1: cut the tip off the cusp of segment 1 at (10, 18), 0.09 units deep (--cusps cut)"]),
]


@pytest.mark.parametrize("body, notes", [c[1:] for c in CUTS], ids=[c[0] for c in CUTS])
@pytest.mark.parametrize("command", ["morph", "check"])
def test_cusps_cut(tmp_path, body, notes, command):
    """``--cusps cut``: the refused cusps are cut, each said in a note; ``check`` agrees."""
    src, tgt = _files(tmp_path, body)
    out = tmp_path / "o.svg"
    args = [command, str(src), str(tgt), "--cusps", "cut"] + (["-o", str(out), "--frames", "3"] if command == "morph"
                                                                else [])
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    lines = result.stderr.splitlines()
    for note in notes:
        assert f"Note: {src}: {note}" in lines
    assert sum("cut the tip off" in line for line in lines) == len(notes)
    if command == "morph":
        assert out.exists()
