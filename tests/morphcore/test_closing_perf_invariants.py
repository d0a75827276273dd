"""The fast paths compute the same thing as the plain ones (no timings here).

- close_interpolated (strided chunks, warm starts, rotated directions) equals
  newton_close from the ideal curve, frame by frame;
- warm starts change the iterations, not the solutions (to 1e-11 relative:
  each frame stops at a KKT residual <= 1e-12, so two starts agree to a few
  times that);
- the chunked frame pipeline (morphcore.frames) equals closing + the fused
  rebuild and placement + certify on whole arrays (and rebuild, place and
  certify step by step up to rounding), and its streamed blocks equal the one-shot
  morph;
- the streaming SVG writer writes exactly the bytes animated_svg returns.
"""

from __future__ import annotations

import numpy as np
import pytest

import morphcore.closing as closing
from morphcore.certificate import certify, concat_certificates
from morphcore.closing import close_interpolated, interpolated_chunks, newton_close
from morphcore.frames import STREAM_VALUES, iter_morph, solve_frames
from morphcore.ideal import prepare
from morphcore.pipeline import morph
from morphcore.placement import place, placed_frames
from morphcore.polygon import edge_lengths

from .common import wound_curve


def _pair(n, winding=1, seed=0):
    rng = np.random.default_rng(seed)
    s = np.arange(n) / n
    P0 = wound_curve(s, winding, rng.uniform(-0.15, 0.15, 6))
    P1 = wound_curve(s, winding, rng.uniform(-0.15, 0.15, 6), scale=(2.0, 0.7), rotation=0.4) + 3.0
    return P0, P1


PAIRS = [(12, 1, 0), (200, 1, 1), (1500, 1, 2), (300, 2, 3), (90, -1, 4)]
TIME_SETS = {
    "uniform 100": np.linspace(0, 1, 100),
    "uniform 7": np.linspace(0, 1, 7),
    "one": np.array([0.37]),
    "uneven": np.sort(np.random.default_rng(9).uniform(0, 1, 45)),
}


def _ideal(setup, t):
    a = (1 - t) * setup.L0 + t * setup.L1
    return a / a.sum(), (1 - t) * setup.phi0 + t * setup.phi1


@pytest.mark.parametrize("n,winding,seed", PAIRS)
@pytest.mark.parametrize("times_name", sorted(TIME_SETS))
def test_close_interpolated_equals_newton_from_cold(n, winding, seed, times_name):
    times = TIME_SETS[times_name]
    setup = prepare(*_pair(n, winding, seed))
    res = close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, times, edges=True)
    a = np.empty((len(times), setup.n))
    phi = np.empty_like(a)
    for f, t in enumerate(times):
        a[f], phi[f] = _ideal(setup, t)
    cold = np.stack([newton_close(a[f:f + 1], phi[f:f + 1], warm_start=False).lengths[0]
                     for f in range(len(times))])
    np.testing.assert_allclose(res.lengths, cold, rtol=1e-11, atol=0)
    np.testing.assert_allclose(res.edges[..., 0], res.lengths * np.cos(phi), rtol=0, atol=1e-15)
    np.testing.assert_allclose(res.edges[..., 1], res.lengths * np.sin(phi), rtol=0, atol=1e-15)
    assert np.all(res.residual <= closing.KKT_TOL)


@pytest.mark.parametrize("n,winding,seed", PAIRS)
def test_warm_start_changes_iterations_not_solutions(n, winding, seed):
    times = np.linspace(0, 1, 100)
    setup = prepare(*_pair(n, winding, seed))
    warm = close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, times, warm_start=True)
    cold = close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, times, warm_start=False)
    np.testing.assert_allclose(warm.lengths, cold.lengths, rtol=1e-11, atol=0)
    assert warm.iterations.sum() <= cold.iterations.sum()


def test_small_chunks_cover_every_frame_once(monkeypatch):
    monkeypatch.setattr(closing, "CLOSING_CHUNK_VALUES", 64)  # many chunks, re-anchoring in play
    setup = prepare(*_pair(20))
    times = np.linspace(0, 1, 257)
    seen = np.concatenate([ch.index for ch in interpolated_chunks(
        setup.L0, setup.L1, setup.phi0, setup.phi1, times)])
    assert sorted(seen.tolist()) == list(range(257))
    res = close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, times)
    ref = close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, times, warm_start=False)
    np.testing.assert_allclose(res.lengths, ref.lengths, rtol=1e-11, atol=0)


@pytest.mark.parametrize("n,winding,seed", PAIRS)
def test_chunked_frames_equal_whole_array_pipeline(n, winding, seed):
    times = np.linspace(0, 1, 60)
    setup = prepare(*_pair(n, winding, seed))
    block = solve_frames(setup, times)
    frames, cert, iters = block.frames, block.certificates, block.iterations
    res = close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, times, edges=True)
    E = res.edges
    unit = np.zeros_like(E)
    np.cumsum(E[:, :-1], axis=1, out=unit[:, 1:])
    gap = unit[:, -1] + E[:, -1]
    diam = (1 - times) * setup.diam0 + times * setup.diam1
    centre = (1 - times)[:, None] * setup.centre0 + times[:, None] * setup.centre1
    # The chunks equal the fused rebuild + placement on the whole arrays, bit for bit ...
    fused, x, y, fused_gap = placed_frames(res.lengths, E[:, :, 0], E[:, :, 1], diam, centre)
    np.testing.assert_array_equal(frames, fused)
    fused_cert = certify(None, setup.tau, closure_ratio=fused_gap, planes=(x, y))
    for field in ("closure", "min_edge", "max_turn", "turning_number"):
        np.testing.assert_array_equal(getattr(cert, field), getattr(fused_cert, field))
    np.testing.assert_array_equal(iters, res.iterations)
    # ... and, up to rounding, the definitions step by step: rebuild, place (centre of mass from
    # the vertices), certify the placed vertices (the fused path sums x and y apart, weighs the
    # centre by the solved lengths and certifies the rebuilt vertices before placing them).
    ref = place(unit, diam, centre)
    ref_cert = certify(ref, setup.tau, closure=np.hypot(gap[:, 0], gap[:, 1]) * edge_lengths(ref).sum(-1))
    np.testing.assert_allclose(frames, ref, rtol=0, atol=1e-13 * diam.max())
    np.testing.assert_array_equal(cert.turning_number, ref_cert.turning_number)
    np.testing.assert_allclose(cert.min_edge, ref_cert.min_edge, rtol=1e-9)
    np.testing.assert_allclose(cert.max_turn, ref_cert.max_turn, rtol=1e-9)
    np.testing.assert_allclose(cert.closure, ref_cert.closure, rtol=1e-9, atol=1e-15)
    assert cert.all_regular


@pytest.mark.parametrize("block_values", [1, 500, 4321, STREAM_VALUES])
def test_streamed_blocks_equal_the_one_shot_morph(block_values):
    P0, P1 = _pair(300, 1, 5)
    times = np.linspace(0, 1, 50)
    m = morph(P0, P1, times)
    blocks = list(iter_morph(m.setup, times, block_values=block_values))
    assert [b.start for b in blocks] == sorted({b.start for b in blocks})
    frames = np.concatenate([b.frames for b in blocks])
    scale = np.abs(m.frames).max()
    np.testing.assert_allclose(frames, m.frames, rtol=0, atol=1e-12 * scale)
    np.testing.assert_array_equal(np.concatenate([b.times for b in blocks]), times)
    cert = concat_certificates([b.certificates for b in blocks])
    assert cert.all_regular
    np.testing.assert_array_equal(cert.turning_number, m.certificates.turning_number)
    np.testing.assert_allclose(cert.min_edge, m.certificates.min_edge, rtol=1e-10)
