"""Vectorised coordinate text (io_svg.numbers via io_svg.write.path_ds): the same bytes as
formatting every number on its own with ``"%.{d}f" % (round(v, d) + 0.0)``."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra import numpy as hnp

from io_svg.numbers import fixed_rows
from io_svg.write import _polygon_d as reference_polygon  # the plain path: one number at a time
from io_svg.write import path_d, path_ds


def reference(subpaths, decimals):
    T = subpaths[0].shape[0]
    return ["".join(reference_polygon(F[f], decimals) for F in subpaths) for f in range(T)]


COORD = st.one_of(
    st.floats(-1e6, 1e6, allow_nan=False),
    st.floats(-1e-3, 1e-3, allow_nan=False),
    st.sampled_from([0.0, -0.0, 0.5, -0.5, 0.0005, -0.0005, 1.0005, 9.9995, 99999.99995, 1e-300]),
)


@given(frames=hnp.arrays(np.float64, st.tuples(st.integers(1, 4), st.integers(2, 9), st.just(2)),
                         elements=COORD),
       decimals=st.integers(0, 9))
def test_property_same_text_as_one_number_at_a_time(frames, decimals):
    assert path_ds([frames], decimals) == reference([frames], decimals)


@given(a=hnp.arrays(np.float64, st.tuples(st.just(3), st.integers(2, 6), st.just(2)), elements=COORD),
       b=hnp.arrays(np.float64, st.tuples(st.just(3), st.integers(2, 6), st.just(2)), elements=COORD),
       decimals=st.integers(0, 6))
def test_property_several_subpaths(a, b, decimals):
    assert path_ds([a, b], decimals) == reference([a, b], decimals)


@pytest.mark.parametrize("values, decimals, text", [
    ([0.0, -0.0], 3, "M0.000 0.000L"),
    ([-0.0004, 0.0004], 3, "M0.000 0.000L"),
    ([-0.0006, 12345.6789], 2, "M0.00 12345.68L"),
    ([2.5, -2.5], 0, "M2 -2L"),  # round half to even, as numpy.round
    ([123456789012.5, 1.0], 3, "M123456789012.500 1.000L"),
])
def test_fixed_rows_cases(values, decimals, text):
    prefix = np.array([ord("M"), 0])
    suffix = np.array([ord(" "), ord("L")])
    assert fixed_rows(np.array([values]), decimals, prefix, suffix) == [text]


@pytest.mark.parametrize("bad", [np.inf, np.nan, 1e300])
def test_numbers_beyond_exact_integers_fall_back(bad):
    P = np.array([[0.0, 0.0], [1.0, bad], [2.0, 1.0]])
    assert fixed_rows(P.reshape(1, -1), 3, np.zeros(6), np.zeros(6)) is None
    assert path_d([P], 3) == reference_polygon(P, 3)


def test_coinciding_neighbours_get_more_decimals_in_that_frame_only():
    F = np.array([[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
                  [[0.0, 0.0], [0.0001, 0.0], [0.0, 0.0002]]])
    big = np.array([[[5.0, 5.0], [9.0, 5.0], [5.0, 9.0]]] * 2)
    assert path_ds([F, big], 2) == reference([F, big], 2)
    assert path_ds([F, big], 2)[1] == "M0.0000 0.0000L0.0001 0.0000 0.0000 0.0002ZM5.00 5.00L9.00 5.00 5.00 9.00Z"
