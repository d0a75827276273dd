"""Steps whose pairs can be quadratic (the edges of a hole shrunk to a point all overlap) go in
runs of a bounded size: intersections.box_pair_runs (the nesting check of all frames,
SWEEP_RUN_PAIRS) and the digits of long numbers (io_svg.numbers, blocks of rows). Any run
size gives the same pairs, the same marked frames and the same text."""

from __future__ import annotations

import numpy as np
import pytest

from io_svg import numbers
from morphcore import intersections, nesting


def _boxes(rng, T=4, n=300):
    """Boxes of T frames: a spread of small ones and a cluster of tiny ones all overlapping."""
    lo = rng.uniform(0, 10, (T, n, 2))
    lo[:, : n // 3] = 5 + rng.uniform(0, 1e-3, (T, n // 3, 2))
    return lo, lo + rng.uniform(0, 0.5, (T, n, 2)) * np.r_[np.full(n // 3, 1e-2), np.ones(n - n // 3)][None, :, None]


@pytest.mark.parametrize("pairs", [1, 7, 1000, 1 << 30])
def test_box_pair_runs_are_box_pairs_per_frame_laid_end_to_end(pairs):
    lo, hi = _boxes(np.random.default_rng(1))
    a, b = intersections.box_pairs_per_frame(lo, hi)
    runs = list(intersections.box_pair_runs(lo, hi, pairs))
    assert len(a) > 5000  # the cluster: quadratic pairs
    assert np.array_equal(np.concatenate([r[0] for r in runs]), a)
    assert np.array_equal(np.concatenate([r[1] for r in runs]), b)
    if pairs < len(a):
        assert len(runs) > 1 and max(len(r[0]) for r in runs) <= pairs + lo.shape[1]


def test_fault_frames_in_runs_mark_the_same_frames(monkeypatch):
    """A contour with holes that shrink to a point and drift over it: frames with faults and without."""
    T = 16
    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    ring = np.c_[np.cos(t), np.sin(t)]
    outer = np.repeat(ring[None] * 10, T, axis=0)
    scale = np.geomspace(2, 1e-5, T)[:, None, None]
    holes = [ring[None, ::-1] * scale + np.array([x, 0]) + np.linspace(0, 9, T)[:, None, None] * [0, 1]
             for x in (-3, 0, 3)]
    holes[1] = holes[1] * 0.999 + 0.001 * holes[0]  # nearly on top of its sibling early on
    frames, parents = [outer, *holes], [-1, 0, 0, 0]
    whole = nesting.fault_frames(frames, parents)
    monkeypatch.setattr(intersections, "SWEEP_RUN_PAIRS", 3)
    assert np.array_equal(nesting.fault_frames(frames, parents), whole)
    assert 0 < whole.sum() < T


@pytest.mark.parametrize("decimals", [9, 12])
def test_long_numbers_in_blocks_of_rows_are_the_same_text(monkeypatch, decimals):
    rng = np.random.default_rng(2)
    ints = rng.integers(-10 ** (decimals + 3), 10 ** (decimals + 3), (40, 25))
    ints[3] = 0
    ints[5, ::2] = 10 ** decimals  # whole numbers: no point
    prefix, suffix = np.zeros(25, np.uint8), np.zeros(25, np.uint8)
    prefix[0], suffix[-1] = ord("M"), ord("z")
    whole = numbers.compact_rows(ints, decimals, prefix, suffix)
    monkeypatch.setattr(numbers, "_BLOCK_VALUES", 60)  # two rows a block
    assert numbers.compact_rows(ints, decimals, prefix, suffix) == whole
    assert whole == [numbers.compact_text(row, decimals, prefix, suffix) for row in ints]
