"""The fast paths of the nesting checks and repair (issue 16) answer exactly as the plain ones.

- grid_in_polygon (crossings once per row) is points_in_polygon of the grid;
- the all-pairs edge test (up to BRUTE_PAIRS pairs) finds the sweep's crossings;
- scaled_fit(P, a, ...)(sigma) is part_fits(a + sigma (P - a), ...);
- keep_nested, which tests only the parts a frame's faults name (and those a
  shrunk sibling may now meet), repairs every frame exactly as testing every part.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import morphcore.nesting as nesting
import morphcore.nesting_repair as repair
from morphcore.nesting import grid_in_polygon, nesting_faults, part_fits, points_in_polygon, scaled_fit
from morphcore.nesting_repair import keep_nested

from ..profiles import examples


def _star(rng, n, centre, radius):
    """A random star-shaped polygon (simple) of n vertices around ``centre``."""
    a = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = radius * rng.uniform(0.4, 1.0, n)
    return np.column_stack([centre[0] + r * np.cos(a), centre[1] + r * np.sin(a)])


@examples(60)
@given(st.integers(0, 2**32 - 1), st.integers(3, 200), st.booleans())
def test_grid_in_polygon_is_points_in_polygon(seed, n, on_grid):
    rng = np.random.default_rng(seed)
    P = _star(rng, n, (5, 5), 5)
    xs = np.sort(rng.uniform(-1, 11, 24))
    ys = rng.uniform(-1, 11, 24)
    if on_grid:  # vertices on the rows and points on the edges' x: the ties
        P = np.round(P)
        xs, ys = np.round(xs), np.round(ys)
    grid = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    assert np.array_equal(grid_in_polygon(xs, ys, P).reshape(-1), points_in_polygon(grid, P))


def _scene(seed):
    rng = np.random.default_rng(seed)
    parent = _star(rng, int(rng.integers(3, 120)), (0, 0), 10)
    sibs = [_star(rng, int(rng.integers(3, 60)), rng.uniform(-6, 6, 2), rng.uniform(0.5, 3))
            for _ in range(int(rng.integers(0, 5)))]
    P = _star(rng, int(rng.integers(3, 80)), rng.uniform(-6, 6, 2), rng.uniform(0.5, 6))
    return rng, P, parent, sibs


@examples(80)
@given(st.integers(0, 2**32 - 1))
def test_all_pairs_edge_test_is_the_sweeps(seed):
    _, P, parent, sibs = _scene(seed)
    polys, parents = [parent, P, *sibs], [-1] + [0] * (1 + len(sibs))
    fast = part_fits(P, parent, sibs), nesting_faults(polys, parents)
    with pytest.MonkeyPatch.context() as m:
        m.setattr(nesting, "BRUTE_PAIRS", -1)  # every edge test through box_pairs
        assert (part_fits(P, parent, sibs), nesting_faults(polys, parents)) == fast


@examples(60)
@given(st.integers(0, 2**32 - 1))
def test_scaled_fit_is_part_fits_of_the_scaled_part(seed):
    rng, P, parent, sibs = _scene(seed)
    a = rng.uniform(-5, 5, 2)
    fits = scaled_fit(P, a, parent, sibs)
    for sigma in [1.0, 0.5, 0.9 * 0.5, *rng.uniform(0, 1, 6)]:
        assert fits(sigma) == part_fits(a + sigma * (P - a), parent, sibs), sigma


def _drifting_holes(T=25):
    """An outer square and three holes (one with an island) that drift through the wall
    and through each other."""
    t = np.linspace(0, 1, T)
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    ring = np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 40, endpoint=False)),
                            np.sin(np.linspace(0, 2 * np.pi, 40, endpoint=False))])
    outer = np.stack([10 * sq] * T)
    h1 = np.stack([sq * 2 + (4 + 7 * np.sin(np.pi * x), 1) for x in t])
    h2 = np.stack([ring * 1.5 + (5, 5 + 4 * np.sin(2 * np.pi * x)) for x in t])
    h3 = np.stack([sq * 3 + (1 + 5 * x, 5) for x in t])
    island = np.stack([ring * 0.5 + (5, 5 + 4 * np.sin(2 * np.pi * x)) for x in t])
    return [outer, h1, h2, h3, island], [-1, 0, 0, 0, 2]


def test_keep_nested_tests_only_what_can_fail_and_repairs_alike(monkeypatch):
    frames, parents = _drifting_holes()
    every = [F.copy() for F in frames]
    fast = [F.copy() for F in frames]
    settle = repair._settle_frames
    with monkeypatch.context() as m:  # the reference: every part is tested in every faulty frame
        m.setattr(repair, "_settle_frames", lambda frames, par, order, kids, faulty: settle(
            frames, par, order, kids, [set(range(len(polys))) for polys in frames]))
        ref = keep_nested(every, parents)
    res = keep_nested(fast, parents)
    assert res.adjusted.sum() >= 10  # the scene does need repairs
    assert res.ok.tolist() == ref.ok.tolist() and res.adjusted.tolist() == ref.adjusted.tolist()
    for a, b in zip(fast, every):
        assert np.array_equal(a, b)
    for f in np.flatnonzero(res.ok):
        assert nesting_faults([F[f] for F in fast], parents) == []


def test_frames_settled_together_settle_as_each_alone():
    """keep_nested settles the faulty frames together (their bisections in step,
    scaled_fits); each frame alone (_settle_frames of that frame) moves to the same bytes."""
    frames, parents = _drifting_holes()
    together = [F.copy() for F in frames]
    res = keep_nested(together, parents)
    order, kids = repair._order(np.asarray(parents))
    T = len(frames[0])
    alone = [F.copy() for F in frames]
    for f in range(T):
        polys = [F[f] for F in alone]
        faults = nesting_faults(polys, parents)
        if faults:
            moved = repair._settle_frames([polys], parents, order, kids, [{int(x) for y in faults for x in y[:2]}])[0]
            assert moved == bool(res.adjusted[f])
            for F, P in zip(alone, polys):
                F[f] = P
    assert res.adjusted.sum() >= 10
    for a, b in zip(together, alone):
        assert np.array_equal(a, b)


@examples(40)
@given(st.integers(0, 2**32 - 1))
def test_scaled_fits_is_scaled_fit_frame_by_frame(seed):
    rng = np.random.default_rng(seed)
    G = 6
    parent = np.stack([_star(rng, 40, (5, 5), 5) for _ in range(G)])
    P = np.stack([_star(rng, 12, rng.uniform(2, 8, 2), rng.uniform(0.5, 3)) for _ in range(G)])
    sibs = [np.stack([_star(rng, 9, rng.uniform(2, 8, 2), rng.uniform(0.3, 1.5)) for _ in range(G)]) for _ in range(2)]
    a = rng.uniform(3, 7, (G, 2))
    fits = nesting.scaled_fits(P, a, parent, sibs)
    one = [scaled_fit(P[g], a[g], parent[g], [S[g] for S in sibs]) for g in range(G)]
    for sigma in (rng.uniform(0, 1, G), np.ones(G), np.full(G, 0.05)):
        assert fits(sigma).tolist() == [one[g](float(sigma[g])) for g in range(G)]
