"""Refinement bounds only the edges it splits (issue 16): the same polygons as bounding
every edge again in every round, on real icons (lines, cubics, arcs, corners; with and
without a Hausdorff tolerance)."""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import pytest

import io_svg.sample as sample
from io_svg.read import read_shape
from io_svg.sample import sample_pair

DATA = Path(__file__).resolve().parents[1] / "data"
#: Pairs of real one-contour icons drawn with a fixed seed (and two with arcs).
PAIRS = 16


def _from_scratch(tracks, u):
    """The plain loop: every round, every edge of every polygon is bounded anew."""
    u = np.asarray(u, dtype=np.float64)
    for _ in range(sample.REFINE_ROUNDS):
        bad = np.zeros(len(u), dtype=bool)
        for tr in tracks:
            bad |= sample._Polygon(tr, u).bad()
        bad &= np.diff(np.append(u, 1.0)) > sample.MIN_PIECE
        if not bad.any():
            return u
        nxt = np.append(u[1:], 1.0)
        u = np.sort(np.concatenate([u, (u[bad] + nxt[bad]) / 2]))
    raise AssertionError("did not converge")


def _icons():
    files = sorted((DATA / "icons").rglob("*.svg")) + sorted((DATA / "corpus").rglob("*.svg"))
    one = []
    for f in files:
        try:
            if len(read_shape(str(f)).subpaths) == 1:
                one.append(f)
        except Exception:  # noqa: BLE001 - unreadable or open: not a candidate
            continue
    rng = random.Random(16)
    pairs = [tuple(rng.sample(one, 2)) for _ in range(PAIRS)]
    arcs = [f for f in one if "bootstrap" in str(f)][:2]  # bootstrap icons are drawn with arcs
    return pairs + ([tuple(arcs)] if len(arcs) == 2 else [])


@pytest.mark.parametrize("tolerance", [None, 1e-3])
def test_incremental_refinement_gives_the_same_polygons(monkeypatch, tolerance):
    checked = 0
    for a, b in _icons():
        c0, c1 = (read_shape(str(f)).subpaths[0] for f in (a, b))
        kw = {} if tolerance is None else {"tolerance": tolerance}
        try:
            fast = sample_pair(c0, c1, **kw)
        except Exception:  # noqa: BLE001 - a pair the sampler refuses is refused alike below
            fast = None
        with monkeypatch.context() as m:
            m.setattr(sample, "refine", _from_scratch)
            try:
                plain = sample_pair(c0, c1, **kw)
            except Exception:  # noqa: BLE001
                plain = None
        assert (fast is None) == (plain is None), (a.name, b.name)
        if fast is not None:
            for x, y in ((fast.P0, plain.P0), (fast.P1, plain.P1), (fast.s, plain.s)):
                assert np.array_equal(x, y), (a.name, b.name)
            checked += 1
    assert checked >= PAIRS - 2
