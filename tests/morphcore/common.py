"""Standard polygons and hypothesis strategies shared by the morphcore tests."""

from __future__ import annotations

import dataclasses
import importlib

import numpy as np
from hypothesis import strategies as st

from morphcore.errors import SolverError

#: Frames and reference data agree to this, relative to the shape's diameter.
REL_TOL = 1e-9

SQUARE_CCW = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
SQUARE_CW = SQUARE_CCW[::-1].copy()
# A figure-eight: two lobes traversed in opposite senses (turning number 0).
_s = np.linspace(0, 2 * np.pi, 40, endpoint=False)
FIGURE_EIGHT = np.c_[np.sin(_s), np.sin(_s) * np.cos(_s)]
# A circle traversed twice, its radius varying so no vertex repeats (turning number 2).
_u = np.linspace(0, 4 * np.pi, 60, endpoint=False)
DOUBLE_LOOP = np.c_[(1 + 0.3 * np.cos(1.5 * _u)) * np.cos(_u), (1 + 0.3 * np.cos(1.5 * _u)) * np.sin(_u)]
# A square whose third vertex turns back on itself: a cusp (turn of pi).
CUSP = np.array([[0, 0], [2, 0], [1, 0], [1, 1]], dtype=float)


def wound_curve(params: np.ndarray, winding: int, coeffs: np.ndarray, scale=(1.0, 1.0),
                rotation: float = 0.0) -> np.ndarray:
    """Polygon sampled from c(s) = R(s) e^{i m s}, R(s) = 1 + sum of small harmonics.

    Its tangent (R' + i m R) e^{i m s} never vanishes and its argument stays
    within a half-turn of m s, so the turning number is exactly ``winding`` = m
    (for a dense enough sampling). ``params`` in [0, 1) are the sample positions.
    """
    s = 2 * np.pi * np.asarray(params)
    R = np.ones_like(s)
    for k, (a, b) in enumerate(coeffs.reshape(-1, 2), start=1):
        R += a * np.cos(k * s) + b * np.sin(k * s)
    z = R * np.exp(1j * winding * s)
    P = np.c_[z.real * scale[0], z.imag * scale[1]]
    c, sn = np.cos(rotation), np.sin(rotation)
    return P @ np.array([[c, sn], [-sn, c]])


@st.composite
def curve_pairs(draw, windings=(1, 2, -1, 3, -2), n_min=20, n_max=160):
    """A source/target pair sampled at the same parameters with one turning number."""
    m = draw(st.sampled_from(windings))
    n = draw(st.integers(n_min, n_max)) * abs(m)
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    # Uneven but well-spread parameters: jittered grid.
    params = (np.arange(n) + rng.uniform(0.05, 0.95, n)) / n
    amp = 0.35 / 3
    c0 = rng.uniform(-amp, amp, 6)
    c1 = rng.uniform(-amp, amp, 6)
    sc0 = (1.0, float(rng.uniform(0.3, 1.0)))
    sc1 = (float(rng.uniform(0.3, 1.0)), 1.0)
    P0 = wound_curve(params, m, c0, sc0, float(rng.uniform(0, 2 * np.pi))) * rng.uniform(0.5, 3)
    P1 = wound_curve(params, m, c1, sc1, float(rng.uniform(0, 2 * np.pi))) + rng.uniform(-2, 2, 2)
    return P0, P1, m


@st.composite
def convex_pairs(draw, n_min=5, n_max=80):
    """Two strictly convex counter-clockwise polygons with the same vertex count."""
    n = draw(st.integers(n_min, n_max))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(2):
        ang = np.sort(rng.uniform(0, 2 * np.pi, n))
        ang = ang + np.linspace(0, 1e-3, n)  # no two directions equal
        # Edge directions sorted by angle close a convex polygon when the edge
        # vectors sum to zero: pick lengths, then remove the mean vector by
        # adding a short closing edge pointing the right way is awkward; instead
        # sample an ellipse at sorted angles (convex by construction).
        a, b = rng.uniform(0.5, 2.0, 2)
        P = np.c_[a * np.cos(ang), b * np.sin(ang)]
        out.append(P)
    return out[0], out[1]


def break_newton(monkeypatch, bad_times):
    """Make every Newton rung fail for the frames at ``bad_times``.

    The chunked closing then hands those frames on unconverged, Newton on the
    dual fails too (everywhere: only those frames reach it), and the fallback
    ladder closes them with ECOS: the way to exercise its last rung without a
    problem that really defeats all three Newton rungs.
    """
    dual_module = importlib.import_module("morphcore.dual_closing")

    def dual_fails(*args, **kwargs):
        raise SolverError("the dual closing solver did not converge (broken by the test)")

    monkeypatch.setattr(dual_module, "dual_close", dual_fails)
    frames_module = importlib.import_module("morphcore.frames")
    real = frames_module.interpolated_chunks

    def broken(L0, L1, phi0, phi1, times, **kwargs):
        for ch in real(L0, L1, phi0, phi1, times, **kwargs):
            bad = np.isclose(np.asarray(times)[ch.index][:, None], np.asarray(bad_times)[None, :]).any(axis=1)
            yield dataclasses.replace(ch, residual=np.where(bad, np.inf, ch.residual))

    monkeypatch.setattr(frames_module, "interpolated_chunks", broken)
