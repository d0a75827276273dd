"""`regmorph morph` with --diagonal / data-diagonals / --show-diagonals / --bspline."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from io_svg.pathdata import parse_path_data
from regmorph_cli.main import main

from .svg_output import polygons_of

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
SNAKE_A, SNAKE_B = SAMPLES / "snake-a.svg", SAMPLES / "snake-b.svg"
PLUS, TREFOIL = SAMPLES / "bspline-plus.svg", SAMPLES / "bspline-trefoil.svg"
SVG = "{http://www.w3.org/2000/svg}"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def animations(text: str) -> list[list[str]]:
    root = ET.fromstring(text)
    return [a.get("values").split(";") for a in root.iter(f"{SVG}animate") if a.get("attributeName") == "d"]


def polygon(d: str) -> np.ndarray:
    return polygons_of(d)[0]


def segments(d: str) -> list[tuple]:
    """The segments of every subpath of ``d`` (io_svg's own parser: relative and short forms too)."""
    return [seg for sub in parse_path_data(d) for seg in sub.segments]


def anchor(path: Path, name: str) -> np.ndarray:
    for c in ET.parse(path).getroot().iter(f"{SVG}circle"):
        if c.get("data-anchor") == name:
            return np.array([float(c.get("cx")), float(c.get("cy"))])
    raise KeyError(name)


def width_ratio(out: Path) -> float:
    """Smallest width of the snake's body at the belly/back anchors over the morph,
    relative to the perimeter and to the interpolation of the two ends."""
    F = np.array([polygon(d) for d in animations(out.read_text())[0]])
    i = int(np.argmin(np.hypot(*(F[0] - anchor(SNAKE_A, "belly")).T)))
    j = int(np.argmin(np.hypot(*(F[0] - anchor(SNAKE_A, "back")).T)))
    E = np.roll(F, -1, -2) - F
    per = np.hypot(E[..., 0], E[..., 1]).sum(-1)
    w = np.hypot(*(F[:, i] - F[:, j]).T) / per
    t = np.linspace(0, 1, len(F))
    return float((w / ((1 - t) * w[0] + t * w[-1])).min())


def with_diagonals(tmp_path: Path, attr: str) -> tuple[Path, Path]:
    out = []
    for src in (SNAKE_A, SNAKE_B):
        text = src.read_text().replace('id="snake"', f'id="snake" data-diagonals="{attr}"')
        p = tmp_path / src.name
        p.write_text(text)
        out.append(p)
    return out[0], out[1]


# ----------------------------------------------------------------------------- networks


def test_snake_with_and_without_diagonal(tmp_path):
    """Figure 11 from the CLI: same files, same anchors correspondence; the diagonal keeps the body."""
    plain, net, rep = tmp_path / "plain.svg", tmp_path / "net.svg", tmp_path / "r.json"
    # --crossings allow: the paper's plain morph (the default crossing-free mode widens it, below).
    r1 = run("morph", SNAKE_A, SNAKE_B, "--correspondence", "anchors", "--frames", "21", "-o", plain, "-q",
             "--crossings", "allow")
    r2 = run("morph", SNAKE_A, SNAKE_B, "--diagonal", "belly:back", "--show-diagonals", "--frames", "21",
             "-o", net, "--report", rep)
    assert r1.exit_code == 0 and r2.exit_code == 0, r1.output + r2.output
    assert "Note: diagonals join anchors, so the anchors correspondence is used" in r2.stderr
    ratio_plain, ratio_net = width_ratio(plain), width_ratio(net)
    # Measured: 0.18 without the diagonal, 0.80 with it.
    assert ratio_plain < 0.3
    assert ratio_net > 0.7
    data = json.loads(rep.read_text())
    assert data["mode"] == "network" and data["faces"] == 2
    assert data["diagonals"][0]["name"] == "belly:back"
    assert data["all_regular"] and all(c["regular"] for c in data["certificates"])
    anims = animations(net.read_text())
    assert len(anims) == 2  # the outline and the diagonal
    assert all(len(parse_path_data(d)) == 1 and [k for k, *_ in segments(d)] == ["L"] for d in anims[1])


def test_snake_keeps_its_body_by_default(tmp_path):
    """The crossing-free mode sees the body thin and finds diagonals itself (docs/crossings.md)."""
    out = tmp_path / "auto.svg"
    r = run("morph", SNAKE_A, SNAKE_B, "--correspondence", "anchors", "--frames", "21", "-o", out, "-q")
    assert r.exit_code == 0, r.output
    assert width_ratio(out) > 0.7  # 0.18 for the plain morph (above)


def test_data_diagonals_with_anchors_correspondence(tmp_path):
    a, b = with_diagonals(tmp_path, "belly:back")
    out = tmp_path / "o.svg"
    r = run("morph", a, b, "--correspondence", "anchors", "--frames", "11", "-o", out, "--report", "-")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["mode"] == "network"


def test_data_diagonals_ignored_with_arclength(tmp_path):
    a, b = with_diagonals(tmp_path, "belly:back")
    r = run("morph", a, b, "--frames", "5", "-o", tmp_path / "o.svg", "--report", "-")
    assert r.exit_code == 0, r.output
    assert "ignoring data-diagonals" in r.stderr
    assert "mode" not in json.loads(r.stdout)


def test_frame_pattern(tmp_path):
    r = run("morph", SNAKE_A, SNAKE_B, "--diagonal", "belly:back", "--frames", "4", "-o",
            str(tmp_path / "f_%02d.svg"), "-q")
    assert r.exit_code == 0, r.output
    assert sorted(p.name for p in tmp_path.glob("f_*.svg")) == [f"f_{k:02d}.svg" for k in range(4)]


@pytest.mark.parametrize(
    "args, line",
    [
        (["--diagonal", "belly:tail"],
         "Error: {a}: diagonal belly:tail names anchor 'tail', which this file does not have (its anchors: back, belly)"),
        (["--diagonal", "belly"], "Error: --diagonal belly has 'belly'; a diagonal is written NAME:NAME, naming two anchors"),
        (["--diagonal", "belly:belly"], "Error: --diagonal: diagonal belly:belly joins a point to itself; a diagonal needs two different points"),
        (["--show-diagonals"], "Error: {a}: --show-diagonals needs diagonals: add --diagonal NAME:NAME or a data-diagonals attribute naming two anchors"),
    ],
)
def test_network_errors(tmp_path, args, line):
    out = tmp_path / "o.svg"
    r = run("morph", SNAKE_A, SNAKE_B, *args, "-o", out)
    assert r.exit_code == 1
    assert r.stderr.strip().splitlines()[-1] == line.format(a=SNAKE_A, b=SNAKE_B)
    assert not out.exists()


def test_crossing_diagonals(tmp_path):
    """Four anchors around a square; diagonals a:c and b:d cross."""
    doc = ('<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 H10 V10 H0 Z"/>'
           '<circle data-anchor="a" cx="0" cy="0" r="1"/><circle data-anchor="b" cx="10" cy="0" r="1"/>'
           '<circle data-anchor="c" cx="10" cy="10" r="1"/><circle data-anchor="d" cx="0" cy="10" r="1"/></svg>')
    src = tmp_path / "sq.svg"
    src.write_text(doc)
    tgt = tmp_path / "sq2.svg"
    tgt.write_text(doc.replace("H10 V10 H0", "H20 V10 H0").replace('cx="10"', 'cx="20"'))
    r = run("morph", src, tgt, "--diagonal", "a:c", "--diagonal", "b:d", "-o", tmp_path / "o.svg")
    assert r.exit_code == 1
    assert r.stderr.strip() == "Error: --diagonal: diagonals a:c and b:d cross; diagonals must not cross each other"
    r = run("morph", src, tgt, "--diagonal", "a:b", "-o", tmp_path / "o.svg")
    assert r.exit_code == 1
    # the adaptive sampling keeps the square's four corners only: a:b is then one of its edges
    assert r.stderr.strip() == ("Error: --diagonal: diagonal a:b coincides with a boundary edge; "
                                "a diagonal must cut across the shape")
    r = run("morph", src, tgt, "--diagonal", "a:c", "--show-diagonals", "-o", tmp_path / "o.svg")
    assert r.exit_code == 0, r.output


# ----------------------------------------------------------------------------- B-splines


def cubic_frames(text: str) -> list[np.ndarray]:
    """(n, 4, 2) Bezier pieces of every frame of an animated cubic path."""
    out = []
    for d in animations(text)[0]:
        pieces = [seg[1:] for seg in segments(d) if seg[0] == "C"]
        out.append(np.array([[[p.real, p.imag] for p in piece] for piece in pieces]))
    return out


def test_bspline_morph(tmp_path):
    out, rep = tmp_path / "o.svg", tmp_path / "r.json"
    r = run("morph", PLUS, TREFOIL, "--bspline", "3", "--frames", "11", "-o", out, "--report", rep)
    assert r.exit_code == 0, r.output
    assert "subdivided both control polygons 1 time (12 -> 24 points)" in r.stderr
    data = json.loads(rep.read_text())["subpaths"][0]
    assert data["subdivision_rounds"] == 1 and data["control_points_after_subdivision"] == 24
    assert data["all_regular"]
    frames = cubic_frames(out.read_text())
    assert len(frames) == 11 and all(f.shape == (24, 4, 2) for f in frames)
    u = np.linspace(0, 1, 41)
    for seg in frames:
        # derivative of every cubic piece, sampled densely: never zero
        d = 3 * ((1 - u)[:, None, None] ** 2 * (seg[:, 1] - seg[:, 0])[None]
                 + 2 * ((1 - u) * u)[:, None, None] * (seg[:, 2] - seg[:, 1])[None]
                 + (u ** 2)[:, None, None] * (seg[:, 3] - seg[:, 2])[None])
        speed = np.hypot(d[..., 0], d[..., 1])
        assert speed.min() > 1e-3 * np.ptp(seg.reshape(-1, 2), axis=0).max()
        dd = d.transpose(1, 0, 2).reshape(-1, 2)
        ang = np.unwrap(np.arctan2(dd[:, 1], dd[:, 0]))
        close = np.angle(np.exp(1j * (np.arctan2(dd[0, 1], dd[0, 0]) - ang[-1])))
        assert round((ang[-1] - ang[0] + close) / (2 * np.pi)) in (1, -1)


def test_bspline_quadratic(tmp_path):
    out = tmp_path / "o.svg"
    r = run("morph", PLUS, TREFOIL, "--bspline", "2", "--frames", "5", "-o", out, "-q")
    assert r.exit_code == 0, r.output
    d = animations(out.read_text())[0][2]
    kinds = [k for k, *_ in segments(d)]
    assert kinds.count("Q") == 12 and "C" not in kinds  # quadratics pass without subdivision


@pytest.mark.parametrize("degree", ["1", "4"])
def test_bspline_degree_is_a_usage_error(tmp_path, degree):
    r = run("morph", PLUS, TREFOIL, "--bspline", degree, "-o", tmp_path / "o.svg")
    assert r.exit_code == 2
    assert "--bspline" in r.stderr


def test_bspline_needs_same_node_count(tmp_path):
    r = run("morph", PLUS, SAMPLES / "bootstrap-star-fill.svg", "--bspline", "3", "-o", tmp_path / "o.svg")
    assert r.exit_code == 1
    assert "both need the same number of nodes; the source shape has 12" in r.stderr


def test_bspline_and_diagonals_exclusive(tmp_path):
    r = run("morph", PLUS, TREFOIL, "--bspline", "3", "--diagonal", "a:b", "-o", tmp_path / "o.svg")
    assert r.exit_code == 2
    assert "--bspline cannot be combined" in r.stderr
