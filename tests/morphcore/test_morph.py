"""Algorithm 1 end to end: endpoints, the two solvers, closing, errors."""

import numpy as np
import pytest

from morphcore import (
    InfeasibleError,
    TurningNumberError,
    morph,
)
from morphcore.closing import KKT_TOL, close_lengths, newton_close

from .common import FIGURE_EIGHT, REL_TOL, SQUARE_CCW, SQUARE_CW, wound_curve

#: The Newton and ECOS solutions agree to this, relative to the largest length.
SOLVER_AGREEMENT = 1e-6


def _pair(seed, n, winding=1):
    rng = np.random.default_rng(seed)
    params = (np.arange(n) + rng.uniform(0.1, 0.9, n)) / n
    P0 = wound_curve(params, winding, rng.uniform(-0.1, 0.1, 6), (1.0, 0.6), rng.uniform(0, 6))
    P1 = wound_curve(params, winding, rng.uniform(-0.1, 0.1, 6), (0.7, 1.0), rng.uniform(0, 6)) * 3 + 5
    return P0, P1


@pytest.mark.parametrize("seed, n, winding", [(0, 40, 1), (1, 300, 2), (2, 120, -1), (3, 1000, 1)])
def test_endpoints_reproduce_the_inputs(seed, n, winding):
    P0, P1 = _pair(seed, n, winding)
    m = morph(P0, P1, [0.0, 0.5, 1.0])
    for F, P in ((m.frames[0], P0), (m.frames[2], P1)):
        scale = np.ptp(P, axis=0).max()
        assert np.abs(F - P).max() <= REL_TOL * scale
    assert m.certificates.all_regular


@pytest.mark.parametrize(
    "seed, n, winding",
    [(10 + i, n, w) for i, (n, w) in enumerate(
        [(20, 1), (50, 1), (80, -1), (150, 2), (200, 1), (300, 3), (400, -2), (600, 1),
         (1000, 1), (1500, 2), (2000, 1)])],
)
def test_newton_and_ecos_agree(seed, n, winding):
    P0, P1 = _pair(seed, n, winding)
    times = [0.25, 0.6]
    a = morph(P0, P1, times, solver="newton")
    b = morph(P0, P1, times, solver="ecos")
    # Compare the solved lengths: frames are rebuilt the same way from them.
    for f in range(len(times)):
        La = np.hypot(*np.diff(np.vstack([a.frames[f], a.frames[f][:1]]), axis=0).T)
        Lb = np.hypot(*np.diff(np.vstack([b.frames[f], b.frames[f][:1]]), axis=0).T)
        assert np.abs(La - Lb).max() <= SOLVER_AGREEMENT * La.max()
    assert b.certificates.all_regular


def test_close_lengths_single_and_batch():
    phi = np.pi / 2 * np.arange(4)
    L = close_lengths([0.4, 0.2, 0.2, 0.2], phi)
    # A rectangle: opposite sides equal, unit perimeter.
    assert L.sum() == pytest.approx(1.0, abs=1e-15)
    assert L[0] == pytest.approx(L[2], abs=1e-14) and L[1] == pytest.approx(L[3], abs=1e-14)
    batch = close_lengths(np.tile([0.4, 0.2, 0.2, 0.2], (3, 1)), np.tile(phi, (3, 1)))
    assert batch.shape == (3, 4)
    assert np.allclose(batch, L, atol=1e-15)


def test_closing_kkt_residual_meets_tolerance():
    rng = np.random.default_rng(5)
    n = 500
    phi = np.sort(rng.uniform(0, 2 * np.pi, n)) + 0.2 * rng.standard_normal(n)
    a = rng.uniform(0.5, 1.5, n)
    res = newton_close((a / a.sum())[None], phi[None])
    assert res.residual[0] <= KKT_TOL
    L = res.lengths[0]
    assert np.all(L > 0)
    assert abs(np.sum(L * np.exp(1j * phi))) <= 1e-12


def test_different_turning_numbers_are_refused():
    with pytest.raises(TurningNumberError, match="source has turning number 1 and target -1"):
        morph(SQUARE_CCW, SQUARE_CW, [0.5])


def test_infeasible_zero_turning_number_names_t():
    # phi1 = -phi0 (Appendix A): the ideal angles collapse at t = 1/2.
    mirrored = FIGURE_EIGHT * [1, -1]
    with pytest.raises(InfeasibleError, match=r"infeasible for t in \[0\.2, 0\.8\]"):
        morph(FIGURE_EIGHT, mirrored[::1], np.linspace(0, 1, 11))


def test_warm_and_cold_start_give_the_same_frames():
    # Warm starts act between chunks: at n = 2000 a chunk holds 16 frames.
    P0, P1 = _pair(7, 2000)
    times = np.linspace(0, 1, 100)
    warm = morph(P0, P1, times, warm_start=True)
    cold = morph(P0, P1, times, warm_start=False)
    assert np.abs(warm.frames - cold.frames).max() <= REL_TOL * np.ptp(P1)
    assert warm.iterations.sum() < cold.iterations.sum()
