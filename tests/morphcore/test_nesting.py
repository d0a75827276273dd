"""Nesting of compound shapes: box sweep, containment, per-frame faults and their repair."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from morphcore import nesting
from morphcore.certificate import certify
from morphcore.nesting import box_pairs, containment, nesting_faults, points_in_polygon
from morphcore.nesting_repair import keep_nested

from ..profiles import examples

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


# _room's two paths: the k-d tree (scipy.spatial loaded, or many pairs) and every pair
# directly. Which one runs depends on what the process has imported, so they must give
# the same distances to the bit.
ICONS = Path(__file__).resolve().parents[1] / "data" / "icons"
#: Compound icons whose parts nest (several of them repaired by keep_nested in a morph).
ROOM_ICONS = ["mdi/movie-open-star.svg", "mdi/slot-machine.svg", "mdi/cog.svg", "material/ic_hdr_strong_24px.svg",
              "material/ic_texture_24px.svg", "fontawesome/regular-soccer-ball.svg",
              "adwaita/categories-emoji-nature-symbolic.svg", "adwaita/legacy-help-faq-symbolic.svg"]


def _same_bits(points, V):
    direct, tree = nesting._direct_room(points, V), nesting._tree_room(points, V)
    assert direct.dtype == tree.dtype == np.float64
    assert direct.tobytes() == tree.tobytes()
    return direct


@examples(200)
@given(st.integers(0, 2**32 - 1))
def test_property_room_by_tree_and_directly_is_the_same_to_the_bit(seed):
    """Boundaries of 1-3000 points and 1-600 points at scales from 1e-6 to 1e6 and far from
    the origin, some points on boundary points (distance 0), some boundary points repeated."""
    rng = np.random.default_rng(seed)
    scale, off = 10.0 ** rng.uniform(-6, 6), rng.uniform(-1, 1, 2) * 10.0 ** rng.uniform(0, 7)
    V = rng.random((int(rng.integers(1, 3000)), 2)) * scale + off
    if rng.random() < 0.3:
        V = np.concatenate([V, V[: len(V) // 3]])
    points = rng.random((int(rng.integers(1, 600)), 2)) * scale + off
    if rng.random() < 0.5:
        k = len(points) // 2
        points[:k] = V[rng.integers(0, len(V), k)]
    _same_bits(points, V)


@pytest.mark.parametrize("name", ROOM_ICONS)
def test_room_of_real_icons_is_the_same_by_either_path(name):
    """Every part of a real compound icon with the parts it holds, as free_point measures
    them: the FREE_GRID grid over its box and the boundary vertices themselves."""
    from io_svg.inputs import prepare_inputs

    f = ICONS / name
    polys = [p.P0 for p in prepare_inputs(f, f).pairs]
    parents = containment(polys).parents
    for r, region in enumerate(polys):
        holes = [polys[c] for c in np.flatnonzero(parents == r)]
        lo, hi = region.min(axis=0), region.max(axis=0)
        g = (np.arange(nesting.FREE_GRID) + 0.5) / nesting.FREE_GRID
        grid = np.stack(np.meshgrid(lo[0] + g * (hi[0] - lo[0]), lo[1] + g * (hi[1] - lo[1])), -1).reshape(-1, 2)
        V = nesting._boundary_points([region, *holes])
        for points in (grid, np.concatenate([region, *holes])):
            room = _same_bits(points, V)
            assert room.tobytes() == nesting._room(points, [region, *holes]).tobytes()


def _star(rng, R, k):
    """A star-shaped polygon about the origin with k vertices (angles jittered about
    2 pi i / k, so never a sliver): long straight edges, the kind free_point's room (to
    vertices and edge midpoints only) misjudges."""
    th = 2 * np.pi * (np.arange(k) + rng.uniform(-0.3, 0.3, k)) / k
    r = R * rng.uniform(0.4, 1.0, k)
    return np.c_[r * np.cos(th), r * np.sin(th)]


def _blob(rng, centre, rho, k):
    """A small wobbly polygon of k vertices drawn clockwise (a hole)."""
    th = np.linspace(0, 2 * np.pi, k, endpoint=False)[::-1]
    r = rho * (1 + 0.3 * np.cos(3 * th + rng.uniform(0, 2 * np.pi)))
    return np.c_[centre[0] + r * np.cos(th), centre[1] + r * np.sin(th)]


@examples(150)
@given(st.integers(0, 2**32 - 1))
def test_property_keep_nested_settles_every_frame_by_a_homothety(seed):
    """A contour with long straight edges and one or two holes anywhere (inside, across the
    contour, outside, across each other), at scales 1e-3..1e3: after keep_nested every frame
    keeps the nesting, every moved hole is a homothety of itself (factor in (0, 1]), and the
    frames that kept their nesting are untouched."""
    rng = np.random.default_rng(seed)
    R, T, holes = 10.0 ** rng.uniform(-3, 3), 4, int(rng.integers(1, 3))
    k = int(rng.integers(3, 10))
    parts = [np.stack([_star(rng, R, k) for _ in range(T)])]
    for _ in range(holes):
        k = int(rng.integers(3, 40))
        parts.append(np.stack([_blob(rng, rng.uniform(-1.2, 1.2, 2) * R, R * 10.0 ** rng.uniform(-2, -0.3), k)
                               for _ in range(T)]))
    parents = [-1] + [0] * holes
    before = [P.copy() for P in parts]
    was_ok = [nesting_faults([P[f] for P in before], parents) == [] for f in range(T)]
    res = keep_nested(parts, parents)
    assert res.ok.all(), res.faults
    for f in range(T):
        assert nesting_faults([P[f] for P in parts], parents) == []
        np.testing.assert_array_equal(parts[0][f], before[0][f])  # the contour never moves
        if was_ok[f]:
            assert not res.adjusted[f]
            for P, B in zip(parts, before):
                np.testing.assert_array_equal(P[f], B[f])
        for P, B in zip(parts[1:], before[1:]):
            d, d0 = P[f] - P[f][0], B[f] - B[f][0]
            s = np.linalg.norm(d) / np.linalg.norm(d0)
            assert 0 < s <= 1 + 1e-12
            np.testing.assert_allclose(d, s * d0, rtol=0, atol=1e-9 * R)
