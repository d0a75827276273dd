"""Issue 3, "Done when", tried as a new user would: ``regmorph morph`` on real files.

- DejaVu Sans 'O' -> DejaVu Serif 'O': the hole stays a hole in every frame;
- two simple-icons logos with 2 and 3 subpaths: refused with one line naming
  the unpaired subpath, morphed with ``--unpaired shrink``;
- DejaVu Sans 'S' -> DejaVu Serif 'S' with anchors placed by hand
  (``--correspondence anchors``), and the three bad-anchor files of
  ``tests/data/anchors``;
- ``--select``, ``--subpath``, ``--align position|none``, ``--correspondence nodes``;
- style: fill animated between two colours, stroke kept, ``currentColor`` kept.

Every run goes through click's CliRunner; every successful run writes nothing
to stdout and every frame of its output is regular (a constant turning number
per subpath, and ``turning_number`` raises on a frame that is not regular).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from regmorph_cli.main import main
from morphcore import turning_number

from .svg_output import polygons_of

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"
BAD_ANCHORS = ROOT / "tests" / "data" / "anchors"
SVG = "{http://www.w3.org/2000/svg}"

O_SANS, O_SERIF = "samples/dejavusans-O.svg", "samples/dejavuserif-O.svg"
SI_2, SI_3 = "samples/si-elevenlabs.svg", "samples/si-simpleanalytics.svg"
S_ANCH_SANS, S_ANCH_SERIF = "samples/anchors-dejavusans-S.svg", "samples/anchors-dejavuserif-S.svg"
S_SANS, S_SERIF = "samples/dejavusans-S.svg", "samples/dejavuserif-S.svg"

#: The hand-placed anchors of the two anchor samples (their circles' centres).
ANCHORS_SANS = {"top-outer": (1096, 457), "top-inner": (1096, 654),
                "bottom-outer": (141, 1835), "bottom-inner": (141, 1627)}
ANCHORS_SERIF = {"top-outer": (1178, 469), "top-inner": (1065, 787),
                 "bottom-outer": (190, 1829), "bottom-inner": (305, 1490)}


@pytest.fixture(autouse=True)
def _in_checkout(monkeypatch):
    """Run from the checkout so that file names in messages are the README's."""
    monkeypatch.chdir(ROOT)


def run(*args: str) -> "click.testing.Result":  # noqa: F821
    return CliRunner().invoke(main, ["morph", *args])


def ok(*args: str):
    result = run(*args)
    assert result.exit_code == 0, result.output
    assert result.stdout == ""
    assert "Traceback" not in result.stderr
    return result


def error_line(*args: str) -> str:
    """Run a morph that must fail; return its single stderr line."""
    result = run(*args)
    assert result.exit_code == 1, result.output
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    return lines[0]


# ---------------------------------------------------------------- reading the output


def output_path(out: Path) -> ET.Element:
    paths = ET.fromstring(out.read_text()).findall(f".//{SVG}path")
    assert len(paths) == 1  # one path holds every subpath (anchor markers are not drawn)
    return paths[0]


def frames_of(out: Path) -> list[list[np.ndarray]]:
    anim = output_path(out).find(f"{SVG}animate[@attributeName='d']")
    assert anim is not None
    return [polygons_of(d) for d in anim.get("values").split(";")]


def assert_every_frame_regular(frames: list[list[np.ndarray]], subpaths: int) -> None:
    taus = [turning_number(P) for P in frames[0]]
    assert len(taus) == subpaths
    for polys in frames:
        assert len(polys) == subpaths
        assert [turning_number(P) for P in polys] == taus


def winding(p, poly: np.ndarray) -> int:
    """Winding number of closed polygon ``poly`` around point ``p``."""
    x, y = poly[:, 0] - p[0], poly[:, 1] - p[1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    up = (y <= 0) & (yn > 0) & (cross > 0)
    down = (y > 0) & (yn <= 0) & (cross < 0)
    return int(np.count_nonzero(up) - np.count_nonzero(down))


def area(P: np.ndarray) -> float:
    x, y = P[:, 0], P[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def segments_cross(A: np.ndarray, B: np.ndarray) -> bool:
    """Whether any edge of closed polygon A properly crosses any edge of B."""
    a0, a1 = A, np.roll(A, -1, axis=0)
    b0, b1 = B, np.roll(B, -1, axis=0)

    def orient(p, q, r):
        return ((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    P, Q = a0[:, None, :], a1[:, None, :]
    R, S = b0[None, :, :], b1[None, :, :]
    d1, d2 = orient(P, Q, R), orient(P, Q, S)
    d3, d4 = orient(R, S, P), orient(R, S, Q)
    return bool(np.any((d1 * d2 < 0) & (d3 * d4 < 0)))


# --------------------------------------------------------------------- O -> O, holes


def test_dejavu_o_holes_stay_holes_in_every_frame(tmp_path):
    out = tmp_path / "o.svg"
    ok(O_SANS, O_SERIF, "-o", str(out), "--frames", "11")
    path = output_path(out)
    assert path.get("fill-rule") == "nonzero"  # the source's fill-rule
    frames = frames_of(out)
    assert len(frames) == 11
    assert_every_frame_regular(frames, 2)
    for polys in frames:
        outer, hole = sorted(polys, key=lambda P: abs(area(P)), reverse=True)
        # drawn in opposite directions: under nonzero the hole is not filled
        assert np.sign(area(outer)) == -np.sign(area(hole))
        centre = hole.mean(axis=0)
        assert winding(centre, hole) != 0  # the hole's centre is inside the hole...
        assert winding(centre, outer) != 0  # ...and inside the outer contour...
        assert winding(centre, outer) + winding(centre, hole) == 0  # ...so it stays unpainted
        # the whole hole lies inside the outer contour and the two never cross
        assert all(winding(p, outer) != 0 for p in hole)
        assert not segments_cross(outer, hole)
        # a point of the ring (between the two leftmost points) is painted
        ring = (outer[outer[:, 0].argmin()] + hole[hole[:, 0].argmin()]) / 2
        assert winding(ring, outer) + winding(ring, hole) != 0


# ------------------------------------------------------- simple-icons, 2 vs 3 subpaths


def test_simple_icons_different_subpath_counts_are_refused_with_unpaired_refuse(tmp_path):
    out = tmp_path / "si.svg"
    line = error_line(SI_2, SI_3, "--unpaired", "refuse", "-o", str(out))
    assert line == (
        f"Error: {SI_3}: the source has 2 outer contours and the target 3 outer contours; target "
        "subpath 0 has no partner (matched as trees by position, size and overlap). Leave out "
        "--unpaired refuse to let unmatched parts be born and die inside the part they belong to, "
        "or use --subpath K to morph one subpath"
    )
    assert not out.exists()


def test_simple_icons_different_counts_morph_by_default_every_frame_regular(tmp_path):
    out = tmp_path / "si.svg"
    result = ok(SI_2, SI_3, "-o", str(out), "--frames", "9")
    assert (f"Note: {SI_3}: target subpath 0 is born from source subpath 0 (the partner of its "
            "nearest neighbour)") in result.stderr
    frames = frames_of(out)
    assert_every_frame_regular(frames, 3)
    # the short left-hand bar (matched by size and position: the two tall bars go to the
    # middle and right ones) grows from (almost) a point
    sizes = [float(np.ptp(polys[2], axis=0).max()) for polys in frames]
    assert sizes[0] < 0.05 and sizes[-1] == pytest.approx(10.98, abs=0.01)
    assert np.all(np.diff(sizes) > 0)
    x0, x1 = frames[-1][2][:, 0].min(), frames[-1][2][:, 0].max()
    assert (x0, x1) == pytest.approx((1.02, 4.87), abs=1e-2)


def test_simple_icons_reversed_in_reverse_direction_shrinks(tmp_path):
    out = tmp_path / "si.svg"
    result = ok(SI_3, SI_2, "-o", str(out), "--frames", "5", "-q")
    assert result.stderr == ""  # -q: no notes
    frames = frames_of(out)
    assert_every_frame_regular(frames, 3)
    assert float(np.ptp(frames[-1][0], axis=0).max()) < 0.05  # source subpath 0 dies (the reverse of its birth)


# ---------------------------------------------------------------- anchors by hand


def test_anchors_by_hand_land_on_corresponding_vertices(tmp_path):
    out = tmp_path / "s.svg"
    # --fit none: the anchors are compared in the files' own units
    ok(S_ANCH_SANS, S_ANCH_SERIF, "--correspondence", "anchors", "--fit", "none", "-o", str(out), "--frames", "9")
    frames = frames_of(out)
    assert_every_frame_regular(frames, 1)
    first, last = frames[0][0], frames[-1][0]
    indices = []
    for name in ANCHORS_SANS:
        d0 = np.hypot(*(first - ANCHORS_SANS[name]).T)
        d1 = np.hypot(*(last - ANCHORS_SERIF[name]).T)
        assert d0.min() < 0.01 and d1.min() < 0.01, name  # the anchor is a frame vertex...
        assert d0.argmin() == d1.argmin(), name  # ...the same vertex at t = 0 and t = 1
        indices.append(int(d0.argmin()))
    assert indices == sorted(indices)  # in the order the anchors run along the curve


@pytest.mark.parametrize("bad, message", [
    ("missing.svg", "anchor 'bottom-inner' is in the source but missing in target; add it or remove it"),
    ("duplicate.svg", "two anchors are named 'top-inner'; anchor names must be unique"),
    ("out-of-order.svg",
     "anchor 'bottom-inner' is out of order: along the source the anchors run top-outer, top-inner, "
     "bottom-outer, bottom-inner, but in target 'bottom-inner' does not come after 'bottom-outer'"),
])
def test_bad_anchors_get_one_line(tmp_path, bad, message):
    out = tmp_path / "s.svg"
    target = f"tests/data/anchors/{bad}"
    assert (ROOT / target).exists()
    line = error_line(S_ANCH_SANS, target, "--correspondence", "anchors", "-o", str(out))
    assert line == f"Error: {target}: {message}"
    assert not out.exists()


def test_duplicate_anchor_in_the_source_names_the_source(tmp_path):
    line = error_line("tests/data/anchors/duplicate.svg", S_ANCH_SANS, "--correspondence", "anchors",
                      "-o", str(tmp_path / "s.svg"))
    assert line == ("Error: tests/data/anchors/duplicate.svg: two anchors are named 'top-inner'; "
                    "anchor names must be unique")


def test_anchors_without_any_data_anchor(tmp_path):
    line = error_line(S_SANS, S_SERIF, "--correspondence", "anchors", "-o", str(tmp_path / "s.svg"))
    assert line == (f"Error: {S_SERIF}: anchors correspondence needs data-anchor elements in both "
                    "files; none were found")


def test_anchor_markers_are_ignored_by_the_other_modes(tmp_path):
    out = tmp_path / "s.svg"
    ok(S_ANCH_SANS, S_ANCH_SERIF, "-o", str(out), "--frames", "5")
    assert_every_frame_regular(frames_of(out), 1)


# ------------------------------------------------------------------ --select, --subpath


def _two_shape_file(tmp_path: Path) -> Path:
    """One document holding the star and the pentagon samples, with ids."""
    def d_of(name):
        return ET.parse(SAMPLES / name).getroot().find(f"{SVG}path").get("d")

    doc = tmp_path / "two.svg"
    doc.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 16 16" fill="currentColor">'
        f'<path id="star" d="{d_of("bootstrap-star-fill.svg")}"/>'
        f'<g transform="translate(20 0)"><path id="pentagon" d="{d_of("bootstrap-pentagon-fill.svg")}"/></g>'
        "</svg>"
    )
    return doc


def test_select_picks_the_named_element(tmp_path):
    doc = _two_shape_file(tmp_path)
    out = tmp_path / "sel.svg"
    ok(str(doc), str(doc), "--select", "pentagon", "-o", str(out), "--frames", "3", "-q")
    frames = frames_of(out)
    assert_every_frame_regular(frames, 1)
    assert frames[0][0][:, 0].min() > 19  # the pentagon, moved by its group's transform
    default = tmp_path / "first.svg"
    ok(str(doc), str(doc), "-o", str(default), "--frames", "3", "-q")
    assert frames_of(default)[0][0][:, 0].max() < 17  # without --select: the first shape, the star


def test_select_on_the_anchor_samples(tmp_path):
    out = tmp_path / "s.svg"
    ok(S_ANCH_SANS, S_ANCH_SERIF, "--select", "glyph", "--correspondence", "anchors", "-o", str(out),
       "--frames", "3")
    assert_every_frame_regular(frames_of(out), 1)


def test_select_unknown_id_lists_the_ids(tmp_path):
    line = error_line(S_ANCH_SANS, S_ANCH_SERIF, "--select", "nope", "-o", str(tmp_path / "s.svg"))
    assert line == (f"Error: {S_ANCH_SANS}: no element with id 'nope' draws a shape; the file has ids glyph "
                    f"and 1 visible shape")


@pytest.mark.parametrize("k, bar", [(0, (4.6035, 9.5352, 1.019, 4.868)), (1, (14.4648, 19.3965, 9.962, 13.812))])
def test_subpath_morphs_one_subpath_without_unpaired(tmp_path, k, bar):
    out = tmp_path / "bar.svg"
    # --precision 6: coordinates to 1e-4 here (the default rounds to the sampling tolerance)
    ok(SI_2, SI_3, "--subpath", str(k), "-o", str(out), "--frames", "5", "-q", "--precision", "6")
    frames = frames_of(out)
    assert_every_frame_regular(frames, 1)
    first, last = frames[0][0][:, 0], frames[-1][0][:, 0]
    assert (first.min(), first.max(), last.min(), last.max()) == pytest.approx(bar, abs=1e-3)


def test_subpath_out_of_range(tmp_path):
    line = error_line(SI_2, SI_3, "--subpath", "5", "-o", str(tmp_path / "x.svg"))
    assert line == f"Error: {SI_2}: path #1 has 2 subpaths (0..1), not subpath 5"


def test_subpath_of_a_compound_glyph_keeps_just_the_hole(tmp_path):
    out = tmp_path / "hole.svg"
    ok(O_SANS, O_SERIF, "--subpath", "0", "-o", str(out), "--frames", "5", "-q")
    frames = frames_of(out)
    assert_every_frame_regular(frames, 1)
    xs = frames[0][0][:, 0]
    assert (xs.min(), xs.max()) == pytest.approx((328, 1284), abs=0.5)  # the counter of the Sans 'O'


# ------------------------------------------------------------ --align, --correspondence


def test_align_none_keeps_the_files_start_points(tmp_path):
    out = tmp_path / "s.svg"
    ok(S_SANS, S_SERIF, "--align", "none", "--fit", "none", "-o", str(out), "--frames", "5", "-q")
    frames = frames_of(out)
    assert_every_frame_regular(frames, 1)
    assert frames[0][0][0] == pytest.approx((1096, 457), abs=0.01)  # M1096 457 of the Sans 'S'
    assert frames[-1][0][0] == pytest.approx((190, 1829), abs=0.01)  # M190 1829 of the Serif 'S'


@pytest.mark.parametrize("align", ["position", "angle"])
def test_align_position_and_angle(tmp_path, align):
    out = tmp_path / "s.svg"
    ok(S_SANS, S_SERIF, "--align", align, "-o", str(out), "--frames", "5", "-q")
    frames = frames_of(out)
    assert_every_frame_regular(frames, 1)
    # both searches move the target's start away from the file's own (the far corner M190 1829)
    assert np.hypot(*(frames[-1][0][0] - (190, 1829))) > 100


def test_nodes_on_contours_with_equal_segment_counts(tmp_path):
    # the counters of the two 'O's: 8 quadratic segments each
    out = tmp_path / "nodes.svg"
    ok(O_SANS, O_SERIF, "--subpath", "0", "--correspondence", "nodes", "--fit", "none", "-o", str(out),
       "--frames", "5", "-q", "--precision", "6")  # 2 decimals: the joints to 0.01
    frames = frames_of(out)
    assert_every_frame_regular(frames, 1)
    first, last = frames[0][0], frames[-1][0]
    # segment i <-> segment i: the joints (on-curve points) are the same vertices
    joints_sans = [(807, 545), (457.5, 709.0), (328, 1156), (457.5, 1602.0), (807, 1766),
                   (1155.5, 1602.0), (1284, 1156), (1155.5, 709.0)]
    idx0 = [int(np.hypot(*(first - p).T).argmin()) for p in joints_sans]
    assert all(np.hypot(*(first[i] - p)) < 0.01 for i, p in zip(idx0, joints_sans))
    assert idx0 == sorted(idx0)
    joints_serif = [(840, 1823), (1210.0, 1654.5), (1335, 1156), (1210.0, 656.5), (840, 488),
                    (469.0, 656.5), (344, 1156), (469.0, 1654.5)]
    for i, p in zip(idx0, joints_serif):
        assert np.hypot(*(last[i] - p)) < 0.01


def test_nodes_with_different_segment_counts_is_one_line(tmp_path):
    line = error_line(O_SANS, O_SERIF, "--correspondence", "nodes", "-o", str(tmp_path / "x.svg"))
    assert line == (f"Error: {O_SERIF}: nodes correspondence needs the same number of segments; the "
                    "source has 8 and target subpath 1 has 14. Use --correspondence arclength")


# ------------------------------------------------------------------------------ style


def _square_and_circle(tmp_path: Path, fill0: str, fill1: str) -> tuple[Path, Path]:
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    a.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">'
                 f'<rect width="10" height="10" fill="{fill0}" stroke="#00aa00" stroke-width="0.5"/></svg>')
    b.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">'
                 f'<circle cx="5" cy="5" r="5" fill="{fill1}" stroke="#999999" stroke-width="3"/></svg>')
    return a, b


def test_fill_and_stroke_are_animated_between_the_two_files(tmp_path):
    a, b = _square_and_circle(tmp_path, "#ff0000", "#0000ff")
    out = tmp_path / "out.svg"
    ok(str(a), str(b), "-o", str(out), "--frames", "5", "-q")
    path = output_path(out)
    assert path.get("fill") == "#ff0000"
    assert path.get("stroke") == "#00aa00" and path.get("stroke-width") == "0.5"  # the source's
    # the target's stroke counts too (issue 11): colour and width go to the target's
    stroke = path.find(f"{SVG}animate[@attributeName='stroke']")
    assert stroke.get("values").split(";") == ["#00aa00", "#26a626", "#4ca24c", "#739d73", "#999999"]
    width = path.find(f"{SVG}animate[@attributeName='stroke-width']")
    assert width.get("values").split(";") == ["0.5", "1.125", "1.75", "2.375", "3"]
    fill = path.find(f"{SVG}animate[@attributeName='fill']")
    assert fill is not None
    assert fill.get("values").split(";") == ["#ff0000", "#bf0040", "#800080", "#4000bf", "#0000ff"]
    assert fill.get("keyTimes") == path.find(f"{SVG}animate[@attributeName='d']").get("keyTimes")
    assert_every_frame_regular(frames_of(out), 1)
    # frame files carry the interpolated colour as a plain fill
    ok(str(a), str(b), "-o", str(tmp_path / "f_%d.svg"), "--frames", "3", "-q")
    mid = ET.fromstring((tmp_path / "f_1.svg").read_text()).find(f"{SVG}path")
    assert mid.get("fill") == "#800080" and mid.get("stroke") == "#4ca24c"


def test_current_color_is_kept_and_not_animated(tmp_path):
    # bootstrap icons fill with currentColor (black unless the page sets color)
    out = tmp_path / "star.svg"
    ok("samples/bootstrap-star-fill.svg", "samples/bootstrap-pentagon-fill.svg", "-o", str(out),
       "--frames", "3", "-q")
    path = output_path(out)
    assert path.get("fill") == "currentColor"
    assert path.find(f"{SVG}animate[@attributeName='fill']") is None
    # currentColor on one side only: its colour (black here) is animated to the target's
    a, b = _square_and_circle(tmp_path, "currentColor", "#0000ff")
    ok(str(a), str(b), "-o", str(out), "--frames", "3", "-q")
    path = output_path(out)
    assert path.get("fill") == "#000000"
    assert path.find(f"{SVG}animate[@attributeName='fill']").get("values") == "#000000;#000080;#0000ff"
