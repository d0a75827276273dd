"""One frame pipeline for every kind of morph: the fast paths equal the plain ones.

- :func:`morphcore.frames.solve_frames` certifies a morph with flips against
  the turning number each frame must have (it once used the target's for
  every frame and marked 6 of 11 frames irregular);
- flips, networks and B-spline control polygons: the chunked path gives the
  frames and certificates of closing + rebuild + place + certify on whole
  arrays, and streamed blocks equal the one-shot morph;
- the flip vertices are chosen without enumerating sets: 199 flips on 10 000
  vertices run under a 1 GiB address-space limit.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import morphcore.network as network
from morphcore.bspline import subdivide_until_monotone
from morphcore.certificate import certify, concat_certificates
from morphcore.closing import close_interpolated
from morphcore.flips import flip_plans, prepare_with_flips
from morphcore.frames import iter_morph, solve_frames
from morphcore.ideal import expected_turning_numbers, prepare
from morphcore.pipeline import morph
from morphcore.network import (
    constraint_matrix,
    morph_network,
    network_ideal,
    newton_network,
    prepare_network,
    rebuild_network,
)
from morphcore.placement import place, placed_frames, rebuild
from morphcore.polygon import edge_lengths

from .figures import limacon

ROOT = Path(__file__).resolve().parents[2]
CERT_FIELDS = ("closure", "min_edge", "max_turn", "turning_number", "expected_turning_number")


def _docstring_limacons(n=24):
    """The pair of prepare_with_flips' own docstring: turning numbers 1 and 2."""
    s = np.linspace(0, 2 * np.pi, n, endpoint=False)
    P0 = np.c_[np.cos(s) * (1.5 + np.cos(s)), np.sin(s) * (1.5 + np.cos(s))]
    P1 = np.c_[np.cos(s) * (0.5 + np.cos(s)), np.sin(s) * (0.5 + np.cos(s))]
    return P0, P1


def _assert_same_certificates(a, b):
    for name in CERT_FIELDS:
        if name == "closure":
            # The pipeline passes the unit frame's gap as the closure ratio (issue 16: no
            # second pass over the edges); gap * perimeter / perimeter agrees to rounding.
            np.testing.assert_allclose(a.closure, b.closure, rtol=1e-13, atol=0, err_msg=name)
            continue
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_solve_frames_with_flips_certifies_like_morph():
    setup = prepare_with_flips(*_docstring_limacons())
    times = np.linspace(0, 1, 11)
    block = solve_frames(setup, times)
    m = morph(*_docstring_limacons(), times, allow_flips=True)
    assert block.certificates.regular.tolist() == [True] * 11
    assert block.certificates.expected_turning_number.tolist() == expected_turning_numbers(setup, times).tolist()
    assert block.certificates.turning_number.tolist()[0] == 1 and block.certificates.turning_number[-1] == 2
    np.testing.assert_array_equal(block.frames, m.frames)
    _assert_same_certificates(block.certificates, m.certificates)


def _whole_array_frames(setup, times):
    """The plain path: close every frame at once, rebuild and place (fused) and certify whole arrays."""
    res = close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, times, edges=True)
    diam = (1 - times) * setup.diam0 + times * setup.diam1
    centre = (1 - times)[:, None] * setup.centre0 + times[:, None] * setup.centre1
    frames, x, y, gap = placed_frames(res.lengths, res.edges[:, :, 0], res.edges[:, :, 1], diam, centre)
    # The step-by-step definitions agree up to rounding.
    unit, unit_gap = rebuild(res.edges)
    np.testing.assert_allclose(frames, place(unit, diam, centre), rtol=0, atol=1e-13 * diam.max())
    cert = certify(None, expected_turning_numbers(setup, times), closure_ratio=gap, planes=(x, y))
    return frames, cert, res.iterations


FLIP_PAIRS = {
    "limacon 1 -> 2": (limacon(1.5), limacon(0.5)),
    "limacon 2 -> 1": (limacon(0.5), limacon(1.5)),
    "docstring pair": _docstring_limacons(),
}


@pytest.mark.parametrize("name", sorted(FLIP_PAIRS))
def test_flips_chunked_frames_equal_the_whole_array_pipeline(name):
    setup = prepare_with_flips(*FLIP_PAIRS[name])
    assert setup.flips
    times = np.linspace(0, 1, 61)
    block = solve_frames(setup, times)
    frames, cert, iters = _whole_array_frames(setup, times)
    np.testing.assert_array_equal(block.frames, frames)
    np.testing.assert_array_equal(block.iterations, iters)
    _assert_same_certificates(block.certificates, cert)
    assert block.certificates.all_regular


@pytest.mark.parametrize("block_values", [1, 700, 5000])
def test_flips_streamed_blocks_equal_the_one_shot_morph(block_values):
    P0, P1 = FLIP_PAIRS["limacon 1 -> 2"]
    times = np.linspace(0, 1, 40)
    m = morph(P0, P1, times, allow_flips=True)
    blocks = list(iter_morph(m.setup, times, block_values=block_values))
    frames = np.concatenate([b.frames for b in blocks])
    np.testing.assert_allclose(frames, m.frames, rtol=0, atol=1e-12 * np.abs(m.frames).max())
    cert = concat_certificates([b.certificates for b in blocks])
    assert cert.all_regular
    np.testing.assert_array_equal(cert.turning_number, m.certificates.turning_number)
    np.testing.assert_array_equal(cert.expected_turning_number, m.certificates.expected_turning_number)


def _hexagon_pair():
    a = np.arange(12) * np.pi / 6
    P0 = np.c_[np.cos(a), np.sin(a)] * (1 + 0.2 * np.cos(2 * a))[:, None]
    P1 = np.c_[2 * np.cos(a), 0.7 * np.sin(a)] + 3.0
    return P0, P1


def test_network_chunked_frames_equal_the_whole_array_pipeline(monkeypatch):
    P0, P1 = _hexagon_pair()
    diagonals = [(0, 6), (2, 5)]
    times = np.linspace(0, 1, 37)
    monkeypatch.setattr(network, "NETWORK_CHUNK_VALUES", 200)  # many chunks
    m = morph_network(P0, P1, diagonals, times)
    setup = prepare_network(P0, P1, diagonals)
    net = setup.network
    a, phi = network_ideal(setup, times)
    res = newton_network(a, constraint_matrix(net, phi), net.multiplicity)
    unit, closure, glue = rebuild_network(net, res.lengths, phi)
    diam = (1 - times) * setup.diam0 + times * setup.diam1
    centre = (1 - times)[:, None] * setup.centre0 + times[:, None] * setup.centre1
    frames = place(unit, diam, centre)
    cert = certify(frames, setup.tau, closure=closure * edge_lengths(frames).sum(axis=-1))
    np.testing.assert_array_equal(m.frames, frames)
    np.testing.assert_array_equal(m.iterations, res.iterations)
    np.testing.assert_array_equal(m.glue, glue)
    _assert_same_certificates(m.certificates, cert)
    assert m.certificates.all_regular


def test_bspline_control_polygons_go_through_the_same_pipeline():
    s = np.arange(8) * np.pi / 4
    C0 = np.c_[np.cos(s), np.sin(s)] * (1 + 0.4 * (np.arange(8) % 2))[:, None]
    C1 = np.c_[np.cos(s), 0.5 * np.sin(s)]
    pair = subdivide_until_monotone(C0, C1, 3)
    times = np.linspace(0, 1, 25)
    m = morph(pair.P0, pair.P1, times)
    frames, cert, iters = _whole_array_frames(prepare(pair.P0, pair.P1), times)
    np.testing.assert_array_equal(m.frames, frames)
    np.testing.assert_array_equal(m.iterations, iters)
    _assert_same_certificates(m.certificates, cert)


def test_flip_plans_come_by_increasing_cost():
    rng = np.random.default_rng(3)
    costs = rng.uniform(0, 10, 30)
    plans = list(flip_plans(costs, 3, 50))
    totals = [costs[p].sum() for p in plans]
    assert plans[0].tolist() == sorted(np.argsort(costs)[:3].tolist())
    assert totals == sorted(totals)
    assert len({tuple(p) for p in plans}) == len(plans)  # each set once
    assert all(len(set(p.tolist())) == 3 for p in plans)


#: Address space of the subprocess below: numpy and the morph fit; the old
#: enumeration of C(203, 199) vertex sets did not.
MEMORY_LIMIT_MB = 1024


def test_many_flips_on_a_big_polygon_take_bounded_memory():
    code = textwrap.dedent(f"""
        import resource
        resource.setrlimit(resource.RLIMIT_AS, ({MEMORY_LIMIT_MB} << 20, {MEMORY_LIMIT_MB} << 20))
        import numpy as np
        from morphcore.flips import prepare_with_flips
        n = 10_000
        s = np.arange(n) * (2 * np.pi / n)
        circle = np.c_[np.cos(s), np.sin(s)]
        r = 1 + 0.5 * np.cos(s)
        loops = np.c_[r * np.cos(200 * s), r * np.sin(200 * s)]  # turning number 200
        setup = prepare_with_flips(circle, loops)
        print(setup.tau, setup.tau1, len(setup.flips), len({{f.vertex for f in setup.flips}}))
    """)
    env = {"OPENBLAS_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=env,
                         timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split() == ["1", "200", "199", "199"]
