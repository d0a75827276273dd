"""The start-up-free stand-ins give exactly what they stand in for: morphcore.distinct for
np.unique, morphcore.distinct.median for np.median, morphcore.nesting._room's direct distances
for scipy's k-d tree (the written files depend on them bit for bit)."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from morphcore.distinct import median as _median
from morphcore import nesting
from morphcore.distinct import distinct, distinct_rows

from ..profiles import examples

FINITE = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)


@examples(200)
@given(a=hnp.arrays(np.int64, st.integers(0, 40), elements=st.integers(-5, 5)))
def test_distinct_is_np_unique(a):
    got = distinct(a)
    assert got.dtype == a.dtype and got.tolist() == np.unique(a).tolist()


@examples(200)
@given(a=hnp.arrays(np.float64, st.integers(1, 40), elements=FINITE))
def test_distinct_floats_and_median(a):
    assert distinct(a).tolist() == np.unique(a).tolist()
    assert _median(a) == float(np.median(a))


@examples(100)
@given(a=hnp.arrays(np.int64, st.tuples(st.integers(0, 30), st.just(2)), elements=st.integers(0, 3)))
def test_distinct_rows_is_np_unique_of_rows(a):
    assert distinct_rows(a).tolist() == np.unique(a, axis=0).reshape(-1, 2).tolist()


@examples(60)
@given(pts=hnp.arrays(np.float64, st.tuples(st.integers(1, 80), st.just(2)), elements=FINITE),
       ring=hnp.arrays(np.float64, st.tuples(st.integers(3, 300), st.just(2)), elements=FINITE))
def test_room_without_the_tree_is_the_trees_distance(pts, ring):
    from scipy.spatial import cKDTree

    V = np.concatenate([ring, 0.5 * (ring + np.roll(ring, -1, axis=0))])
    tree = cKDTree(V).query(pts)[0]
    direct = nesting._direct_room(pts, V)
    assert direct.tolist() == tree.tolist()
