"""The paper's guarantees (section 6) as property tests over random regular polygons."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from morphcore import morph, turning_number
from morphcore.polygon import external_angles

from ..profiles import examples
from .common import REL_TOL, convex_pairs, curve_pairs

TIMES = np.linspace(0.0, 1.0, 9)
PROPERTY = examples(60)


def _scale(*Ps):
    return max(np.ptp(P, axis=0).max() for P in Ps)


@PROPERTY
@given(curve_pairs())
def test_property_every_frame_certified_with_the_inputs_turning_number(pair):
    P0, P1, m = pair
    assert turning_number(P0) == turning_number(P1) == m
    result = morph(P0, P1, TIMES)
    cert = result.certificates
    assert cert.all_regular
    assert np.all(cert.turning_number == m)


@PROPERTY
@given(curve_pairs())
def test_property_time_reversal(pair):
    P0, P1, _ = pair
    forward = morph(P0, P1, TIMES)
    backward = morph(P1, P0, 1.0 - TIMES)
    assert np.abs(forward.frames - backward.frames).max() <= REL_TOL * _scale(P0, P1)


@PROPERTY
@given(curve_pairs(), st.floats(0, 2 * np.pi), st.floats(0.01, 100), st.tuples(
    st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)))
def test_property_similarity_invariance(pair, angle, scale, shift):
    P0, P1, _ = pair
    R = np.array([[np.cos(angle), np.sin(angle)], [-np.sin(angle), np.cos(angle)]])
    move = lambda P: scale * P @ R + np.array(shift)  # noqa: E731
    base = morph(P0, P1, TIMES)
    moved = morph(move(P0), move(P1), TIMES)
    expected = move(base.frames)
    tol = REL_TOL * scale * _scale(P0, P1) + 1e-12 * np.abs(shift).max()
    assert np.abs(moved.frames - expected).max() <= max(tol, 1e-9)


@PROPERTY
@given(convex_pairs())
def test_property_convexity_preservation(pair):
    P0, P1 = pair
    result = morph(P0, P1, TIMES)
    theta = external_angles(result.frames)
    # Convex (Lemma 6.1): every turn is non-negative and they add up to one turn.
    assert np.all(theta >= -1e-12)
    assert np.all(result.certificates.turning_number == 1)


@PROPERTY
@given(curve_pairs(n_max=80), st.data())
def test_property_identity_preservation(pair, data):
    P0, P1, _ = pair
    n = len(P0)
    j = data.draw(st.integers(0, n - 1))
    alpha = data.draw(st.floats(0.1, 0.9))
    split = lambda P: np.insert(P, j + 1, (1 - alpha) * P[j] + alpha * P[(j + 1) % n], axis=0)  # noqa: E731
    base = morph(P0, P1, TIMES)
    refined = morph(split(P0), split(P1), TIMES)
    kept = np.delete(refined.frames, j + 1, axis=1)
    tol = REL_TOL * _scale(P0, P1)
    assert np.abs(kept - base.frames).max() <= tol
    on_edge = (1 - alpha) * base.frames[:, j] + alpha * base.frames[:, (j + 1) % n]
    assert np.abs(refined.frames[:, j + 1] - on_edge).max() <= tol
