import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from morphcore.intersections import ORIENTATION_TOL, crossing_pairs, edge_crossings, self_intersections, simple_frames

from ..profiles import examples
from .figures import SQUARE, figure_eight, limacon

BOWTIE = SQUARE[[0, 2, 1, 3]]


@pytest.mark.parametrize(
    "P, expected",
    [
        (SQUARE, 0),
        (BOWTIE, 1),
        (np.array([[0, 0], [1, 0], [0.5, 1]], float), 0),  # a triangle: every pair adjacent
        (limacon(1.5), 0),
        (figure_eight(81), 1),  # odd n: the crossing is not at a vertex
        (np.array([[0, 0], [2, 0], [2, 1], [1, 0], [0, 1]], float), 2),  # vertex 3 touches edge 0
        (np.array([[0, 0], [3, 0], [3, 1], [2, 0], [1, 0], [0, 1]], float), 3),  # collinear overlap
    ],
)
def test_counts(P, expected):
    assert self_intersections(P).tolist() == [expected]


def test_batch_matches_single_frames():
    rng = np.random.default_rng(1)
    frames = rng.normal(size=(5, 30, 2))
    assert self_intersections(frames).tolist() == [len(crossing_pairs(F)) for F in frames]


def test_brute_force_agreement():
    rng = np.random.default_rng(2)
    P = rng.normal(size=(40, 2))
    n = len(P)

    def meets(i, j):
        a, b, c, d = P[i], P[(i + 1) % n], P[j], P[(j + 1) % n]
        cr = lambda o, p, q: (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
        return cr(a, b, c) * cr(a, b, d) < 0 and cr(c, d, a) * cr(c, d, b) < 0

    pairs = {(i, j) for i in range(n) for j in range(i + 2, n) if not (i == 0 and j == n - 1) and meets(i, j)}
    assert {tuple(p) for p in crossing_pairs(P).tolist()} == pairs


def test_non_finite_frame_is_flagged():
    F = np.stack([SQUARE, np.full((4, 2), np.nan)])
    assert self_intersections(F).tolist() == [0, -1]


# --- the R-tree detection against the plain all-pairs test --------------------------------

def _brute_pairs(P, Q=None):
    """Every pair tested: the O(n^2) definition (same predicate and tolerance)."""
    A = np.asarray(P, float)
    C = A if Q is None else np.asarray(Q, float)
    n, m = len(A), len(C)
    pts = np.concatenate([A, C])
    size = max(float(np.ptp(pts[:, 0])), float(np.ptp(pts[:, 1])), 1e-300)
    tol = ORIENTATION_TOL * size * size

    def sgn(o, p, q):
        v = (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
        return 0 if abs(v) <= tol else (1 if v > 0 else -1)

    def meets(a, b, c, d):
        boxes = (min(a[0], b[0]) <= max(c[0], d[0]) and min(c[0], d[0]) <= max(a[0], b[0])
                 and min(a[1], b[1]) <= max(c[1], d[1]) and min(c[1], d[1]) <= max(a[1], b[1]))
        return boxes and sgn(a, b, c) * sgn(a, b, d) <= 0 and sgn(c, d, a) * sgn(c, d, b) <= 0

    out = []
    for i in range(n):
        for j in range(m):
            if Q is None and (j < i + 2 or (i == 0 and j == n - 1)):
                continue
            if meets(A[i], A[(i + 1) % n], C[j], C[(j + 1) % m]):
                out.append((i, j))
    return sorted(out)


# Integer grids make touching vertices, collinear overlaps and repeated points common.
_grid_polygon = st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=3, max_size=24)
_float_polygon = st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=3, max_size=40)


@examples(150)
@given(st.one_of(_grid_polygon, _float_polygon))
def test_property_rtree_matches_all_pairs(points):
    P = np.array(points, float)
    assert [tuple(p) for p in crossing_pairs(P).tolist()] == _brute_pairs(P)


@examples(60)
@given(st.lists(_grid_polygon, min_size=1, max_size=4))
def test_property_batched_counts_match_single_frames(polys):
    n = min(len(p) for p in polys)
    frames = np.array([p[:n] for p in polys], float)
    assert self_intersections(frames).tolist() == [len(_brute_pairs(F)) for F in frames]


@examples(80)
@given(_grid_polygon, _grid_polygon)
def test_property_two_polygons_match_all_pairs(p, q):
    assert [tuple(x) for x in edge_crossings(np.array(p, float), np.array(q, float)).tolist()] == \
        _brute_pairs(p, q)


def test_random_polygons_large():
    """Random star-shaped and random-walk polygons of a few hundred vertices."""
    rng = np.random.default_rng(7)
    for n in (200, 500):
        s = np.sort(rng.uniform(0, 2 * np.pi, n))
        r = 1 + 0.5 * rng.uniform(size=n)
        star = np.c_[r * np.cos(s), r * np.sin(s)]
        walk = np.cumsum(rng.normal(size=(n, 2)), axis=0)
        for P in (star, walk):
            assert [tuple(p) for p in crossing_pairs(P).tolist()] == _brute_pairs(P)


@examples(60)
@given(_grid_polygon)
def test_property_rtree_path_matches_all_pairs(points):
    """Frames too dense for the sweep go to the R-tree: force it for every frame."""
    import morphcore.intersections as mi

    P = np.array(points, float)
    saved = mi.SWEEP_PAIRS_PER_EDGE
    mi.SWEEP_PAIRS_PER_EDGE = -1
    try:
        got = [tuple(p) for p in crossing_pairs(P).tolist()]
    finally:
        mi.SWEEP_PAIRS_PER_EDGE = saved
    assert got == _brute_pairs(P)


def test_long_stacked_edges_use_the_rtree():
    """A zigzag of long horizontal edges: every x-interval overlaps every other."""
    import morphcore.intersections as mi

    n = 4 * mi.SWEEP_PAIRS_PER_EDGE
    ys = np.arange(n // 2)
    P = np.concatenate([np.c_[np.where(ys % 2, 0.0, 100.0), ys], np.c_[np.where(ys % 2, 100.0, 0.0)[::-1] + 0.5,
                                                                      ys[::-1] + 0.5]])
    _, _, per_frame = mi._sweep_pairs(P[None])
    assert per_frame[0] > mi.SWEEP_PAIRS_PER_EDGE * len(P)
    assert [tuple(p) for p in crossing_pairs(P).tolist()] == _brute_pairs(P)


_milli_polygon = st.lists(st.tuples(st.integers(-10_000, 10_000), st.integers(-10_000, 10_000)), min_size=3,
                         max_size=40)


@examples(150)
@given(st.one_of(_grid_polygon, _milli_polygon))
def test_property_simple_frames_have_no_meeting_pairs(points):
    """GEOS's simplicity test (the crossing-free mode's quick check) never calls a polygon
    simple when two of its non-adjacent edges meet; the mode counts every other one.
    Coordinates on grids (integers, or thousandths in [-10, 10]): no orientation falls
    within ORIENTATION_TOL of zero without being zero, where GEOS (exact) and the count
    (with the tolerance) may differ."""
    P = np.array(points, dtype=float) / (1 if max(map(max, points)) <= 6 else 1000)
    if simple_frames(P)[0]:
        assert self_intersections(P)[0] == 0
    from morphcore.crossing_free import new_crossings

    assert bool(new_crossings(P[None], 0)[0]) == bool(self_intersections(P)[0] != 0)
