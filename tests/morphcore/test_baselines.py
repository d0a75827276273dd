import numpy as np
import pytest

from morphcore.baselines import (
    BASELINES,
    L_TOL_RATIO,
    angle_length,
    angle_length_lengths,
    baseline,
    linear,
    sederberg_weights,
)
from morphcore.certificate import certify
from morphcore.comparison import compare_methods
from morphcore.errors import InputError
from morphcore.ideal import prepare
from morphcore.pipeline import morph
from morphcore.polygon import external_angles

from .figures import SQUARE, pair

TIMES = np.linspace(0, 1, 41)
#: Relative agreement of reproduced inputs (units of the polygon size).
REPRODUCE_TOL = 1e-9


@pytest.mark.parametrize("name", BASELINES)
def test_endpoints_reproduce_inputs(name):
    P0, P1 = pair("fig8_vertices")
    F = baseline(name, P0, P1, [0.0, 1.0]).frames
    np.testing.assert_allclose(F[0], P0, atol=REPRODUCE_TOL)
    np.testing.assert_allclose(F[1], P1, atol=REPRODUCE_TOL)


@pytest.mark.parametrize("name", ["angle-length", "angle-length-uniform"])
def test_angle_length_frames_close(name):
    P0, P1 = pair("fig9_hexagons")
    b = baseline(name, P0, P1, TIMES)
    st = prepare(P0, P1)
    t = TIMES[:, None]
    phi = (1 - t) * st.phi0 + t * st.phi1
    gap = np.abs((b.lengths * np.cos(phi)).sum(-1)) + np.abs((b.lengths * np.sin(phi)).sum(-1))
    assert gap.max() < 1e-12


@pytest.mark.parametrize(
    "L0, L1, expected",
    [
        ([0.5, 0.25, 0.25], [0.5, 0.5, 0.0], [0.25 * L_TOL_RATIO, 0.25, 0.25]),
        ([0.25] * 4, [0.25] * 4, [1e-12] * 4),  # nothing changes: the tiny floor
    ],
)
def test_sederberg_weights(L0, L1, expected):
    np.testing.assert_allclose(sederberg_weights(np.array(L0), np.array(L1)), expected, rtol=1e-12)


def test_uniform_correction_is_least_squares():
    # With S = 1, L - Lbar is the projection of -Lbar onto the span of (cos phi, sin phi).
    rng = np.random.default_rng(0)
    phi = np.sort(rng.uniform(0, 2 * np.pi, 7))[None]
    Lbar = rng.uniform(0.5, 1.5, (1, 7))
    L = angle_length_lengths(Lbar, phi, np.ones(7))
    A = np.stack([np.cos(phi[0]), np.sin(phi[0])], axis=1)
    np.testing.assert_allclose(A.T @ L[0], 0, atol=1e-13)
    d = L[0] - Lbar[0]
    np.testing.assert_allclose(d, A @ np.linalg.lstsq(A, d, rcond=None)[0], atol=1e-13)


def test_figure8_angle_length_changes_turning_number_regmorph_stays_convex():
    P0, P1 = pair("fig8_vertices")
    al = certify(angle_length(P0, P1, TIMES), 1)
    assert set(al.turning_number.tolist()) == {0, 1}
    assert not al.all_regular
    m = morph(P0, P1, TIMES)
    assert m.certificates.all_regular
    assert np.all(external_angles(m.frames) > 0)  # convex throughout


def test_figure9_uniform_weights_give_a_cusp():
    P0, P1 = pair("fig9_hexagons")
    b = baseline("angle-length-uniform", P0, P1, TIMES)
    cert = certify(b.frames, 1)
    assert (b.lengths <= 0).any()  # an edge vanishes and runs backwards
    assert not cert.all_regular
    assert morph(P0, P1, TIMES).certificates.all_regular


def test_linear_is_vertex_interpolation():
    np.testing.assert_allclose(linear(SQUARE, 3 * SQUARE, [0.5])[0], 2 * SQUARE)


def test_compare_table_on_figure8():
    P0, P1 = pair("fig8_vertices")
    rows = {s.method: s for s in compare_methods(P0, P1, TIMES)}
    assert rows["regmorph"].n_irregular == 0
    assert rows["regmorph"].tau_changes == 0
    assert rows["angle-length"].n_irregular > 0
    assert rows["angle-length"].tau_changes == 2  # 1 -> 0 -> 1
    assert rows["angle-length"].min_edge_ratio < 0


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: baseline("bezier", SQUARE, SQUARE, [0.5]), "'bezier' is not a valid method"),
        (lambda: angle_length(SQUARE, SQUARE, [0.5], weights="x"), "'x' is not a valid weights option"),
        (lambda: linear(SQUARE, SQUARE[:3], [0.5]), "same number of vertices"),
        (lambda: linear(SQUARE, SQUARE, [1.5]), "between 0 and 1"),
        (lambda: compare_methods(SQUARE, SQUARE, [0.5], ["nope"]), "'nope' is not a valid method"),
    ],
)
def test_errors(call, match):
    with pytest.raises(InputError, match=match):
        call()
