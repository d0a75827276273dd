"""B-spline morphing through control polygons (Lemma 8.1)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from morphcore import morph
from morphcore.bspline import (
    MAX_ROUNDS,
    bezier_matrix,
    bezier_segments,
    check_monotone,
    evaluate,
    lemma_8_1,
    subdivide,
    subdivide_until_monotone,
)
from morphcore.errors import InputError, NotRegularError, TurningNumberError

from ..profiles import examples
from .common import CUSP, SQUARE_CCW

# Two control polygons that fail Lemma 8.1 for cubics (the plus sign turns by
# pi/2 at two consecutive corners: four consecutive points are not monotone) and
# pass after one round of subdivision. (For quadratics the condition is just
# regularity: two consecutive edges always fit in an open half-plane.)
PLUS = np.array([[1, 0], [2, 0], [2, 1], [3, 1], [3, 2], [2, 2], [2, 3], [1, 3], [1, 2], [0, 2], [0, 1], [1, 1]],
                float)
_a = np.linspace(0, 2 * np.pi, 12, endpoint=False)
BLOB = np.column_stack([2 * np.cos(_a) + 0.3 * np.cos(3 * _a), np.sin(_a) + 0.2 * np.sin(2 * _a)]) + [4, 1]


def dense_check(P: np.ndarray, degree: int, per_piece: int = 200):
    """(min |c'| relative to the control polygon size, turning number of the dense spline)."""
    d = evaluate(P, degree, per_piece, derivative=True)
    speed = np.hypot(d[:, 0], d[:, 1])
    ang = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    # close the loop: last sample to the first
    step = np.angle(np.exp(1j * (np.arctan2(d[0, 1], d[0, 0]) - ang[-1])))
    total = ang[-1] - ang[0] + step
    return speed.min() / np.ptp(P, axis=0).max(), int(np.rint(total / (2 * np.pi)))


@pytest.mark.parametrize("degree, expected", [
    (2, [[0.5, 0.5, 0], [0, 1, 0], [0, 0.5, 0.5]]),
    (3, np.array([[1, 4, 1, 0], [0, 4, 2, 0], [0, 2, 4, 0], [0, 1, 4, 1]]) / 6),
])
def test_bezier_matrix_known_cases(degree, expected):
    assert np.allclose(bezier_matrix(degree), expected, atol=1e-15)


@pytest.mark.parametrize("degree", [2, 3, 4, 5])
def test_bezier_pieces_join_with_matching_derivatives(degree):
    seg = bezier_segments(BLOB, degree)
    nxt = np.roll(seg, -1, axis=0)
    assert np.abs(seg[:, -1] - nxt[:, 0]).max() < 1e-12  # C0
    d_end = seg[:, -1] - seg[:, -2]
    d_start = nxt[:, 1] - nxt[:, 0]
    assert np.abs(d_end - d_start).max() < 1e-12  # C1 (uniform knots: equal speeds)
    # rows of the conversion matrix sum to one (affine invariance)
    assert np.allclose(bezier_matrix(degree).sum(axis=1), 1)


@pytest.mark.parametrize("degree", [2, 3, 4])
def test_subdivision_keeps_the_curve(degree):
    fine = subdivide(BLOB, degree)
    assert fine.shape == (2 * len(BLOB), 2)
    a = evaluate(BLOB, degree, 64)
    b = evaluate(fine, degree, 32)
    # uniform knot insertion: piece i of the coarse spline is pieces 2i, 2i+1 of the fine one
    assert np.abs(a - b).max() < 1e-12


@pytest.mark.parametrize(
    "P, degree, ok",
    [
        (SQUARE_CCW, 2, True),  # two consecutive edges turn by pi/2
        (SQUARE_CCW, 3, False),  # three edges turn through pi: not an open half-plane
        (PLUS, 2, True),
        (PLUS, 3, False),
        (PLUS, 4, False),
        (BLOB, 2, True),
    ],
)
def test_monotone_runs(P, degree, ok):
    assert check_monotone(P, degree).ok is ok


def test_pair_fails_then_passes_after_subdivision():
    ok, why = lemma_8_1(PLUS, BLOB, 3)
    assert not ok and "not monotone" in why
    res = subdivide_until_monotone(PLUS, BLOB, 3)
    assert 1 <= res.rounds <= MAX_ROUNDS
    assert lemma_8_1(res.P0, res.P1, 3)[0]
    assert len(res.P0) == len(PLUS) * 2 ** res.rounds


@pytest.mark.parametrize("degree", [2, 3])
def test_morphed_splines_are_regular(degree):
    res = subdivide_until_monotone(PLUS, BLOB, degree)
    m = morph(res.P0, res.P1, np.linspace(0, 1, 11))
    assert m.certificates.all_regular
    taus = set()
    for F in m.frames:
        speed, tau = dense_check(F, degree)
        assert speed > 1e-6
        taus.add(tau)
    assert taus == {1}


@pytest.mark.parametrize("degree, rounds", [(2, 0), (3, 1), (4, 1), (5, 1)])
def test_rounds_needed(degree, rounds):
    assert subdivide_until_monotone(PLUS, BLOB, degree).rounds == rounds


@pytest.mark.parametrize(
    "P0, P1, degree, error, message",
    [
        (SQUARE_CCW, SQUARE_CCW[::-1], 2, TurningNumberError, "turning numbers 1 and -1"),
        (CUSP, SQUARE_CCW, 2, NotRegularError, "cusp"),
        (SQUARE_CCW, SQUARE_CCW, 1, InputError, "at least 2, not 1"),
        (SQUARE_CCW, SQUARE_CCW, 4, InputError, "more than 4 control points, not 4"),
        (SQUARE_CCW, np.r_[SQUARE_CCW, [[0.5, 1.5]]], 2, InputError, "same number of points"),
    ],
)
def test_refused(P0, P1, degree, error, message):
    with pytest.raises(error, match=message):
        subdivide_until_monotone(P0, P1, degree)


def test_round_limit_is_reported():
    with pytest.raises(InputError, match="still fails after 0 rounds of subdivision: source control points"):
        subdivide_until_monotone(PLUS, BLOB, 3, max_rounds=0)


@examples(20)
@given(st.integers(0, 2**32 - 1), st.sampled_from([2, 3]))
def test_property_random_star_shaped_controls(seed, degree):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(6, 14))
    ang = np.sort(rng.uniform(0, 2 * np.pi, n)) + np.linspace(0, 1e-2, n)
    P0 = np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(0.6, 1.0, n)[:, None]
    P1 = np.column_stack([2 * np.cos(ang), np.sin(ang)]) * rng.uniform(0.6, 1.0, n)[:, None] + 3
    try:
        res = subdivide_until_monotone(P0, P1, degree)
    except (InputError, NotRegularError, TurningNumberError):
        return  # an input the lemma cannot help with (its spline has a cusp)
    m = morph(res.P0, res.P1, np.linspace(0, 1, 6))
    for F in m.frames:
        speed, tau = dense_check(F, degree, 50)
        assert speed > 0 and tau == 1
