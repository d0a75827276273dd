"""Cyclic start-shift search (morphcore.align) against brute force."""

import numpy as np
import pytest

from morphcore.align import best_cyclic_shift, best_cyclic_shift_position, shift_cost
from morphcore.polygon import edge_angles

#: Costs from the FFT search and brute force agree to this (relative).
COST_RTOL = 1e-9


def _random_phi(rng, n, tau):
    theta = rng.normal(0, 0.4, n)
    theta += (2 * np.pi * tau - theta.sum()) / n  # close the curve: total turn 2 pi tau
    return np.cumsum(theta) + rng.uniform(-np.pi, np.pi)


def _brute(phi0, phi1, tau, w):
    return min((shift_cost(phi0, phi1, tau, d, k, w), d, k) for d in range(len(phi0)) for k in range(-6, 7))


@pytest.mark.parametrize("n", [1, 2, 3, 7, 32, 101])
@pytest.mark.parametrize("tau", [-2, -1, 0, 1, 3])
@pytest.mark.parametrize("weighted", [False, True])
def test_matches_brute_force(n, tau, weighted):
    rng = np.random.default_rng(1000 * n + 10 * tau + weighted)
    phi0, phi1 = _random_phi(rng, n, tau), _random_phi(rng, n, tau)
    w = rng.uniform(0.1, 3, n) if weighted else None
    shift, k, cost = best_cyclic_shift(phi0, phi1, tau, w)
    bcost, bshift, bk = _brute(phi0, phi1, tau, w)
    assert cost == pytest.approx(bcost, rel=COST_RTOL, abs=1e-12)
    assert cost == pytest.approx(shift_cost(phi0, phi1, tau, shift, k, w), rel=COST_RTOL)


def test_recovers_a_known_rotation_of_the_start():
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    P = np.column_stack([np.cos(t) * (2 + np.cos(3 * t)), np.sin(t) * (2 + np.cos(3 * t))])
    phi = edge_angles(P)
    shift, _, cost = best_cyclic_shift(phi, edge_angles(np.roll(P, -17, axis=0)), 1)
    assert shift == 60 - 17 and cost == pytest.approx(0, abs=1e-18)


@pytest.mark.parametrize("n", [3, 10, 57])
def test_position_matches_brute_force(n):
    rng = np.random.default_rng(n)
    P0, P1 = rng.normal(size=(n, 2)), rng.normal(size=(n, 2)) + 5
    shift, cost = best_cyclic_shift_position(P0, P1)
    c0, c1 = P0 - P0.mean(0), P1 - P1.mean(0)
    brute = [np.sum((np.roll(c1, -d, axis=0) - c0) ** 2) for d in range(n)]
    assert shift == int(np.argmin(brute)) and cost == pytest.approx(min(brute))


def test_length_mismatch():
    with pytest.raises(ValueError, match="same length"):
        best_cyclic_shift(np.zeros(3), np.zeros(4), 1)
