"""Fuzzing the morph: random regular polygons give certified frames or a documented error.

Polygons are drawn with turning numbers -2..3, 3..500 vertices, radii jittered
per vertex, and aspect ratios from 1e-3 to 1e3. For each pair ``morph`` must
either return frames that are all certified regular (and reproduce the inputs
at t = 0 and 1), or raise one of the documented errors for the documented
reason: NotRegularError for an input that is not regular, TurningNumberError
for different turning numbers, InfeasibleError only for turning number 0.
Theorem 5.1 makes equal non-zero turning numbers always feasible, so there
the morph must succeed.
"""

from __future__ import annotations

import numpy as np
from hypothesis import event, given
from hypothesis import strategies as st

from morphcore.closing import KKT_TOL, newton_close
from morphcore.errors import (
    InfeasibleError,
    NotRegularError,
    SolverError,
    TurningNumberError,
)
from morphcore.pipeline import morph
from morphcore.polygon import check_regular, external_angles

from .conftest import examples


def _polygon(tau: int, n: int, seed: int, jitter: float, log_aspect: float, rotation: float) -> np.ndarray:
    rng = np.random.default_rng(seed)
    s = 2 * np.pi * (np.arange(n) + rng.uniform(-0.3, 0.3, n) * (n > 8)) / n
    if tau == 0:  # a figure-eight: x = sin s, y = sin 2s / 2
        x, y = np.sin(s), 0.5 * np.sin(2 * s)
        r = 1 + jitter * rng.uniform(-1, 1, n) * 0.2
        x, y = r * x, r * y
    else:  # |tau| turns around the centre, radii jittered
        r = 1 + jitter * rng.uniform(-1, 1, n)
        a = abs(tau) * s
        x, y = r * np.cos(a), r * np.sin(a)
    x = x * 10.0 ** log_aspect
    c, sn = np.cos(rotation), np.sin(rotation)
    P = np.column_stack([c * x - sn * y, sn * x + c * y])
    return P[::-1].copy() if tau < 0 else P


@st.composite
def polygons(draw, tau=None, n=None):
    tau = draw(st.integers(-2, 3)) if tau is None else tau
    lo = 8 if tau == 0 else max(3, 2 * abs(tau) + 1)
    n = draw(st.integers(lo, 500)) if n is None else max(n, lo)
    P = _polygon(tau, n, draw(st.integers(0, 2**32 - 1)), draw(st.floats(0.0, 0.45)),
                 draw(st.floats(-3.0, 3.0)), draw(st.floats(0.0, 2 * np.pi)))
    return tau, P


@st.composite
def pairs(draw):
    tau0, P0 = draw(polygons())
    tau1 = tau0 if draw(st.integers(0, 4)) else draw(st.integers(-2, 3))
    _, P1 = draw(polygons(tau=tau1, n=len(P0)))
    if len(P1) != len(P0):  # the other turning number needs more vertices: draw both again
        _, P0 = draw(polygons(tau=tau0, n=len(P1)))
    return P0, P1


def _turning(P):
    return int(np.rint(external_angles(P).sum() / (2 * np.pi)))


def _regular(P) -> bool:
    try:
        check_regular(P)
    except NotRegularError:
        return False
    return True


@examples(300)
@given(pairs(), st.integers(2, 12))
def test_fuzz_morph_certified_or_documented_error(pair, T):
    P0, P1 = pair
    times = np.linspace(0.0, 1.0, T)
    try:
        m = morph(P0, P1, times)
    except NotRegularError:
        event("refused: not regular")
        assert not (_regular(P0) and _regular(P1))
        return
    except TurningNumberError:
        event("refused: turning numbers differ")
        assert _turning(P0) != _turning(P1)
        return
    except InfeasibleError:
        event("refused: turning number 0, infeasible")
        assert _turning(P0) == 0
        return
    event(f"morphed, turning number {m.setup.tau}")
    if m.fallback:
        event("Newton fell back to ECOS")
    assert m.certificates.all_regular, m.certificates
    assert np.abs(m.frames[0] - m.setup.P0).max() <= 1e-9 * np.abs(m.setup.P0).max()
    assert np.abs(m.frames[-1] - m.setup.P1).max() <= 1e-9 * np.abs(m.setup.P1).max()


@examples(200)
@given(st.integers(1, 3), st.integers(3, 500), st.integers(0, 2**32 - 1), st.floats(0.0, 6.0),
       st.booleans())
def test_fuzz_newton_converges_or_raises(tau, n, seed, log_spread, reverse):
    """Newton on an ideal curve with tau != 0: a converged closed polygon, or SolverError.

    Never an unconverged frame (SPEC 2.1). When it raises, ``morph`` closes the
    frame another way (see the property above and test_robustness.py).
    """
    rng = np.random.default_rng(seed)
    n = max(n, 2 * tau + 1)
    turns = rng.uniform(0.05, 1.0, n)
    turns *= 2 * np.pi * tau / turns.sum()
    if turns.max() >= np.pi:  # keep every turn below pi: spread the excess evenly
        turns = np.full(n, 2 * np.pi * tau / n)
    phi = np.cumsum(turns)
    if reverse:
        phi = -phi
    a = 10.0 ** rng.uniform(0, log_spread, n)
    a /= a.sum()
    try:
        res = newton_close(a[None], phi[None])
    except SolverError as exc:
        assert "did not converge" in str(exc) and "residual" in str(exc)
        event(f"Newton raised SolverError (n = {n})" if n <= 5 else "Newton raised SolverError (n > 5)")
        return
    event("Newton converged")
    L = res.lengths[0]
    assert res.residual[0] <= KKT_TOL
    assert np.all(L > 0)
    assert abs(L.sum() - 1) <= 1e-12
    gap = np.hypot((L * np.cos(phi)).sum(), (L * np.sin(phi)).sum())
    assert gap <= 1e-10


@examples(150)
@given(polygons(tau=1), st.floats(-3.0, 3.0))
def test_fuzz_property_thin_shapes_morph_into_wide_ones(pair, log_aspect):
    """Wild aspect ratios on both sides: still certified (or an input cusp refused)."""
    _, P0 = pair
    n = len(P0)
    s = 2 * np.pi * np.arange(n) / n
    P1 = np.column_stack([10.0 ** log_aspect * np.cos(s + 0.3), np.sin(s + 0.3)])
    if not _regular(P0):
        return
    m = morph(P0, P1, np.linspace(0, 1, 9))
    assert m.certificates.all_regular
