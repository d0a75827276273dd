"""Turning numbers and regularity of standard polygons."""

import numpy as np
import pytest

from morphcore import NotRegularError, turning_number
from morphcore.polygon import edge_angles, external_angles, remove_common_duplicates

from .common import CUSP, DOUBLE_LOOP, FIGURE_EIGHT, SQUARE_CCW, SQUARE_CW


@pytest.mark.parametrize(
    "polygon, expected",
    [
        (SQUARE_CCW, 1),
        (SQUARE_CW, -1),
        (FIGURE_EIGHT, 0),
        (DOUBLE_LOOP, 2),
        (DOUBLE_LOOP[::-1], -2),
        (np.array([[0, 0], [1, 0], [0, 1]]), 1),
    ],
    ids=["ccw-square", "cw-square", "figure-eight", "double-loop", "double-loop-reversed", "triangle"],
)
def test_turning_number(polygon, expected):
    assert turning_number(polygon) == expected


def test_cusp_is_rejected_naming_the_vertex():
    with pytest.raises(NotRegularError, match=r"cusp at vertex 1 \(2, 0\)"):
        turning_number(CUSP)


@pytest.mark.parametrize(
    "polygon, match",
    [
        (np.array([[0, 0], [1, 0], [1, 0], [0, 1]]), "zero-length edge from vertex 1"),
        (np.zeros((4, 2)), "single point"),
        (np.array([[0, 0], [1, 0]]), "at least 3 vertices"),
        (np.array([[0, 0], [1, np.nan], [0, 1]]), "NaN or infinite coordinate at vertex 1"),
    ],
    ids=["repeated-vertex", "single-point", "two-vertices", "nan"],
)
def test_bad_polygons(polygon, match):
    with pytest.raises(Exception, match=match):
        turning_number(polygon)


def test_edge_angles_are_continuous():
    phi = edge_angles(DOUBLE_LOOP)
    # phi advances by the external angles: the total is 2 pi tau minus the last turn.
    total = phi[-1] - phi[0] + external_angles(DOUBLE_LOOP)[0]
    assert total == pytest.approx(4 * np.pi, abs=1e-12)


def test_common_duplicates_are_removed_one_sided_are_refused():
    P = np.array([[0, 0], [1, 0], [1, 0], [1, 1], [0, 1]], float)
    Q = 2 * P
    A, B = remove_common_duplicates(P, Q)
    assert len(A) == len(B) == 4
    R = np.array([[0, 0], [1, 0], [1, 0.5], [1, 1], [0, 1]], float)
    with pytest.raises(NotRegularError, match="source has a zero-length edge from vertex 1"):
        remove_common_duplicates(P, R)


def test_winding_numbers_in_blocks_are_those_of_one_block(monkeypatch):
    """Points go in blocks of WINDING_CHUNK_VALUES point x vertex pairs (a 54 KB logo asked 94
    subpaths at once for 333 MB): blocks of 3 points and of all of them give the same integers,
    the exact ones for a circle wound twice (2 inside, 0 outside)."""
    from morphcore import polygon

    t = np.linspace(0, 4 * np.pi, 3000, endpoint=False)
    P = np.c_[np.cos(t), np.sin(t)] * (1 + 0.2 * np.cos(7 * t))[:, None]
    rng = np.random.default_rng(5)
    q = rng.uniform(-1.5, 1.5, (500, 2))
    monkeypatch.setattr(polygon, "WINDING_CHUNK_VALUES", 3 * len(P))
    blocks = polygon.winding_numbers(P, q)
    monkeypatch.setattr(polygon, "WINDING_CHUNK_VALUES", len(P) * len(q))
    whole = polygon.winding_numbers(P, q)
    assert np.array_equal(blocks, whole) and blocks.dtype == np.int64
    r = np.hypot(*q.T)
    assert set(blocks[r < 0.75]) == {2} and set(blocks[r > 1.25]) == {0}
    assert polygon.winding_numbers(P, q[:0]).shape == (0,)
