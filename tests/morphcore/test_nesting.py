"""Nesting of compound shapes: box sweep, containment, per-frame faults and their repair."""

import numpy as np
import pytest

from morphcore.certificate import certify
from morphcore.nesting import box_pairs, containment, nesting_faults, points_in_polygon
from morphcore.nesting_repair import keep_nested

SQ = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)


def square(x, y, s):
    return SQ * s + (x, y)


@pytest.mark.parametrize("m, seed", [(2, 0), (40, 1), (300, 2)])
def test_box_pairs_equal_brute_force(m, seed):
    rng = np.random.default_rng(seed)
    lo = rng.random((m, 2)) * 10
    hi = lo + rng.random((m, 2)) * 3
    pairs, _ = box_pairs(lo, hi)
    brute = {(i, j) for i in range(m) for j in range(i + 1, m)
             if np.all(lo[i] <= hi[j]) and np.all(lo[j] <= hi[i])}
    assert {tuple(p) for p in pairs.tolist()} == brute
    assert len(pairs) == len(brute)  # never twice


def test_box_pairs_of_a_column_and_a_grid_stay_linear():
    # boxes in one column all overlap in x: a plain x-sweep would test k^2 / 2 pairs
    k = 3000
    lo = np.stack([np.zeros(k), 3.0 * np.arange(k)], axis=1)
    pairs, tests = box_pairs(lo, lo + 1)
    assert len(pairs) == 0 and tests <= 2 * k
    g = np.arange(k)
    lo = np.stack([3.0 * (g % 55), 3.0 * (g // 55)], axis=1)
    pairs, tests = box_pairs(lo, lo + 1)
    assert len(pairs) == 0 and tests <= 4 * k


@pytest.mark.parametrize(
    "polys, parents, depths",
    [
        ([square(0, 0, 10), square(3, 3, 4)], [-1, 0], [0, 1]),
        ([square(3, 3, 4), square(0, 0, 10)], [1, -1], [1, 0]),
        ([square(0, 0, 10), square(1, 1, 8), square(2, 2, 2), square(5, 5, 2)], [-1, 0, 1, 1], [0, 1, 2, 2]),
        ([square(0, 0, 1), square(2, 0, 1)], [-1, -1], [0, 0]),
    ],
)
def test_containment(polys, parents, depths):
    c = containment(polys)
    assert c.parents.tolist() == parents and c.depths.tolist() == depths


@pytest.mark.parametrize(
    "hole, sibling, faults",
    [
        (square(2, 2, 2), square(6, 6, 2), []),
        (square(9, 2, 2), square(6, 6, 2), [(1, 0, "crosses its parent")]),
        (square(20, 2, 2), square(6, 6, 2), [(1, 0, "leaves its parent")]),
        (square(5, 5, 2), square(6, 6, 2), [(1, 2, "crosses a sibling")]),
        (square(6.5, 6.5, 1), square(6, 6, 2), [(1, 2, "lies inside a sibling")]),
    ],
)
def test_nesting_faults(hole, sibling, faults):
    assert nesting_faults([square(0, 0, 10), hole, sibling], [-1, 0, 0]) == faults


def test_keep_nested_shrinks_a_hole_back_inside_and_keeps_the_certificate():
    t = np.linspace(0, 1, 9)
    outer = np.stack([square(0, 0, 10)] * len(t))
    # a hole drifting out through the right wall and back
    x = 4 + 8 * np.sin(np.pi * t)
    hole = np.stack([square(xi, 4, 2) for xi in x])
    before = certify(hole, 1)
    res = keep_nested([outer, hole], [-1, 0])
    assert res.ok.all()
    assert res.adjusted.tolist() == [bool(xi + 2 >= 10) for xi in x]
    assert not res.adjusted[0] and not res.adjusted[-1]
    for f in range(len(t)):
        assert nesting_faults([outer[f], hole[f]], [-1, 0]) == []
        assert points_in_polygon(hole[f], outer[f]).all()
    after = certify(hole, 1)
    np.testing.assert_allclose(after.min_edge, before.min_edge, rtol=1e-12)
    np.testing.assert_allclose(after.max_turn, before.max_turn, rtol=1e-9)
