"""Exact diameters (support filter, then brute force or batched hull + calipers) against brute force, and placement."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import morphcore.placement as placement
from morphcore.placement import centre_of_mass, diameter, place

from ..profiles import examples
from .common import SQUARE_CCW, FIGURE_EIGHT


def brute(F: np.ndarray) -> float:
    """Largest distance over all pairs (the definition)."""
    F = np.asarray(F, dtype=np.float64)
    if len(F) == 0:
        return 0.0
    D = F[:, None, :] - F[None, :, :]
    return float(np.hypot(D[..., 0], D[..., 1]).max())  # hypot: no under- or overflow


def _sets():
    rng = np.random.default_rng(7)
    th = rng.uniform(0, 2 * np.pi, 300)
    out = {
        "one point": np.array([[1.5, -2.0]]),
        "two points": np.array([[0.0, 0.0], [3.0, 4.0]]),
        "two equal points": np.array([[1.0, 1.0], [1.0, 1.0]]),
        "triangle": np.array([[0.0, 0.0], [1.0, 0.0], [0.2, 3.0]]),
        "all equal": np.full((17, 2), 0.25),
        "collinear": np.outer(rng.normal(size=40), [1.0, 2.0]) + 0.5,
        "collinear vertical": np.c_[np.zeros(30), rng.normal(size=30)],
        "collinear horizontal": np.c_[rng.normal(size=30), np.full(30, 3.0)],
        "grid with duplicates": np.round(rng.normal(size=(60, 2)) * 2) / 2,
        "circle": np.c_[np.cos(th), np.sin(th)],
        "square": SQUARE_CCW,
        "square sides": np.concatenate([np.c_[np.linspace(0, 1, 20), np.zeros(20)],
                                        np.c_[np.ones(20), np.linspace(0, 1, 20)],
                                        np.c_[np.linspace(1, 0, 20), np.ones(20)],
                                        np.c_[np.zeros(20), np.linspace(1, 0, 20)]]),
        "figure eight": FIGURE_EIGHT,
        "far from origin": rng.normal(size=(50, 2)) * 1e-3 + 1e6,
        "thin sliver": np.c_[rng.uniform(0, 1, 80), rng.uniform(0, 1e-12, 80)],
        "tiny (squares underflow)": rng.normal(size=(30, 2)) * 1e-200,
        "huge (squares overflow)": rng.normal(size=(30, 2)) * 1e200,
        "negative zero": np.array([[-1.5, -1.0], [0.0, 1.5], [0.5, -0.0], [-1.5, -0.0], [-0.0, 1.5]]),
    }
    return out


SETS = _sets()


@pytest.mark.parametrize("name", sorted(SETS))
def test_diameter_equals_brute_force(name):
    P = SETS[name]
    assert diameter(P) == pytest.approx(brute(P), rel=1e-12, abs=1e-300)


@pytest.mark.parametrize("name", sorted(SETS))
def test_hull_path_equals_brute_force(name, monkeypatch):
    # Every frame past the support filter goes to the batched hull, none to brute force.
    monkeypatch.setattr(placement, "_BRUTE_MAX", 0)
    P = SETS[name]
    assert diameter(P) == pytest.approx(brute(P), rel=1e-12, abs=1e-300)


@pytest.mark.parametrize("name", sorted(SETS))
def test_qhull_fallback_equals_brute_force(name, monkeypatch):
    # One round only: every frame whose chains are not final after it goes to qhull.
    monkeypatch.setattr(placement, "_BRUTE_MAX", 0)
    monkeypatch.setattr(placement, "_MAX_ROUNDS", 1)
    P = SETS[name]
    assert diameter(P) == pytest.approx(brute(P), rel=1e-12, abs=1e-300)


def test_batch_equals_frame_by_frame_and_brute_force():
    rng = np.random.default_rng(3)
    T, n = 40, 35
    P = rng.normal(size=(T, n, 2)) * rng.uniform(0.01, 100, (T, 1, 1))
    P[5] = np.round(P[5])  # ties and duplicates in one frame only
    P[6] = P[6, :1]  # a frame collapsed to a point
    P[7, :, 1] = 2 * P[7, :, 0]  # a collinear frame
    d = diameter(P)
    assert d.shape == (T,)
    assert d[6] == 0.0
    np.testing.assert_allclose(d, [brute(F) for F in P], rtol=1e-12)
    np.testing.assert_array_equal(d, [diameter(F) for F in P])


def test_blocks_of_frames_give_the_same_diameters(monkeypatch):
    rng = np.random.default_rng(4)
    P = rng.normal(size=(12, 50, 2))
    whole = diameter(P)
    monkeypatch.setattr(placement, "_BLOCK_VALUES", 120)  # two frames per block
    np.testing.assert_array_equal(diameter(P), whole)


def test_non_finite_frames_have_nan_diameter():
    P = np.random.default_rng(5).normal(size=(3, 10, 2))
    P[1, 4, 0] = np.nan
    P[2, 0, 1] = np.inf
    d = diameter(P)
    assert np.isnan(d[1]) and np.isnan(d[2]) and d[0] == pytest.approx(brute(P[0]), rel=1e-12)


def test_empty_inputs():
    assert diameter(np.zeros((0, 5, 2))).shape == (0,)
    assert diameter(np.zeros((0, 2))) == 0.0


def test_bad_shape_is_refused():
    with pytest.raises(ValueError, match=r"shape \(n, 2\) or \(T, n, 2\), not \(4, 3\)"):
        diameter(np.zeros((4, 3)))


@examples(150)
@given(arrays(np.float64, st.tuples(st.integers(1, 4), st.integers(1, 40), st.just(2)),
              elements=st.integers(-6, 6).map(float)))
def test_property_integer_points_with_many_ties(P):
    np.testing.assert_allclose(diameter(P), [brute(F) for F in P], rtol=1e-12)


@examples(100)
@given(arrays(np.float64, st.tuples(st.integers(1, 3), st.integers(2, 60), st.just(2)),
              elements=st.floats(-1e3, 1e3, allow_nan=False, width=64)))
def test_property_random_floats(P):
    np.testing.assert_allclose(diameter(P), [brute(F) for F in P], rtol=1e-12, atol=1e-300)


def test_dense_smooth_curve_many_rounds():
    # A dense, gently curved hull (slow to peel one vertex per round).
    s = np.linspace(0, 2 * np.pi, 5000, endpoint=False)
    r = 1 + 0.3 * np.cos(3 * s) + 0.05 * np.sin(17 * s)
    P = np.c_[r * np.cos(s), 0.4 * r * np.sin(s)]
    from scipy.spatial import ConvexHull

    H = P[ConvexHull(P).vertices]
    assert diameter(P) == pytest.approx(brute(H), rel=1e-12)


def test_place_scales_to_the_diameter_and_moves_the_centre():
    F = np.stack([SQUARE_CCW, 3 * SQUARE_CCW + 1])
    out = place(F, np.array([2.0, 5.0]), np.array([[0.0, 0.0], [1.0, -1.0]]))
    np.testing.assert_allclose(diameter(out), [2.0, 5.0], rtol=1e-14)
    np.testing.assert_allclose(centre_of_mass(out), [[0.0, 0.0], [1.0, -1.0]], atol=1e-14)


def test_support_filter_keeps_few_vertices_of_a_curve_and_is_exact(monkeypatch):
    # A dense star-like curve: the filter leaves each frame few enough vertices for brute force.
    s = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    frames = []
    for k in range(6):
        r = 1 + 0.25 * np.cos(5 * s + k) + 0.02 * np.sin(23 * s)
        frames.append(np.c_[r * np.cos(s), (0.6 + 0.05 * k) * r * np.sin(s)])
    P = np.stack(frames)
    kept = []
    brute_diameters = placement._brute_diameters

    def spy(f_id, *args):
        kept.append(np.bincount(f_id))
        return brute_diameters(f_id, *args)

    monkeypatch.setattr(placement, "_brute_diameters", spy)
    d = diameter(P)
    assert kept and np.concatenate(kept).max() <= placement._BRUTE_MAX
    np.testing.assert_allclose(d, [brute(F) for F in P], rtol=1e-12)
