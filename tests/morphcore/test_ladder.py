"""The one fallback ladder (morphcore.ladder) closes networks and blends as it closes polygons.

A frame the batched Newton iteration leaves unconverged climbs to Newton on
the dual, then to ECOS; each result reports the rung of every frame
(``rungs``) and lists the frames ECOS closed (``fallback``, with a note).
"""

from __future__ import annotations

import numpy as np
import pytest

from morphcore.blending import blend
from morphcore.errors import SolverError
from morphcore.ladder import DUAL, ECOS, NEWTON
from morphcore.network import morph_network
from morphcore.pipeline import morph

#: Frames closed by different rungs agree to this, relative to the shape's size
#: (ECOS is accurate to about 1e-7 before its lengths are moved onto the constraints).
DUAL_AGREEMENT = 1e-9
ECOS_AGREEMENT = 1e-6

# A needle-thin triangle morphed into a wide one (found by the fuzz tests): the
# primal-dual iteration stalls on the frames between them.
NEEDLE = np.array([[0.00170859, 0.00266096], [-0.72958954, 0.46658504], [0.72788096, -0.46924601]])
WIDE = np.array([[758.26381776, 0.0], [-578.3175598, 1.0016754], [-603.18889432, -1.04475381]])
TIMES = np.linspace(0, 1, 9)


def capped(P: np.ndarray) -> np.ndarray:
    """The triangle with a fourth vertex beyond its edge 2 -> 0: diagonal (0, 2) cuts it back off."""
    e = P[0] - P[2]
    return np.vstack([P, (P[0] + P[2]) / 2 + 0.3 * np.array([e[1], -e[0]])])


def hexagons():
    a = np.arange(12) * np.pi / 6
    P0 = np.c_[np.cos(a), np.sin(a)] * (1 + 0.2 * np.cos(2 * a))[:, None]
    P1 = np.c_[2 * np.cos(a), 0.7 * np.sin(a)] + 3.0
    return P0, P1, [(0, 6), (2, 5)]


def break_dual(monkeypatch):
    def dual_fails(*args, **kwargs):
        raise SolverError("the dual closing solver did not converge (broken by the test)")

    monkeypatch.setattr("morphcore.dual_closing.dual_close", dual_fails)


def test_a_network_face_newton_cannot_close_is_closed_by_the_dual_rung_and_reported():
    # Before the network went through the ladder this raised "the network
    # closing solver did not converge at t = 0.125".
    m = morph_network(capped(NEEDLE), capped(WIDE), [(0, 2)], TIMES)
    assert m.rungs.tolist() == [NEWTON] + [DUAL] * 7 + [NEWTON]
    assert m.fallback == () and m.notes == []
    assert m.certificates.all_regular
    assert m.certificates.closure.max() <= 1e-12 * np.abs(WIDE).max()
    np.testing.assert_allclose(m.frames[0], capped(NEEDLE), atol=1e-12)
    np.testing.assert_allclose(m.frames[-1], capped(WIDE), atol=1e-9)


def test_network_frames_newton_leaves_unconverged_climb_to_the_dual_rung():
    P0, P1, diagonals = hexagons()
    times = np.linspace(0, 1, 13)
    ref = morph_network(P0, P1, diagonals, times)
    assert ref.rungs.tolist() == [NEWTON] * 13
    cut = morph_network(P0, P1, diagonals, times, max_iter=1)  # one Newton step: not enough inside
    inside = ref.iterations > 1
    assert inside.sum() >= 10
    assert np.all(cut.rungs[inside] == DUAL) and np.all(cut.rungs[~inside] == NEWTON)
    assert cut.fallback == () and cut.certificates.all_regular
    assert np.abs(cut.frames - ref.frames).max() <= DUAL_AGREEMENT * np.abs(ref.frames).max()


def test_network_frames_the_dual_cannot_close_are_closed_by_ecos_and_reported(monkeypatch):
    pytest.importorskip("cvxpy")
    P0, P1, diagonals = hexagons()
    times = np.linspace(0, 1, 5)
    ref = morph_network(P0, P1, diagonals, times)
    break_dual(monkeypatch)
    m = morph_network(P0, P1, diagonals, times, max_iter=1)
    assert m.rungs.tolist() == [NEWTON, ECOS, ECOS, ECOS, NEWTON]
    assert [rec["t"] for rec in m.fallback] == [0.25, 0.5, 0.75]
    assert "network closing solver did not converge at t = 0.25" in m.fallback[0]["newton"]
    assert m.notes and "3 frame(s)" in m.notes[0] and "ECOS" in m.notes[0]
    assert m.certificates.all_regular and m.certificates.closure.max() <= 1e-12 * np.abs(P1).max()
    assert np.abs(m.frames - ref.frames).max() <= ECOS_AGREEMENT * np.abs(ref.frames).max()


def test_a_network_frame_no_rung_closes_raises_naming_its_t(monkeypatch):
    P0, P1, diagonals = hexagons()
    break_dual(monkeypatch)

    def ecos_fails(*args, **kwargs):
        raise SolverError("ECOS did not find the closed network (test)")

    monkeypatch.setattr("morphcore.network_reference.ecos_network_close", ecos_fails)
    with pytest.raises(SolverError, match=r"network closing solver did not converge at t = 0\.25\b.*"
                                          r"the ECOS reference failed too"):
        morph_network(P0, P1, diagonals, np.linspace(0, 1, 5), max_iter=1)


def test_a_blend_newton_cannot_close_is_closed_by_the_dual_rung_and_reported():
    W = np.column_stack([1 - TIMES, TIMES])
    b = blend([NEEDLE, WIDE], W)
    assert b.rungs.tolist() == [NEWTON] + [DUAL] * 7 + [NEWTON]
    assert b.fallback == () and b.notes == []
    assert b.certificates.all_regular
    # The blend of two polygons is the two-curve morph's frame at t.
    m = morph(NEEDLE, WIDE, TIMES)
    assert m.rungs.tolist() == b.rungs.tolist()
    assert np.abs(b.frames - m.frames).max() <= DUAL_AGREEMENT * np.abs(WIDE).max()


def test_blends_the_dual_cannot_close_are_closed_by_ecos_and_reported(monkeypatch):
    pytest.importorskip("cvxpy")
    pent = np.array([[0, 0], [2, 0], [2.5, 1], [1, 2], [-0.5, 1]], float)
    polys = [pent, pent * 2 + 1, pent * [[3, 0.5]] - 2]
    W = np.array([[1, 0, 0], [0.2, 0.5, 0.3], [0.6, 0.1, 0.3]])
    ref = blend(polys, W)
    break_dual(monkeypatch)
    b = blend(polys, W, max_iter=1)
    assert b.rungs.tolist() == [NEWTON, ECOS, ECOS]
    assert [rec["t"] for rec in b.fallback] == [1, 2]  # blends have no t: the frame number
    assert b.notes and "first at frame 1" in b.notes[0]
    assert b.certificates.all_regular
    assert np.abs(b.frames - ref.frames).max() <= ECOS_AGREEMENT * np.abs(ref.frames).max()
