import numpy as np
import pytest

from morphcore.intersections import crossing_pairs, self_intersections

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
