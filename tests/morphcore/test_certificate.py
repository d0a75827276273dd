"""Certificates (SPEC 2.2): the crossing count and the largest turn against the angle sum."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from morphcore.certificate import certify
from morphcore.polygon import external_angles, turning_numbers

from ..profiles import examples
from .common import FIGURE_EIGHT, SQUARE_CCW, wound_curve


def _same_as_angle_sum(P):
    c = certify(P, 0)
    np.testing.assert_array_equal(c.turning_number, turning_numbers(P))
    np.testing.assert_allclose(c.max_turn, np.abs(external_angles(P)).max(axis=-1), rtol=1e-12, atol=1e-15)


def test_wound_curves_squares_and_figure_eights():
    for winding in (-3, -1, 1, 2, 5):
        P = wound_curve(np.arange(400) / 400, winding, np.array([0.2, -0.1, 0.05, 0.03]))
        assert certify(P, winding).turning_number.tolist() == [winding]
        _same_as_angle_sum(P[None])
    assert certify(np.stack([SQUARE_CCW, SQUARE_CCW[::-1]]), 1).turning_number.tolist() == [1, -1]
    assert certify(FIGURE_EIGHT, 0).turning_number.tolist() == [0]


@examples(200)
@given(arrays(np.float64, st.tuples(st.integers(1, 3), st.integers(3, 30), st.just(2)),
              elements=st.floats(-10, 10, allow_nan=False, width=64)))
def test_property_random_polygons(P):
    _same_as_angle_sum(P)


@examples(200)
@given(arrays(np.float64, st.tuples(st.integers(1, 3), st.integers(3, 20), st.just(2)),
              elements=st.integers(-3, 3).map(float)))
def test_property_integer_polygons_with_zero_edges_and_reversals(P):
    # Repeated vertices (zero-length edges) and exact reversals (turns of pi): the angle sum.
    _same_as_angle_sum(P)


def test_the_largest_turn_near_pi_is_found_even_when_cosines_tie():
    # Two spikes whose cosines both round to -1: the frame's largest turn is the sharper
    # one (within ANGLE_MARGIN of pi, so the frame is not regular), wherever it comes.
    P = np.array([[[1e-10, 1.0], [0.0, 0.0], [0.0, 3.0]]])
    _same_as_angle_sum(P)
    spikes = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 1e-7], [-5.0, 3.0], [0.0, 3.0 + 5e-9], [0.0, 6.0]])
    _same_as_angle_sum(spikes[None])
    assert certify(spikes, 0).max_turn[0] == np.abs(external_angles(spikes[None])).max()
