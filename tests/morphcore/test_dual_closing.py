"""Newton on the dual (the closing solver's rescue stage) against the primal-dual solver."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from morphcore.closing import KKT_TOL, newton_close
from morphcore.dual_closing import _x_of_u, dual_close

from ..profiles import examples

#: The two solvers' lengths agree to this, relative to the largest length.
AGREEMENT = 1e-10


@pytest.mark.parametrize("n, seed", [(4, 0), (30, 1), (500, 2), (3000, 3)])
def test_dual_agrees_with_primal_dual(n, seed):
    rng = np.random.default_rng(seed)
    phi = np.sort(rng.uniform(0, 2 * np.pi, n)) + 0.3 * rng.standard_normal(n) / np.sqrt(n)
    a = rng.uniform(0.2, 2.0, n)
    a /= a.sum()
    res = dual_close(a, phi)
    L, resid = res.L, res.residual
    ref = newton_close(a[None], phi[None]).lengths[0]
    assert resid <= KKT_TOL
    assert np.abs(L - ref).max() <= AGREEMENT * ref.max()
    assert np.all(L > 0) and L.sum() == pytest.approx(1.0, abs=KKT_TOL)


@examples(200)
@given(st.floats(-1e6, 1e6, allow_nan=False))
def test_property_inner_root_solves_the_cubic(u):
    x = _x_of_u(np.array([u]))[0]
    assert x > 0
    # g'(x) + u = x - 1/2 - 1/(2 x^2) + u = 0, relative to the terms' size
    assert abs(x - 0.5 - 0.5 / x**2 + u) <= 1e-12 * max(1.0, abs(u), 0.5 / x**2)


@examples(150)
@given(st.integers(3, 12), st.integers(0, 2**32 - 1), st.floats(1.0, 1e3))
def test_property_dual_closes_far_from_closed_ideal_curves(n, seed, spread):
    # Convex directions (one turn) and wildly uneven ideal lengths: strictly
    # feasible (Theorem 5.1) but far from closed, where primal-dual may stall.
    rng = np.random.default_rng(seed)
    turns = rng.uniform(0.05, 1.0, n)
    phi = np.cumsum(2 * np.pi * turns / turns.sum())
    if np.max(np.diff(np.concatenate([phi, phi[:1] + 2 * np.pi]))) >= np.pi - 1e-6:
        return  # a gap of pi or more: the directions do not span the plane
    a = np.exp(rng.uniform(-np.log(spread), np.log(spread), n))
    a /= a.sum()
    res = dual_close(a, phi)
    L, resid = res.L, res.residual
    assert resid <= KKT_TOL
    assert np.all(L > 0)
    assert abs(np.sum(L * np.exp(1j * phi))) <= 1e-12
