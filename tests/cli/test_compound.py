"""Issue 12, "Done when": compound morphs that always run and stay whole.

- real icon pairs with different part counts (the four families of
  ``tests/data/icons``, fixed seed, 64 pairs) morph with default options, and
  in at least 95 % of them no frame has a hole outside its contour or a new
  self-crossing (the others are printed with why);
- the named cases, each with the property it must show: moon -> sun,
  play -> pause, bell -> bell-slash, heart outline -> heart, O -> Q and
  B -> 8 (holes matched by position), battery 20 % -> 80 %.

Every morph goes through click's CliRunner, and the nesting is checked on the
frames of the written SVG, independently of the code that keeps it: every
vertex of a hole lies inside every part that holds it, and no vertex of a hole
lies inside another hole of the same contour.
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from regmorph_cli.main import main
from io_svg.read import read_shape
from morphcore.intersections import self_intersections

from .svg_output import animation_frames

ROOT = Path(__file__).resolve().parents[2]
ICONS = ROOT / "tests" / "data" / "icons"
GLYPHS = ROOT / "tests" / "data" / "corpus" / "glyphs"
Q_GLYPHS = ROOT / "tests" / "data" / "glyphs"
FA, MDI, ADW = ICONS / "fontawesome", ICONS / "mdi", ICONS / "adwaita"

#: The real-icon sample: pairs per family, the seed that draws them, frames per morph.
FAMILIES = ("adwaita", "fontawesome", "material", "mdi")
PER_FAMILY = 16
SEED = 12
FRAMES = 13
#: Share of pairs that must have no nesting fault and no new self-crossing in any frame.
MIN_CLEAN_SHARE = 0.95


def _inside(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd ray casting, written out again here (not morphcore's)."""
    x, y = points[:, :1], points[:, 1:]
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    straddle = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        cut = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return (np.count_nonzero(straddle & (x < cut), axis=1) % 2) == 1


def _apart(P: np.ndarray, Q: np.ndarray) -> bool:
    return bool(np.any(P.max(axis=0) < Q.min(axis=0)) or np.any(Q.max(axis=0) < P.min(axis=0)))


def nesting_breaks(frames: list[list[np.ndarray]], parents: list[int | None]) -> list[tuple[int, int, int]]:
    """(frame, part, other): a vertex of ``part`` outside its ancestor ``other``, or inside
    its sibling ``other``."""
    out = []
    for f, polys in enumerate(frames):
        for c, p in enumerate(parents):
            a = p
            while a is not None:
                if not _inside(polys[c], polys[a]).all():
                    out.append((f, c, a))
                a = parents[a]
            for s, q in enumerate(parents):
                if (s != c and q is not None and q == p and not _apart(polys[c], polys[s])
                        and _inside(polys[c], polys[s]).any()):
                    out.append((f, c, s))
    return out


def new_crossing_frames(frames: list[list[np.ndarray]]) -> list[int]:
    """Frames in which some part crosses itself more often than in both end frames."""
    bad = set()
    for k in range(len(frames[0])):
        count = self_intersections(np.stack([polys[k] for polys in frames]))
        bad.update(np.flatnonzero(count > max(count[0], count[-1])).tolist())
    return sorted(bad)


def morph(tmp_path: Path, a: Path, b: Path, *options: str):
    out, rep = tmp_path / "out.svg", tmp_path / "r.json"
    result = CliRunner().invoke(main, ["morph", str(a), str(b), "-o", str(out), "--report", str(rep),
                                       *options])
    if result.exit_code != 0:
        return result, None, None
    return result, animation_frames(out.read_text()), json.loads(rep.read_text())


def ok(tmp_path, a, b, *options):
    result, frames, report = morph(tmp_path, a, b, "--frames", str(FRAMES), *options)
    assert result.exit_code == 0, result.output
    assert report["all_regular"] and report["nesting_ok"]
    parents = [p["parent"] for p in report["pairs"]]
    assert nesting_breaks(frames, parents) == []
    return result, frames, report


def size(P: np.ndarray) -> float:
    return float(np.ptp(P, axis=0).max())


# ------------------------------------------------------------------ real icon pairs


def _drawable(fam: str) -> tuple[list[Path], dict]:
    """The icons of a family the reader reads, and their part counts."""
    counts = {}
    for f in sorted((ICONS / fam).glob("*.svg")):
        try:
            counts[f] = len(read_shape(f).subpaths)
        except Exception:  # the reader refuses it (e.g. an open path): not a pairing case
            continue
    return sorted(counts), counts


def test_real_icon_pairs_with_different_part_counts_morph_and_stay_whole(tmp_path):
    rng = random.Random(SEED)
    clean, unclean, unusable = [], [], []
    for fam in FAMILIES:
        files, counts = _drawable(fam)
        done = 0
        while done < PER_FAMILY:
            a, b = rng.sample(files, 2)
            if counts[a] == counts[b]:
                continue
            result, frames, report = morph(tmp_path, a, b, "--frames", str(FRAMES), "-q")
            name = f"{a.relative_to(ICONS)} -> {b.relative_to(ICONS)}"
            if result.exit_code != 0:
                # Only an input that is not regular itself (a cusp drawn in the file) may stop a pair.
                assert "is not regular" in result.output or "is a cusp" in result.output, \
                    f"{name}: {result.output}"
                unusable.append(f"{name}: {result.output.strip()}")
                continue
            done += 1
            assert report["all_regular"], name
            breaks = nesting_breaks(frames, [p["parent"] for p in report["pairs"]])
            crossings = new_crossing_frames(frames)
            assert not (report["nesting_ok"] and breaks), f"{name}: the report missed {breaks[:3]}"
            assert report["frames_with_new_self_crossings"] == len(crossings), name
            if breaks or crossings:
                unclean.append(f"{name}: nesting breaks {breaks[:3]}, new self-crossings in frames {crossings}")
            else:
                clean.append(name)
    total = len(clean) + len(unclean)
    print(f"\n{total} pairs morphed, {len(clean)} without a nesting fault or new self-crossing")
    print("\n".join(["not clean:"] + unclean + ["inputs not regular (redrawn):"] + unusable))
    assert total == len(FAMILIES) * PER_FAMILY
    assert len(clean) >= MIN_CLEAN_SHARE * total, "\n".join(unclean)


# ------------------------------------------------------------------ the named cases


def test_moon_to_sun_grows_the_ring_and_disc_inside_the_moon(tmp_path):
    result, frames, report = ok(tmp_path, FA / "solid-moon.svg", FA / "solid-sun.svg")
    kinds = [(p["kind"], p["parent"]) for p in report["pairs"]]
    assert kinds == [("morph", None), ("grow", 0), ("grow", 1)]  # the hole, and the disc inside it
    seed = np.array(report["pairs"][1]["seed"])
    moon = frames[0][0]
    assert _inside(seed[None], moon)[0]
    assert [size(polys[1]) < size(frames[-1][1]) for polys in frames[:-1]] == [True] * (FRAMES - 1)
    assert "target subpath 1 (a hole of subpath 0) is born inside source subpath 0" in result.output


def test_play_to_pause_second_bar_emerges_from_the_triangle(tmp_path):
    result, frames, report = ok(tmp_path, FA / "solid-play.svg", FA / "solid-pause.svg")
    assert [p["kind"] for p in report["pairs"]] == ["morph", "grow"]
    seed = np.array(report["pairs"][1]["seed"])
    assert _inside(seed[None], frames[0][0])[0]  # from inside the play triangle
    sizes = [size(polys[1]) for polys in frames]
    assert np.all(np.diff(sizes) > 0)
    assert "target subpath 1 is born from source subpath 0" in result.output


def test_bell_to_bell_slash_splits(tmp_path):
    result, frames, report = ok(tmp_path, FA / "solid-bell.svg", FA / "solid-bell-slash.svg")
    assert "source subpath 0 splits into target subpaths 0 and 1" in result.output
    born = [p for p in report["pairs"] if p["kind"] == "grow"]
    assert len(born) == 1
    assert _inside(np.array([born[0]["seed"]]), frames[0][0])[0]  # out of the bell itself


def test_heart_outline_to_heart_hole_shrinks_away_inside(tmp_path):
    result, frames, report = ok(tmp_path, MDI / "heart-outline.svg", MDI / "heart.svg")
    hole = next(k for k, p in enumerate(report["pairs"]) if p["kind"] == "shrink")
    outer = report["pairs"][hole]["parent"]
    assert report["pairs"][outer]["kind"] == "morph"
    sizes = [size(polys[hole]) for polys in frames]
    assert np.all(np.diff(sizes) < 0) and sizes[-1] < 1e-2 * sizes[0]
    assert _inside(np.array([report["pairs"][hole]["seed"]]), frames[-1][outer])[0]
    assert (f"Note: {MDI / 'heart-outline.svg'}: source subpath 0 (a hole of subpath 1) shrinks away "
            f"inside target subpath 0") in result.output


@pytest.mark.parametrize(
    "source, target, expected",
    [
        # O's hole is listed first, Q's outer contour first: matched as trees, not by order
        (GLYPHS / "DejaVuSans_004f.svg", Q_GLYPHS / "DejaVuSerif_0051.svg", [(0, 1), (1, 0)]),
        (GLYPHS / "DejaVuSans_004f.svg", Q_GLYPHS / "DejaVuSans_0051.svg", [(0, 0), (1, 1)]),
        # B: lower hole, upper hole, outer; 8: upper hole, outer, lower hole
        (GLYPHS / "DejaVuSans_0042.svg", GLYPHS / "DejaVuSans_0038.svg", [(0, 0), (1, 2), (2, 1)]),
        # bold B: upper hole first; serif 8: lower hole first
        (GLYPHS / "DejaVuSans-Bold_0042.svg", GLYPHS / "DejaVuSerif_0038.svg", [(0, 1), (1, 0), (2, 2)]),
    ],
)
def test_glyph_holes_matched_by_position(tmp_path, source, target, expected):
    result, frames, report = ok(tmp_path, source, target)
    got = [(p["source_subpath"], p["target_subpath"]) for p in report["pairs"]]
    assert got == expected
    src, tgt = read_shape(source).subpaths, read_shape(target).subpaths
    holes = [(p["source_subpath"], p["target_subpath"]) for p in report["pairs"] if p["parent"] is not None]
    assert len(holes) == len(got) - 1
    for i, j in holes:  # each hole goes to the hole at the same height (of 2384 units)
        yi = np.mean([src[i].point(t).imag for t in np.linspace(0, 1, 32)])
        yj = np.mean([tgt[j].point(t).imag for t in np.linspace(0, 1, 32)])
        assert abs(yi - yj) < 100


def test_battery_level_bar_grows_in_place_inside_the_battery(tmp_path):
    # battery-level-20 draws the level bar as a separate element (read as its own
    # shape: the reader takes the battery body), battery-level-80 as a subpath
    result, frames, report = ok(tmp_path, ADW / "status-battery-level-20-symbolic.svg",
                                ADW / "status-battery-level-80-symbolic.svg")
    bar = next(k for k, p in enumerate(report["pairs"]) if p["kind"] == "grow")
    hole = report["pairs"][bar]["parent"]
    assert report["pairs"][hole]["parent"] is not None  # an island in the battery's hole
    seed = np.array(report["pairs"][bar]["seed"])
    assert _inside(seed[None], frames[-1][bar])[0]  # born where the target's bar is
    assert _inside(seed[None], frames[0][hole])[0]
    sizes = [size(polys[bar]) for polys in frames]
    assert np.all(np.diff(sizes) > 0)


def test_morph_warns_in_one_line_about_new_self_crossings(tmp_path):
    # the paper's morph as it is (--crossings allow): the new sheet's frames cross themselves
    a, b = MDI / "arrow-right.svg", MDI / "invoice-plus-outline.svg"
    result, frames, report = morph(tmp_path, a, b, "--frames", str(FRAMES), "-q", "--crossings", "allow")
    assert result.exit_code == 0 and result.stdout == ""
    assert result.stderr.splitlines() == [
        f"Warning: {b}: 5 of 13 frames have new self-crossings (first at t = 0.5); every frame is "
        "regular, but not every frame is simple"
    ]
    assert report["frames_with_new_self_crossings"] == 5
    assert report["new_self_crossing_frames"] == new_crossing_frames(frames) == [6, 7, 8, 9, 10]
    assert report["nesting_ok"] is True and report["nesting_failed_frames"] == []


def test_nesting_failure_is_one_warning_line():
    from regmorph_cli.parts import PartsCheck, parts_warnings

    check = PartsCheck(False, [3, 4], [1, 2, 3, 4], [], 9)
    assert parts_warnings(check, np.linspace(0, 1, 9), "b.svg") == [
        "b.svg: 2 of 9 frames break the nesting (a hole crosses its contour or another hole; first at "
        "t = 0.375); see nesting_failed_frames in --report"
    ]
