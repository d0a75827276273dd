"""The crossing-free search's fast paths answer exactly as the plain ones (docs/crossings.md, Cost).

- the automatic diagonals' insideness (orientation signs that floating point
  certifies, GEOS only for the rest) is GEOS's STRtree query with its exact
  ``intersects`` predicate, on integer grids full of touching and collinear
  chords as on random floats;
- :class:`DiagonalSearch` at a start shift chooses what :func:`auto_diagonals`
  chooses for the rolled target, and :func:`candidate_diagonals` lists the same;
- :func:`fault_frames` marks every frame :func:`nesting_faults` finds a fault in.
"""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given
from hypothesis import strategies as st

from morphcore.auto_diagonals import (RELAXED, DiagonalSearch, _Polygon, _winding, auto_diagonals,
                                      candidate_diagonals)
from morphcore.nesting import fault_frames, frame_faults, nesting_faults, nesting_ok_frames

from ..profiles import examples


def _geos_inside(P, i, j):
    """The definition: chord P_i P_j meets (GEOS's intersects) no edge but the four at
    its ends, and its midpoint has a non-zero winding number."""
    n = len(P)
    edges = shapely.linestrings(np.stack([P, np.roll(P, -1, axis=0)], axis=1))
    chords = shapely.linestrings(np.stack([P[i], P[j]], axis=1))
    c, e = shapely.STRtree(edges).query(chords, predicate="intersects")
    ends = (e == i[c]) | (e == (i[c] - 1) % n) | (e == j[c]) | (e == (j[c] - 1) % n)
    ok = np.ones(len(i), dtype=bool)
    ok[c[~ends]] = False
    ok[ok] = _winding(P, 0.5 * (P[i[ok]] + P[j[ok]])) != 0
    return ok


_grid = st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)), min_size=4, max_size=30)
_floats = st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=4, max_size=40)


@examples(150)
@given(st.one_of(_grid, _floats), st.integers(0, 2**32 - 1))
def test_property_insideness_is_geos(points, seed):
    P = np.array(points, float)
    n = len(P)
    rng = np.random.default_rng(seed)
    i, j = rng.integers(0, n, 60), rng.integers(0, n, 60)
    keep = ((j - i) % n > 1) & ((i - j) % n > 1)
    i, j = i[keep], j[keep]
    assert _Polygon(P).inside(i, j).tolist() == _geos_inside(P, i, j).tolist()


def _blob(rng, n, necks):
    """A closed curve with ``necks`` narrow waists (thin parts for the diagonals to span)."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + 0.75 * np.cos(necks * t) + 0.05 * rng.standard_normal(n)
    return np.c_[r * np.cos(t), r * np.sin(t)]


@examples(12)
@given(st.integers(0, 2**32 - 1), st.integers(2, 4), st.integers(1, 40))
def test_search_at_a_shift_is_auto_diagonals_of_the_rolled_target(seed, necks, shift):
    rng = np.random.default_rng(seed)
    P0, P1 = _blob(rng, 140, necks), 1.3 * _blob(rng, 140, necks)
    search = DiagonalSearch(P0, P1)
    for tier in ({}, dict(zip(("max_thinness", "fat_face"), RELAXED))):
        for d in (0, shift):
            rolled = np.roll(P1, -d, axis=0)
            assert search.choose(d, **tier) == auto_diagonals(P0, rolled, **tier)
    assert list(search.candidates(shift)) == candidate_diagonals(P0, np.roll(P1, -shift, axis=0))


def _ring(centre, radius, n, phase=0.0):
    t = phase + np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.c_[centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)]


@examples(40)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_property_fault_frames_mark_every_faulty_frame(seed, grid):
    """Holes and islands drifting across their contour and each other; on a grid the
    parts touch at vertices and along edges."""
    rng = np.random.default_rng(seed)
    T = 12
    outer = np.stack([_ring((5, 5), 5, 24)] * T)
    paths = [np.linspace(rng.uniform(2, 8, 2), rng.uniform(1.5, 8.5, 2), T) for _ in range(3)]
    sizes = [(rng.uniform(0.3, 0.9), int(rng.integers(4, 12)), rng.uniform(0, 1)) for _ in paths]
    holes = [np.stack([_ring(c, r, n, phase) for c in p]) for p, (r, n, phase) in zip(paths, sizes)]
    drift = np.linspace(0, rng.uniform(-0.6, 0.6), T)[:, None]
    island = np.stack([_ring(c, 0.3 * sizes[0][0], 6) for c in paths[0] + drift])  # rides hole 1, drifts out
    frames = [outer, *holes, island]
    if grid:
        frames = [np.round(2 * F) / 2 for F in frames]
    parents = [-1, 0, 0, 0, 1]
    marked = fault_frames(frames, parents)
    faults = [nesting_faults([F[f] for F in frames], parents) for f in range(T)]
    faulty = np.array([bool(x) for x in faults])
    assert not (faulty & ~marked).any()
    # frame_faults (keep_nested's and nesting_ok_frames' step) is nesting_faults of each faulty frame.
    assert frame_faults(frames, parents) == {f: x for f, x in enumerate(faults) if x}
    assert nesting_ok_frames(frames, parents).tolist() == (~faulty).tolist()
    if not grid:  # nothing nearly touches: exactly the faulty frames
        assert marked.tolist() == faulty.tolist()
