"""The exact turning number of a path (io_svg.curve_turning), and sampling that keeps it."""

from pathlib import Path

import numpy as np
import pytest
from svgpathtools import parse_path

from io_svg.curve_turning import CUSP_MARGIN, curve_turning, segment_arrays, segment_sweeps
from io_svg.read import read_shape
from io_svg.sample import CORNER_TOL, Curve, sample_pair
from morphcore.errors import NotRegularError
from morphcore.polygon import external_angles

DATA = Path(__file__).resolve().parents[1] / "data"
POOP = DATA / "icons" / "fontawesome" / "solid-poop.svg"
#: A sweep or total is exact up to rounding: this many radians.
ANGLE_TOL = 1e-9


@pytest.mark.parametrize(
    "d, tau",
    [
        ("M0 0 H10 V10 H0 Z", 1),
        ("M0 0 V10 H10 V0 Z", -1),
        ("M0 0 A5 5 0 0 1 10 0 A5 5 0 0 1 0 0 Z", 1),
        ("M0 0 A5 5 0 0 0 10 0 A5 5 0 0 0 0 0 Z", -1),
        ("M0 0 A8 3 30 0 1 10 0 A8 3 30 1 1 0 0 Z", 1),  # rotated ellipse, large arc
        ("M0 0 C10 -10 10 10 0 0 C-10 -10 -10 10 0 0 Z", 0),  # figure-eight of two loops
        ("M0 0 C0 0 10 0 10 10 C10 10 0 10 0 0 Z", 1),  # control points on their end points
        ("M0 0 C0 0 0 0 10 0 L10 10 C10 10 10 10 0 0 Z", 1),  # cubics that are lines
        ("M0 0 Q10 0 10 10 T0 20 Q-10 20 -10 10 T0 0 Z", 1),
        ("M0 0 A5 5 0 0 1 10 0 A5 5 0 0 1 0 0 A5 5 0 0 1 10 0 A5 5 0 0 1 0 0 Z", 2),  # twice round
    ],
)
def test_turning_number_table(d, tau):
    t = curve_turning(parse_path(d))
    assert t.turning_number == tau
    assert abs(t.total - 2 * np.pi * tau) < ANGLE_TOL


def test_sweeps_of_a_circle_are_quarter_turns():
    sweeps = segment_sweeps(segment_arrays(read_shape(
        b'<svg xmlns="http://www.w3.org/2000/svg"><circle cx="0" cy="0" r="3"/></svg>').subpaths[0]))
    np.testing.assert_allclose(sweeps, np.full(4, np.pi / 2), atol=ANGLE_TOL)


def test_cubic_sweep_beyond_pi():
    # one cubic loop whose tangent turns from 45 degrees round to -45 (y down: +3 pi / 2)
    sweeps = segment_sweeps(segment_arrays(parse_path("M0 0 C20 20 -20 20 0 0")))
    assert abs(sweeps[0] - 3 * np.pi / 2) < ANGLE_TOL


@pytest.mark.parametrize(
    "d, match",
    [
        ("M0 0 H10 V5 H20 H10 V10 H0 Z", r"cusp at the start of segment 3 \(20, 5\): segment 2 arrives there "
                                         r"in the opposite direction \(turn within 1e-06 rad of pi\)"),
        ("M0 0 C1 1 0 1 1 0 Z", r"segment 0 has a cusp at \(0.5, 0.75\): its direction reverses inside"),
        # a cubic that ends where it starts, its control points in line up to rounding: out
        # and back twice, its hodograph missing zero by 1e-15 (the sampler cannot follow
        # such a turn: it used to report that sampling had changed the turning number)
        ("M5 5 C5 4 5.000000000000001 6 5 5 L0 10 L0 0 Z",
         r"segment 0 has a cusp at \(5, 4.71132\): its direction reverses inside"),
    ],
)
def test_cusps_are_named(d, match):
    with pytest.raises(NotRegularError, match=match):
        curve_turning(parse_path(d))


def test_cubic_that_ends_where_it_starts_is_sampled_with_its_corners():
    # a loop: segment 0 starts and ends at (5, 5), where both of its corners are
    path = parse_path("M5 5 C8 2 8 8 5 5 L0 10 L0 0 Z")
    c = Curve(path)
    assert c.turning.turning_number == 1
    corner = np.abs(c.turning.turns) > CORNER_TOL
    for samples in (None, 3, 50):
        smp = sample_pair(path, path, samples=samples, align="none")
        theta = external_angles(smp.P0)
        assert round(theta.sum() / (2 * np.pi)) == 1
        at = [int(np.flatnonzero(smp.s == s)[0]) for s in c.joint_s[corner]]
        np.testing.assert_array_equal(np.sign(theta[at]), np.sign(c.turning.turns[corner]))


def test_near_cusp_corner_is_not_a_cusp():
    # the joint turns by pi - 10 * CUSP_MARGIN: a legal, very sharp corner
    a = np.pi - 10 * CUSP_MARGIN
    tip = complex(10, 0)
    back = tip + 10 * complex(np.cos(np.pi - a), np.sin(np.pi - a)) * -1
    d = f"M0 0 L{tip.real} {tip.imag} L{back.real:.17g} {back.imag:.17g} Z"
    t = curve_turning(parse_path(d))
    assert abs(t.total - 2 * np.pi * t.turning_number) < ANGLE_TOL


def test_poop_is_one_simple_curve():
    # the closing segment makes two corners within 0.1 rad of pi; sampled naively at 400
    # points one of them flips and the turning number came out 0
    path = read_shape(POOP).subpaths[0]
    t = curve_turning(path)
    assert t.turning_number == 1
    assert np.sort(np.abs(t.turns))[-2:].min() > np.pi - 0.11
    for n in (3, 400, 20000):
        P = sample_pair(path, path, samples=n, align="none").P0
        assert round(external_angles(P).sum() / (2 * np.pi)) == 1
    P = sample_pair(path, path, align="none").P0
    assert round(external_angles(P).sum() / (2 * np.pi)) == 1


def _files() -> list[Path]:
    return sorted(DATA.rglob("*.svg"))


#: --samples values every file is sampled at (3 is the minimum).
SAMPLE_COUNTS = (3, 7, 400)


def test_every_data_file_keeps_its_turning_number():
    """Each subpath of every file under tests/data (the corpus, the real icons, the fixtures):
    the sampled polygon's turning number is the exact one and every corner keeps its sign,
    for the adaptive default and each count in SAMPLE_COUNTS; 4000 and 20 000 for every
    25th file (all of them would take minutes)."""
    subpaths = cusps = 0
    failures = []
    for k, f in enumerate(_files()):
        try:
            shape = read_shape(f)
        except Exception:
            continue  # bad inputs (tests/data/bad) are refused by the reader: nothing to count
        for i, path in enumerate(shape.subpaths):
            subpaths += 1
            c = Curve(path)
            try:
                tau = c.turning.turning_number
            except NotRegularError:
                cusps += 1
                continue
            corners = c.points(c.joint_s[np.abs(c.turning.turns) > CORNER_TOL])
            signs = np.sign(c.turning.turns[np.abs(c.turning.turns) > CORNER_TOL])
            for n in (None, *SAMPLE_COUNTS, *((4000, 20000) if k % 25 == 0 else ())):
                P = sample_pair(path, path, samples=n, align="none").P0
                theta = external_angles(P)
                got = int(np.rint(theta.sum() / (2 * np.pi)))
                at = [int(np.flatnonzero(np.all(P == q, axis=1))[0]) for q in corners]
                if got != tau or not np.array_equal(np.sign(theta[at]), signs):
                    failures.append(f"{f.relative_to(DATA)} subpath {i} samples={n}: {got} (exact {tau})")
    assert subpaths > 1400
    assert cusps < 15, cusps  # the real cusps (reversing spikes) in the icon sample
    assert not failures, "\n".join(failures[:20])


def test_poop_morphs_into_a_circle_with_every_frame_certified():
    from io_svg import prepare_inputs
    from morphcore import morph

    inputs = prepare_inputs(POOP, DATA / "bad" / "ok-circle.svg")
    (pair,) = inputs.pairs
    m = morph(pair.P0, pair.P1, np.linspace(0.0, 1.0, 60))
    assert m.certificates.all_regular
    assert round(external_angles(pair.P0).sum() / (2 * np.pi)) == 1
