"""The rounding check's exact gaps (io_svg.write._least_gaps) go in blocks of frames
(GAP_CHUNK_VERTICES open vertices per grid) and runs of candidate pairs (GAP_CHUNK_PAIRS):
a hole shrinking to a point puts all its vertices in one cell, whose pairs are quadratic.
Any block and run sizes give the same gaps within reach and the same decimals."""

from __future__ import annotations

import numpy as np
import pytest

from io_svg import write


def _shrinking_hole(T: int = 12, n: int = 400, m: int = 300):
    """A wobbly contour and a hole that shrinks from a third of it to a ten-thousandth."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    outer = np.c_[np.cos(t), np.sin(t)] * (1 + 0.05 * np.sin(9 * t))[:, None]
    s = np.linspace(0, 2 * np.pi, m, endpoint=False)
    hole = np.c_[np.cos(-s), np.sin(-s)] * (1 + 0.1 * np.cos(5 * s))[:, None]
    scale = np.geomspace(0.3, 1e-4, T)
    shift = np.linspace(0, 0.4, T)
    return [np.repeat(outer[None], T, axis=0), hole[None] * scale[:, None, None] + np.c_[shift, 0 * shift][:, None]]


@pytest.mark.parametrize("vertices, pairs", [(1 << 30, 7), (333, 1 << 30), (50, 100)])
def test_gaps_in_blocks_are_those_of_one_grid(monkeypatch, vertices, pairs):
    arrays = _shrinking_hole()
    T, N = arrays[0].shape[0], sum(F.shape[1] for F in arrays)
    rng = np.random.default_rng(3)
    keep = rng.random((T, N)) < 0.7
    frames = np.arange(T)
    reach = 0.02
    whole = write._least_gaps(arrays, frames, reach, keep)
    whole_decimals = write.safe_decimals(arrays, 2)
    monkeypatch.setattr(write, "GAP_CHUNK_VERTICES", vertices)
    monkeypatch.setattr(write, "GAP_CHUNK_PAIRS", pairs)
    blocks = write._least_gaps(arrays, frames, reach, keep)
    near = (whole < reach * reach) | (blocks < reach * reach)
    assert near.sum() >= T // 2  # the shrunk hole's vertices are within reach of its edges
    assert np.array_equal(whole[near], blocks[near])  # the exact gaps, bit for bit
    if vertices > N * T:  # one grid: runs of pairs change nothing at all
        assert np.array_equal(whole, blocks)
    assert np.array_equal(write.safe_decimals(arrays, 2), whole_decimals)
    assert whole_decimals.max() > 2  # the shrunk frames needed more decimals
