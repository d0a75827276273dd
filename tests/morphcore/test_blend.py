"""Blends of several polygons (section 8, Figure 13)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from morphcore import morph
from morphcore.blending import blend, check_weights, grid_weights, prepare_blend
from morphcore.errors import InputError, NotRegularError, TurningNumberError

from ..profiles import examples
from .common import CUSP, DOUBLE_LOOP, SQUARE_CCW, curve_pairs, wound_curve

PARAMS = (np.arange(48) + 0.5) / 48


def shapes(m: int, winding: int = 1, seed: int = 0):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(m):
        c = rng.uniform(-0.1, 0.1, 6)
        out.append(wound_curve(PARAMS, winding, c, (1.0, float(rng.uniform(0.4, 1.0))),
                               float(rng.uniform(0, 2 * np.pi))) * rng.uniform(0.5, 2) + rng.uniform(-3, 3, 2))
    return out


@pytest.mark.parametrize("m", [2, 3, 5])
def test_unit_weight_gives_back_each_input(m):
    polys = shapes(m, seed=m)
    b = blend(polys, np.eye(m))
    for l in range(m):
        scale = np.ptp(polys[l], axis=0).max()
        assert np.abs(b.frames[l] - polys[l]).max() <= 1e-9 * scale
    assert b.certificates.all_regular


def test_two_inputs_is_the_morph():
    P0, P1 = shapes(2, seed=7)
    t = np.linspace(0, 1, 7)
    b = blend([P0, P1], np.column_stack([1 - t, t]))
    m = morph(P0, P1, t)
    assert np.abs(b.frames - m.frames).max() <= 1e-9 * np.ptp(P0, axis=0).max()


def test_weights_order_does_not_matter():
    A, B, C = shapes(3, seed=3)
    w = [0.2, 0.3, 0.5]
    f1 = blend([A, B, C], w).frames[0]
    f2 = blend([C, A, B], [0.5, 0.2, 0.3]).frames[0]
    # k alignment is to the first input in each case; the frames agree.
    assert np.abs(f1 - f2).max() <= 1e-8 * np.ptp(A, axis=0).max()


def test_ideal_curve_is_the_weighted_mean():
    polys = shapes(3, seed=11)
    setup = prepare_blend(polys)
    w = np.array([0.25, 0.25, 0.5])
    b = blend(None, w, setup=setup)
    F = b.frames[0]
    E = np.roll(F, -1, axis=0) - F
    phi = np.arctan2(E[:, 1], E[:, 0])
    target = w @ setup.phi
    # Closing changes only lengths: every edge keeps the blended direction.
    assert np.abs(np.angle(np.exp(1j * (phi - target)))).max() < 1e-9


def test_grid_corners_and_regularity():
    polys = shapes(4, seed=5)
    W = grid_weights(4, 4)
    assert W.shape == (16, 4)
    assert np.allclose(W.sum(axis=1), 1)
    b = blend(polys, W)
    assert b.certificates.all_regular
    for corner, cell in zip(range(4), (0, 3, 12, 15)):
        assert np.abs(b.frames[cell] - polys[corner]).max() <= 1e-9 * np.ptp(polys[corner], axis=0).max()


def test_grid_weights_bilinear_centre():
    W = grid_weights(3, 3)
    assert np.allclose(W[4], [0.25, 0.25, 0.25, 0.25])
    with pytest.raises(InputError, match="at least 2 rows"):
        grid_weights(1, 4)


def test_turning_number_two():
    polys = shapes(3, winding=2, seed=2)
    b = blend(polys, [[0.3, 0.3, 0.4], [0.0, 0.5, 0.5]])
    assert b.certificates.all_regular
    assert set(b.certificates.turning_number.tolist()) == {2}


@pytest.mark.parametrize(
    "weights, message",
    [
        ([0.5, 0.6, 0.0], r"must sum to 1, but 0\.5, 0\.6, 0 sum to 1\.1"),
        ([0.5, 0.25, 0.2], r"sum to 0\.95"),
        ([1.2, -0.2, 0.0], r"non-negative, but 1\.2, -0\.2, 0 has -0\.2"),
        ([0.5, 0.5], r"expected 3 blend weights"),
        ([np.nan, 0.5, 0.5], r"finite"),
    ],
)
def test_bad_weights(weights, message):
    polys = shapes(3)
    with pytest.raises(InputError, match=message):
        blend(polys, weights)


def test_check_weights_rescales_rounding():
    W = check_weights([1 / 3, 1 / 3, 1 / 3 + 1e-12], 3)
    assert abs(W.sum() - 1) < 1e-15


@pytest.mark.parametrize(
    "polys, error, message",
    [
        ([SQUARE_CCW], InputError, "at least 2 polygons"),
        ([SQUARE_CCW, np.r_[SQUARE_CCW, [[0.5, 0.5]]]], InputError, "same number of vertices"),
        ([SQUARE_CCW, SQUARE_CCW[::-1]], TurningNumberError, "turning number 1 and input 1 has -1"),
        ([SQUARE_CCW, CUSP], NotRegularError, "cusp at vertex"),
    ],
)
def test_bad_inputs(polys, error, message):
    with pytest.raises(error, match=message):
        blend(polys, np.full(len(polys), 1 / len(polys)))


def test_different_turning_numbers_named():
    loop = DOUBLE_LOOP
    one = wound_curve(np.arange(60) / 60, 1, np.zeros(6))
    with pytest.raises(TurningNumberError, match="input 0 has turning number 2 and input 1 has 1"):
        blend([loop, one], [0.5, 0.5])


@examples(25)
@given(curve_pairs(n_min=10, n_max=60), st.floats(0, 1), st.floats(0, 1))
def test_property_every_blend_is_regular(pair, u, v):
    P0, P1, _ = pair
    P2 = 0.5 * (P0 + np.roll(P1, 0, axis=0)) * 1.3  # a third curve with the same parameters
    try:
        prepare_blend([P0, P1, P2])
    except (NotRegularError, TurningNumberError):
        return  # the averaged curve may not be regular: not a blend input
    w = np.array([u * (1 - v), (1 - u) * (1 - v), v])
    w = w / w.sum() if w.sum() > 0 else np.array([1.0, 0, 0])
    b = blend([P0, P1, P2], w)
    assert b.certificates.all_regular
