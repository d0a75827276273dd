"""The batched refinement (io_svg.refine: only split edges bounded again, every pair of a
drawing in one set of arrays) gives, bit for bit, the polygons of the plain loop that
bounds every edge of every polygon anew in every round, one polygon at a time with the
curves' own methods; and many pairs sampled at once (sample_pairs) give the same as one
at a time. On real icons (lines, cubics, arcs, corners; with and without a Hausdorff
tolerance; arclength and nodes correspondences)."""

from __future__ import annotations

import math
import random
from pathlib import Path

import numpy as np
import pytest

import io_svg.sample as sample
from io_svg.chord_bounds import chord_deviation, hausdorff_bound
from io_svg.read import read_shape
from io_svg.refine import CurveSet
from io_svg.sample import sample_pair, sample_pairs
from io_svg.seeding import seeded_parameters
from morphcore.errors import RegmorphError
from morphcore.tolerances import CORNER_SHARE, CORNER_TOL, MAX_CHORD_ANGLE, MIN_PIECE, REFINE_ROUNDS

DATA = Path(__file__).resolve().parents[1] / "data"
#: Pairs of real one-contour icons drawn with a fixed seed (and two with arcs).
PAIRS = 16


def _faults(tr, u: np.ndarray) -> np.ndarray:
    """Edges of one track's polygon at ``u`` that miss a guarantee, from scratch: the
    chord bounds of every edge and the corner rule (io_svg.refine's docstring)."""
    c = tr.curve
    start, end = c.tangents()
    g = c.global_params(tr.s(u))
    z = c.at(g)
    n = len(g)
    nxt = (np.arange(n) + 1) % n
    gb = np.where(nxt == 0, g[0] + c.m, g[nxt])
    chord = z[nxt] - z
    D = chord_deviation(c.segments, c.hodograph, g, gb, chord)
    bad = D > MAX_CHORD_ANGLE
    if math.isfinite(tr.eps):
        bad |= hausdorff_bound(c.segments, g, gb, z, chord, D) > tr.eps
    gm = np.mod(g, c.m)
    joint = np.flatnonzero(gm == np.rint(gm))
    j = np.rint(gm[joint]).astype(np.int64) % c.m
    theta = c.turning.turns[j]
    corner = np.abs(theta) > CORNER_TOL
    v, j, theta = joint[corner], j[corner], theta[corner]
    with np.errstate(invalid="ignore", divide="ignore"):
        d_in = np.angle(end[j - 1] / chord[v - 1])
        d_out = np.angle(chord[v] / start[j])
    turn = theta + d_in + d_out
    keep = CORNER_SHARE * np.minimum(np.abs(theta), np.pi - np.abs(theta))
    lost = ~(np.sign(turn) == np.sign(theta)) | ~(np.abs(turn) >= keep) | ~(np.abs(turn) <= np.pi - keep)
    lost |= ~np.isfinite(D[v]) | ~np.isfinite(D[v - 1])
    side_in = np.abs(d_in) >= 0.5 * (np.abs(d_in) + np.abs(d_out))
    side_out = np.abs(d_out) >= 0.5 * (np.abs(d_in) + np.abs(d_out))
    bad[v[lost & (side_out | ~side_in)]] = True
    bad[v[lost & side_in] - 1] = True
    return bad


def _from_scratch(tracks, u):
    """The plain loop: every round, every edge of every polygon is bounded anew; from the
    same start, the initial parameters with the predicted vertices (io_svg.seeding)."""
    u = seeded_parameters([(tracks, np.asarray(u, dtype=np.float64))], CurveSet([tr.curve for tr in tracks]))[0]
    for _ in range(REFINE_ROUNDS):
        bad = np.zeros(len(u), dtype=bool)
        for tr in tracks:
            bad |= _faults(tr, u)
        bad &= np.diff(np.append(u, 1.0)) > MIN_PIECE
        if not bad.any():
            return u
        nxt = np.append(u[1:], 1.0)
        u = np.sort(np.concatenate([u, (u[bad] + nxt[bad]) / 2]))
    raise AssertionError("did not converge")


def _one_contour():
    files = sorted((DATA / "icons").rglob("*.svg")) + sorted((DATA / "corpus").rglob("*.svg"))
    one = []
    for f in files:
        try:
            if len(read_shape(str(f)).subpaths) == 1:
                one.append(f)
        except Exception:  # noqa: BLE001 - unreadable or open: not a candidate
            continue
    return one


def _icons():
    one = _one_contour()
    rng = random.Random(16)
    pairs = [tuple(rng.sample(one, 2)) for _ in range(PAIRS)]
    arcs = [f for f in one if "bootstrap" in str(f)][:2]  # bootstrap icons are drawn with arcs
    return pairs + ([tuple(arcs)] if len(arcs) == 2 else [])


def _same(x, y) -> bool:
    return x is None and y is None or (x is not None and y is not None and all(
        np.array_equal(a, b) for a, b in ((x.P0, y.P0), (x.P1, y.P1), (x.s, y.s))))


@pytest.mark.parametrize("tolerance", [None, 1e-3])
def test_batched_refinement_gives_the_polygons_of_the_plain_loop(monkeypatch, tolerance):
    checked = 0
    for a, b in _icons():
        c0, c1 = (read_shape(str(f)).subpaths[0] for f in (a, b))
        kw = {} if tolerance is None else {"tolerance": tolerance}
        try:
            fast = sample_pair(c0, c1, **kw)
        except RegmorphError:  # a pair the sampler refuses is refused alike below
            fast = None
        with monkeypatch.context() as m:
            m.setattr(sample, "refine", _from_scratch)
            try:
                plain = sample_pair(c0, c1, **kw)
            except (RegmorphError, AssertionError):
                plain = None
        assert (fast is None) == (plain is None), (a.name, b.name)
        if fast is not None:
            assert _same(fast, plain), (a.name, b.name)
            checked += 1
    assert checked >= PAIRS - 2


def test_many_pairs_at_once_are_sampled_as_one_at_a_time():
    """Pairs of all kinds in one batch (adaptive, fixed count, nodes, a part sampled with
    itself, a pair that is refused) give what sample_pair gives (or raises) for each."""
    one = _one_contour()
    rng = random.Random(13)
    jobs = []
    for k in range(12):
        a, b = (read_shape(str(f)).subpaths[0] for f in rng.sample(one, 2))
        kw = [{}, {"samples": 40}, {"correspondence": "nodes"}, {"tolerance": 1e-2}][k % 4]
        jobs.append(dict(path0=a, path1=b, **kw))
        if k % 3 == 0:
            jobs.append(dict(path0=a, path1=a, align="none"))
    batch = sample_pairs(jobs)
    refused = 0
    for job, got in zip(jobs, batch):
        try:
            alone = sample_pair(**job)
        except RegmorphError as exc:
            assert isinstance(got, RegmorphError) and str(got) == str(exc)
            refused += 1
            continue
        assert _same(got, alone)
        assert (got.shift, got.reversed, got.k, got.notes) == (alone.shift, alone.reversed, alone.k, alone.notes)
    assert refused >= 1  # nodes between curves with different numbers of segments
    assert refused < len(jobs) // 2
