"""Clearance bounds (io_svg.clearance.block_clearance per frame, io_svg.vertex_clearance per
vertex) against brute force, on random polygons and on real icon morphs, and safe_decimals with
them (either way round: the vertex bounds alone, or after the block bounds) against the grid
alone (io_svg.write._least_gaps of every frame): the same decimals for every frame."""

from __future__ import annotations

import math
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from io_svg import clearance, write
from io_svg import vertex_clearance as vertex_bounds
from io_svg.clearance import block_clearance
from io_svg.vertex_clearance import vertex_clearance


def brute_clearance(polys: list[np.ndarray]) -> float:
    """Least distance from a vertex to an edge not ending at it (all polygons of one frame)."""
    return float(brute_gaps(polys).min())


def brute_vertex_clearance(polys: list[np.ndarray]) -> np.ndarray:
    """Per vertex k: the least distance over the pairs in which k is the vertex, or starts the
    edge (edge k from vertex k), of a vertex and an edge not ending at it (one frame)."""
    gap = brute_gaps(polys)
    return np.minimum(gap.min(axis=1), gap.min(axis=0))


def brute_gaps(polys: list[np.ndarray]) -> np.ndarray:
    """(vertex, edge) distances of one frame, inf where the edge ends at the vertex."""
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
    return gap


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
       corners=st.integers(0, 12), decimals=st.integers(0, 4), scale=st.sampled_from([1e-3, 0.01, 0.1]),
       by_blocks=st.booleans())
def test_property_bounds_hold_and_decimals_are_the_grids(seed, n, m, corners, decimals, scale, by_blocks):
    """Neither bound ever clears a pair the exact test finds near: the frame bounds are at most
    the frame's least gap, each vertex's at most the least gap of its own pairs."""
    rng = np.random.default_rng(seed)
    T = 4
    arrays = [curve(rng, n, T, corners)]
    if rng.random() < 0.5:  # a second subpath, sometimes near the first
        arrays.append(curve(rng, m, T, 0) * rng.uniform(0.05, 1.2))
    extent = float(np.ptp(np.concatenate([F.reshape(-1, 2) for F in arrays]), axis=0).max())
    block = block_clearance(arrays)
    safe, unsafe, vertex_safe = vertex_clearance(arrays, scale * extent)
    for f in range(T):
        polys = [F[f] for F in arrays]
        exact = brute_clearance(polys)
        for bound, actual in ((block[0], block[1]), (safe, unsafe)):
            assert bound[f] <= exact
            assert math.sqrt(actual[f]) >= exact * (1 - 1e-12)  # the distance of one actual pair
        assert (vertex_safe[f] <= brute_vertex_clearance(polys)).all()
    with mock.patch.object(write, "BLOCK_BOUNDS_VERTICES", 0 if by_blocks else 10 ** 9):
        assert write.safe_decimals(arrays, decimals).tolist() == reference_decimals(arrays, decimals).tolist()


def narrow_gap(rng, n, gap, T):
    """T frames of shapes whose nearest pairs are far apart along the polygons: a thin U (a
    hairpin) whose arms are ``gap`` apart, or two bars ``gap`` apart, sampled with n vertices
    per side (edges much longer than the gap), turned and moved a little between frames."""
    t = np.sort(rng.random(n)) * 10.0
    frames = []
    for f in range(T):
        g = gap * (1 + 0.2 * f)
        if rng.random() < 0.5:  # hairpin: out along y = 0, back along y = g
            arm = np.stack([t, np.zeros(n)], axis=1)
            polys = [np.concatenate([arm, [[10.5, g / 2]], arm[::-1] + [0, g]])]
        else:  # two bars, the second just above the first
            bar = np.concatenate([np.stack([t, np.zeros(n)], axis=1), [[10, -1], [0, -1]]])
            polys = [bar, bar[::-1] * [1, -1] + [rng.uniform(-1, 1), g]]
        a = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        frames.append([P @ rot.T + rng.uniform(-5, 5, 2) for P in polys])
    return [np.stack([fr[k] for fr in frames]) for k in range(len(frames[0]))] if all(
        len(fr) == len(frames[0]) and all(a.shape == b.shape for a, b in zip(fr, frames[0])) for fr in frames) else None


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10 ** 6), n=st.integers(2, 60), gap=st.floats(1e-4, 0.5), decimals=st.integers(0, 3),
       by_blocks=st.booleans())
def test_property_pairs_far_along_the_polygon_are_never_cleared_when_near(seed, n, gap, decimals, by_blocks):
    """Shapes whose nearest pairs are across a narrow gap, not along the polygon: each vertex's
    bound is still at most the least gap of its own pairs, and the decimals are the grid's."""
    rng = np.random.default_rng(seed)
    arrays = narrow_gap(rng, n, gap, 3)
    if arrays is None:  # frames of different kinds: one kind only
        arrays = narrow_gap(np.random.default_rng(seed + 1), n, gap, 1)
    if arrays is None:
        return
    reach = math.sqrt(2) * 10.0 ** -decimals
    _, _, vertex_safe = vertex_clearance(arrays, reach)
    for f in range(arrays[0].shape[0]):
        assert (vertex_safe[f] <= brute_vertex_clearance([F[f] for F in arrays])).all()
    with mock.patch.object(write, "BLOCK_BOUNDS_VERTICES", 0 if by_blocks else 10 ** 9):
        assert write.safe_decimals(arrays, decimals).tolist() == reference_decimals(arrays, decimals).tolist()


def kind_pairs(sizes):
    """(N, N) kind (1, 2 or 3, 0 for an incident pair) of every (vertex, edge) pair of polygons
    of ``sizes`` vertices, by vertex_clearance's small blocks (its module notes)."""
    lay = vertex_bounds._small_blocks(tuple(sizes))
    N = sum(sizes)
    offs = np.cumsum([0] + list(sizes))
    nxt = np.concatenate([np.roll(np.arange(a, b), -1) for a, b in zip(offs[:-1], offs[1:])])
    prv = np.concatenate([np.roll(np.arange(a, b), 1) for a, b in zip(offs[:-1], offs[1:])])
    small = np.repeat(np.arange(lay.starts.size), lay.sizes)
    v, e = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    sv, se = small[v], small[e]
    kind = np.where((sv == se) | (lay.next_small[sv] == se) | (lay.next_small[se] == sv), 2, 3)
    kind[(e == nxt[v]) | (e == prv[prv[v]])] = 1  # vertex k and edge k + 1, vertex k + 2 and edge k
    kind[(e == v) | (e == prv[v])] = 0
    return kind


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10 ** 6), n=st.integers(3, 120), corners=st.integers(0, 8),
       scale=st.sampled_from([1e-3, 0.01, 0.1]))
def test_property_each_kind_bounds_its_own_pairs(seed, n, corners, scale):
    """Each kind's bound of a vertex is at most the distance of every pair of that kind in which
    it is the vertex or starts the edge (on random curves, some near a second one)."""
    rng = np.random.default_rng(seed)
    arrays = [curve(rng, n, 3, corners)]
    if rng.random() < 0.5:
        arrays.append(curve(rng, int(rng.integers(3, 30)), 3, 0) * rng.uniform(0.05, 1.2))
    sizes = [F.shape[1] for F in arrays]
    x = np.concatenate([F[:, :, 0] for F in arrays], axis=1)
    y = np.concatenate([F[:, :, 1] for F in arrays], axis=1)
    extent = float(np.ptp(np.concatenate([F.reshape(-1, 2) for F in arrays]), axis=0).max())
    with np.errstate(all="ignore"):
        _, *kinds = vertex_bounds._kinds(x, y, vertex_bounds._small_blocks(tuple(sizes)), sizes, scale * extent)
    kind = kind_pairs(sizes)
    for f in range(3):
        gap = brute_gaps([F[f] for F in arrays])
        for k, bound in enumerate(kinds, start=1):
            if bound is None:
                continue
            own = np.where(kind == k, gap, np.inf)
            exact = np.minimum(own.min(axis=1), own.min(axis=0))  # k as the vertex, as the edge's start
            assert (bound[f] * (1 - 1e-9) <= exact).all()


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
    got_blocks = write._least_gaps(arrays, frames, reach, keep)
    keep = vertex_clearance(arrays, reach)[2] < reach
    got_open = write._least_gaps(arrays, frames, reach, keep)
    for f in range(T):
        exact = brute_least_gaps([F[f] for F in arrays])
        if exact < reach * reach:
            assert got[f] == got_blocks[f] == got_open[f] == exact
        else:
            assert min(got[f], got_blocks[f], got_open[f]) >= reach * reach


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10 ** 6), n=st.integers(3, 200), corners=st.integers(0, 8))
def test_property_bounds_of_frames_a_few_at_a_time_are_those_of_all_at_once(seed, n, corners):
    """block_clearance and vertex_clearance work on a few frames at a time (their temporaries stay in cache):
    the same numbers, bit for bit, as on every frame at once."""
    rng = np.random.default_rng(seed)
    arrays = [curve(rng, n, 7, corners)]
    if rng.random() < 0.5:
        arrays.append(curve(rng, 9, 7, 0) * 0.3)
    N = sum(F.shape[1] for F in arrays)
    for module, bounds in ((clearance, clearance.block_clearance), (vertex_bounds, lambda a: vertex_bounds.vertex_clearance(a, 0.01))):
        whole = bounds(arrays)
        with mock.patch.object(module, "_CHUNK_VALUES", 2 * N):  # 2 frames
            parts = bounds(arrays)
        for a, b in zip(whole, parts):
            np.testing.assert_array_equal(a, b)


DATA = Path(__file__).resolve().parents[1] / "data"
#: Real morphs: icons of two families, glyphs with holes (several polygons a frame), and the
#: first pair of the batch bench (simple-icons, whose frames need more decimals than the icon's).
ICON_PAIRS = [
    ("icons/fontawesome/solid-arrow-right.svg", "icons/fontawesome/solid-arrow-left.svg"),
    ("corpus/simple-icons/marvelapp.svg", "icons/material/ic_navigate_before_24px.svg"),
    ("corpus/glyphs/DejaVuSans_0030.svg", "corpus/glyphs/DejaVuSerif_0038.svg"),
    ("corpus/simple-icons/chessdotcom.svg", "corpus/simple-icons/themodelsresource.svg"),
]


@pytest.mark.parametrize("source, target", ICON_PAIRS)
def test_bounds_hold_on_real_icon_frames(source, target):
    """On the frames of real morphs, every vertex's bound is at most its exact clearance (each
    frame checked by brute force), and safe_decimals gives the grid's decimals alone."""
    from io_svg.inputs import prepare_inputs
    from io_svg.write import decimals_for
    from morphcore.pipeline import morph

    inputs = prepare_inputs(DATA / source, DATA / target)
    arrays = [morph(p.P0, p.P1, np.linspace(0, 1, 12)).frames for p in inputs.pairs]
    extent = float(np.ptp(np.concatenate([F.reshape(-1, 2) for F in arrays]), axis=0).max())
    decimals = decimals_for(extent)
    reach = math.sqrt(2) * 10.0 ** -decimals
    safe, _, vertex_safe = vertex_clearance(arrays, reach)
    for f in range(arrays[0].shape[0]):
        exact = brute_vertex_clearance([F[f] for F in arrays])
        assert (vertex_safe[f] <= exact).all()
        assert safe[f] <= exact.min()
    for by_blocks in (False, True):
        with mock.patch.object(write, "BLOCK_BOUNDS_VERTICES", 0 if by_blocks else 10 ** 9):
            assert write.safe_decimals(arrays, decimals).tolist() == reference_decimals(arrays, decimals).tolist()


def test_crowded_boxes_give_up_and_stay_exact():
    """Small blocks piled on each other (every box overlaps every other) make the bounds give
    up rather than list every pair: every vertex goes to the exact test, with its decimals."""
    rng = np.random.default_rng(5)
    s = np.sort(rng.random(400)) * 2 * np.pi
    star = np.stack([np.cos(37 * s), np.sin(37 * s)], axis=1) * (1 + 0.5 * rng.random((400, 1)))
    F = np.stack([star, star * 1.01])
    with mock.patch.object(vertex_bounds, "_MAX_PAIRS_PER_BLOCK", 1):
        safe, _, vertex_safe = vertex_clearance([F], 0.1)
        assert (safe == 0).all() and (vertex_safe == 0).all()
        assert write.safe_decimals([F], 1).tolist() == reference_decimals([F], 1).tolist()
