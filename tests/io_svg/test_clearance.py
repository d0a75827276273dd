"""Clearance bounds (io_svg.clearance.block_clearance) against brute force, and safe_decimals
with them against the grid alone (io_svg.write._least_gaps of every frame): the same decimals
for every frame."""

from __future__ import annotations

import math
from unittest import mock

import numpy as np
from hypothesis import given, settings, strategies as st

from io_svg import clearance, write
from io_svg.clearance import block_clearance


def brute_clearance(polys: list[np.ndarray]) -> float:
    """Least distance from a vertex to an edge not ending at it (all polygons of one frame)."""
    V = np.concatenate(polys)
    offs = np.cumsum([0] + [len(P) for P in polys])
    nxt = np.concatenate([np.roll(np.arange(a, b), -1) for a, b in zip(offs[:-1], offs[1:])])
    A, B = V, V[nxt]
    d = B - A
    dd = np.einsum("ij,ij->i", d, d)
    p = V[:, None, :] - A[None, :, :]  # (vertex, edge, 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.clip(np.where(dd > 0, np.einsum("vej,ej->ve", p, d) / dd, 0.0), 0.0, 1.0)
    gap = np.hypot(*np.moveaxis(p - t[..., None] * d, -1, 0))
    idx = np.arange(len(V))
    gap[idx, idx] = np.inf  # the edge starting at the vertex
    gap[nxt, idx] = np.inf  # the edge ending at it
    return float(gap.min())


def reference_decimals(arrays, decimals):
    """safe_decimals as it was before the bounds: the grid for every frame."""
    T = arrays[0].shape[0]
    dec = np.full(T, decimals, dtype=np.int64)
    todo = np.arange(T)
    for extra in range(write.MAX_EXTRA_DECIMALS + 1):
        reach = math.sqrt(2) * 10.0 ** -(decimals + extra)
        todo = todo[write._least_gaps(arrays, todo, reach) < reach * reach]  # some pair within reach
        if not todo.size or extra == write.MAX_EXTRA_DECIMALS:
            break
        dec[todo] += 1
    return dec


def curve(rng, n, T, corners):
    """T frames of a closed curve of n vertices: a wobbly circle, with some vertices pulled
    out into corners and some split into very short edges, moving between frames."""
    if rng.random() < 0.5:  # evenly spread, as sampled curves are
        s = (np.arange(n) + 0.3 * rng.random(n)) * (2 * np.pi / n)
    else:
        s = np.sort(rng.random(n)) * 2 * np.pi
    spike = rng.uniform(0.05, 1.0)
    frames = []
    for f in range(T):
        r = 1 + 0.3 * np.sin(3 * s + f * 0.1 + rng.random()) + 0.1 * np.cos(7 * s)
        P = np.stack([r * np.cos(s), r * np.sin(s)], axis=1)
        if corners:
            k = rng.integers(0, n, corners)
            P[k] *= 1.0 + spike * rng.random((corners, 1))
        if rng.random() < 0.3:  # a vertex nearly on its neighbour
            j = int(rng.integers(0, n - 1))
            P[j + 1] = P[j] + rng.normal(size=2) * 10.0 ** -rng.uniform(2, 6)
        frames.append(P)
    return np.stack(frames) * rng.uniform(1, 300) + rng.uniform(-50, 50, 2)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10 ** 6), n=st.integers(3, 300), m=st.integers(3, 40),
       corners=st.integers(0, 12), decimals=st.integers(0, 4))
def test_property_bounds_hold_and_decimals_are_the_grids(seed, n, m, corners, decimals):
    rng = np.random.default_rng(seed)
    T = 4
    arrays = [curve(rng, n, T, corners)]
    if rng.random() < 0.5:  # a second subpath, sometimes near the first
        arrays.append(curve(rng, m, T, 0) * rng.uniform(0.05, 1.2))
    safe, unsafe, _, _ = block_clearance(arrays)
    for f in range(T):
        exact = brute_clearance([F[f] for F in arrays])
        assert safe[f] <= exact
        assert math.sqrt(unsafe[f]) >= exact * (1 - 1e-12)  # the distance of one actual pair
    assert write.safe_decimals(arrays, decimals).tolist() == reference_decimals(arrays, decimals).tolist()


def test_smooth_frames_are_decided_by_the_bounds():
    """A smooth closed curve of 2,000 vertices: every frame is cleared without the grid, and one
    with a vertex 1e-4 from its neighbour is refused without it too."""
    s = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    F = np.stack([np.stack([8 * np.cos(s) * (1 + 0.2 * np.sin(5 * s + t)), 8 * np.sin(s)], axis=1)
                  for t in np.linspace(0, 1, 6)])
    F[5, 1] = F[5, 0] + [1e-4, 0.0]
    safe, unsafe, _, _ = block_clearance([F])
    reach = math.sqrt(2) * 1e-3
    assert (safe[:5] >= reach).all()
    assert unsafe[5] < reach * reach
    assert write.safe_decimals([F], 3).tolist() == [3, 3, 3, 3, 3, 5]


def brute_least_gaps(polys: list[np.ndarray]) -> float:
    """The least squared vertex-edge gap of one frame, every pair computed as the grid computes it."""
    V = np.concatenate(polys)
    offs = np.cumsum([0] + [len(P) for P in polys])
    nxt = np.concatenate([np.roll(np.arange(a, b), -1) for a, b in zip(offs[:-1], offs[1:])])
    pv, pe = (g.ravel() for g in np.meshgrid(np.arange(len(V)), np.arange(len(V)), indexing="ij"))
    keep = (pv != pe) & (pv != nxt[pe])
    pv, pe = pv[keep], pe[keep]
    a, d, p = V[pe], V[nxt[pe]] - V[pe], V[pv]
    dd = np.einsum("ij,ij->i", d, d)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.clip(np.where(dd > 0, np.einsum("ij,ij->i", p - a, d) / dd, 0.0), 0.0, 1.0)
    gap = p - a - t[:, None] * d
    return float(np.einsum("ij,ij->i", gap, gap).min())


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10 ** 6), n=st.integers(3, 120), corners=st.integers(0, 8),
       scale=st.sampled_from([1e-3, 1e-2, 0.1]))
def test_property_least_gaps_are_the_exact_least_gaps_within_reach(seed, n, corners, scale):
    """Every pair nearer than reach is found, with the very value brute force gives; with the
    blocks the bounds leave open only, too."""
    rng = np.random.default_rng(seed)
    T = 5
    arrays = [curve(rng, n, T, corners)]
    if rng.random() < 0.5:
        arrays.append(curve(rng, int(rng.integers(3, 30)), T, 0) * rng.uniform(0.05, 1.2))
    extent = float(np.ptp(np.concatenate([F.reshape(-1, 2) for F in arrays]), axis=0).max())
    reach = scale * extent
    frames = np.arange(T)
    got = write._least_gaps(arrays, frames, reach)
    _, _, block_safe, sizes = block_clearance(arrays)
    keep = np.repeat(block_safe < reach, sizes, axis=1)
    got_open = write._least_gaps(arrays, frames, reach, keep)
    for f in range(T):
        exact = brute_least_gaps([F[f] for F in arrays])
        if exact < reach * reach:
            assert got[f] == exact
            assert got_open[f] == exact
        else:
            assert got[f] >= reach * reach
            assert got_open[f] >= reach * reach


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10 ** 6), n=st.integers(3, 200), corners=st.integers(0, 8))
def test_property_bounds_of_frames_a_few_at_a_time_are_those_of_all_at_once(seed, n, corners):
    """block_clearance works on a few frames at a time (their temporaries stay in cache):
    the same numbers, bit for bit, as on every frame at once."""
    rng = np.random.default_rng(seed)
    arrays = [curve(rng, n, 7, corners)]
    if rng.random() < 0.5:
        arrays.append(curve(rng, 9, 7, 0) * 0.3)
    whole = clearance.block_clearance(arrays)
    with mock.patch.object(clearance, "_CHUNK_VALUES", 2 * sum(F.shape[1] for F in arrays)):  # 2 frames
        parts = clearance.block_clearance(arrays)
    for a, b in zip(whole, parts):
        np.testing.assert_array_equal(a, b)
