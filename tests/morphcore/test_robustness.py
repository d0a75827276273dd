"""Numerical robustness: degenerate-looking inputs give a certified morph or a clear refusal.

Every refusal names the threshold it applies (MIN_EDGE_RATIO, ANGLE_MARGIN,
COORDINATE_LIMIT, MAX_FRAME_VERTICES). The Newton solver never hands back an
unconverged frame: it raises, and ``morph`` then closes the frames it could not
close with the ECOS reference and records them in ``Morph.fallback``.
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from morphcore.closing import newton_close
from morphcore.ladder import ECOS
from morphcore.errors import LimitError, NotRegularError, SolverError
from morphcore.pipeline import morph
from morphcore.tolerances import MAX_FRAME_VERTICES
from morphcore.polygon import external_angles
from morphcore.tolerances import ANGLE_MARGIN, COORDINATE_LIMIT, MIN_EDGE_RATIO

from .common import break_newton

TIMES = np.linspace(0.0, 1.0, 11)
# The package exports the function ``morph``, which hides the module of that name.
morph_module = importlib.import_module("morphcore.pipeline")


def ellipse(n: int, sx: float = 1.0, sy: float = 1.0) -> np.ndarray:
    s = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.column_stack([sx * np.cos(s), sy * np.sin(s)])


def spike(gap: float) -> np.ndarray:
    """A rectangle with a thin spike whose tip turns by pi - gap."""
    w = np.tan(gap / 2)
    return np.array([[0, 0], [2, 0], [2, 1], [1 + w, 1], [1, 2], [1 - w, 1], [0, 1]], float)


def assert_certified(m, P0, P1):
    assert m.certificates.all_regular
    scale0, scale1 = np.abs(P0).max(), np.abs(P1).max()
    assert np.abs(m.frames[0] - P0).max() <= 1e-9 * scale0
    assert np.abs(m.frames[-1] - P1).max() <= 1e-9 * scale1


# ----------------------------------------------------------------------------- tiny edges


@pytest.mark.parametrize("ratio", [2e-12, 1e-11, 1e-9, 1e-6])
def test_tiny_edge_above_the_threshold_is_morphed(ratio):
    P0 = np.array([[0, 0], [4 * ratio, 0], [1, 0], [1, 1], [0, 1]], float)  # perimeter 4
    P1 = ellipse(5)
    m = morph(P0, P1, TIMES)
    assert_certified(m, P0, P1)
    assert m.certificates.min_edge.min() > MIN_EDGE_RATIO


@pytest.mark.parametrize("ratio", [1e-12, 1e-13, 1e-16])
def test_tiny_edge_below_the_threshold_is_refused_naming_it(ratio):
    P0 = np.array([[0, 0], [4 * ratio, 0], [1, 0], [1, 1], [0, 1]], float)
    with pytest.raises(NotRegularError, match=r"vertex 0 \(shorter than 1e-12 of the perimeter\)"):
        morph(P0, ellipse(5), TIMES)


def test_tiny_edge_message_alone():
    P = np.array([[0, 0], [1e-13, 0], [1, 0], [1, 1], [0, 1]], float)
    Q = np.array([[0, 0], [0.5, 0], [1, 0], [1, 1], [0, 1]], float)
    with pytest.raises(NotRegularError, match="shorter than 1e-12 of the perimeter"):
        morph(Q, P, TIMES)


# ------------------------------------------------------------------- huge and tiny coordinates


@pytest.mark.parametrize("scale", [1e12, 1e-12, 1e50, 1e-50])
def test_huge_and_tiny_coordinates(scale):
    P0, P1 = scale * ellipse(50), scale * ellipse(50, 3.0, 0.5)
    m = morph(P0, P1, TIMES)
    assert_certified(m, P0, P1)


def test_far_from_the_origin():
    P0 = ellipse(40) + 1e12
    P1 = ellipse(40, 2.0) + 1e12
    m = morph(P0, P1, TIMES)
    assert m.certificates.all_regular


@pytest.mark.parametrize("scale, match", [(1e101, "beyond the limit of 1e\\+100"),
                                          (1e300, "beyond the limit of 1e\\+100"),
                                          (1e-101, "below the limit of 1e-100"),
                                          (1e-300, "below the limit of 1e-100")])
def test_coordinates_beyond_the_limit_refused(scale, match):
    with pytest.raises(LimitError, match=match):
        morph(scale * ellipse(20), scale * ellipse(20, 2.0), TIMES)
    assert COORDINATE_LIMIT == 1e100


# ------------------------------------------------------------------- nearly reversed edges


@pytest.mark.parametrize("gap", [1e-3, 1e-6, 1e-8, 2e-9])
def test_nearly_reversed_edge_is_morphed(gap):
    P0 = spike(gap)
    assert np.pi - np.abs(external_angles(P0)).max() == pytest.approx(gap, rel=1e-6)
    m = morph(P0, ellipse(7), TIMES)
    assert_certified(m, P0, ellipse(7))


@pytest.mark.parametrize("gap", [1e-9, 1e-10, 0.0])
def test_turn_within_the_cusp_margin_is_refused_naming_it(gap):
    with pytest.raises(NotRegularError, match=r"cusp at vertex 4 \(1, 2\).*within 1e-09 rad of pi"):
        morph(spike(gap), ellipse(7), TIMES)
    assert ANGLE_MARGIN == 1e-9


# --------------------------------------------------------- collinear points, uneven sampling


def test_many_collinear_points():
    k = 1000
    side = np.linspace(0.0, 1.0, k, endpoint=False)
    zero, one = np.zeros(k), np.ones(k)
    square = np.concatenate([np.column_stack(c) for c in
                             [(side, zero), (one, side), (1 - side, one), (zero, 1 - side)]])
    m = morph(square, ellipse(4 * k, 2.0), TIMES)
    assert_certified(m, square, ellipse(4 * k, 2.0))


@pytest.mark.parametrize("spread", [1e3, 1e6, 1e9])
def test_very_uneven_sampling(spread):
    steps = np.geomspace(1.0 / spread, 1.0, 400)
    angle = 2 * np.pi * np.cumsum(steps) / steps.sum()
    P0 = np.column_stack([np.cos(angle), np.sin(angle)])
    P1 = ellipse(400, 2.0, 0.3)
    m = morph(P0, P1, TIMES)
    assert_certified(m, P0, P1)


def test_uneven_sampling_against_each_other():
    """Dense where the other is sparse: edge ratios between source and target of 1e6."""
    steps = np.geomspace(1e-3, 1e3, 300)
    a0 = 2 * np.pi * np.cumsum(steps) / steps.sum()
    a1 = 2 * np.pi * np.cumsum(steps[::-1]) / steps.sum()
    P0 = np.column_stack([np.cos(a0), np.sin(a0)])
    P1 = np.column_stack([3 * np.cos(a1), np.sin(a1)])
    m = morph(P0, P1, np.linspace(0, 1, 41))
    assert_certified(m, P0, P1)


# ------------------------------------------------------------------------ limits


def test_frames_times_vertices_limit():
    n = 1000
    times = np.linspace(0, 1, MAX_FRAME_VERTICES // n + 1)
    with pytest.raises(LimitError, match=f"above the limit of {MAX_FRAME_VERTICES}"):
        morph(ellipse(n), ellipse(n, 2.0), times)


# ------------------------------------------------------------------ never unconverged


def test_newton_raises_rather_than_returning_an_unconverged_frame(monkeypatch):
    a = np.array([[0.5, 0.1, 0.1, 0.1, 0.1, 0.1]] * 2)  # far from closed
    phi = np.tile(np.linspace(0, 2 * np.pi, 6, endpoint=False), (2, 1))
    # One primal-dual iteration is not enough; the dual rescue closes the frames.
    rescued = newton_close(a, phi, max_iter=1, times=np.array([0.25, 0.75]))
    assert np.all(rescued.residual <= 1e-12) and np.all(rescued.lengths > 0)

    def dual_fails(*args, **kwargs):
        raise SolverError("the dual closing solver did not converge (test)")

    monkeypatch.setattr("morphcore.dual_closing.dual_close", dual_fails)
    closed_by_ecos = newton_close(a, phi, max_iter=1, times=np.array([0.25, 0.75]))  # the last rung
    assert [rec["t"] for rec in closed_by_ecos.fallback] == [0.25, 0.75]
    assert closed_by_ecos.rungs.tolist() == [ECOS, ECOS]

    def ecos_fails(*args, **kwargs):
        raise SolverError("ECOS did not find the closed polygon (test)")

    monkeypatch.setattr("morphcore.reference.ecos_close", ecos_fails)
    with pytest.raises(SolverError, match=r"did not converge at t = 0\.25: relative KKT residual"):
        newton_close(a, phi, max_iter=1, times=np.array([0.25, 0.75]))
    res = newton_close(a, phi, times=np.array([0.25, 0.75]))
    assert np.all(res.residual <= 1e-12) and np.all(res.lengths > 0)


def test_fallback_to_ecos_for_the_frames_newton_cannot_close(monkeypatch):
    P0, P1 = ellipse(60), ellipse(60, 2.0, 0.7)
    expected = morph(P0, P1, TIMES)
    break_newton(monkeypatch, [0.3, 0.5])
    m = morph(P0, P1, TIMES)
    assert [rec["t"] for rec in m.fallback] == pytest.approx([0.3, 0.5])
    assert all("did not converge" in rec["newton"] for rec in m.fallback)
    assert m.notes and "ECOS" in m.notes[0] and "2 frame(s)" in m.notes[0]
    assert m.certificates.all_regular
    scale = np.abs(expected.frames).max()
    assert np.abs(m.frames - expected.frames).max() <= 1e-6 * scale


def test_no_fallback_record_when_newton_converges():
    m = morph(ellipse(30), ellipse(30, 2.0), TIMES)
    assert m.fallback == () and m.notes == []


def test_fallback_failing_too_raises_naming_t(monkeypatch):
    break_newton(monkeypatch, [0.5])
    import morphcore.reference as reference

    def ecos_fails(a, phi):
        raise SolverError("ECOS did not find the closed polygon (status infeasible)")

    monkeypatch.setattr(reference, "ecos_close", ecos_fails)
    with pytest.raises(SolverError, match=r"t = 0\.5\b.*the ECOS reference failed too"):
        morph(ellipse(30), ellipse(30, 2.0), TIMES)


# Found by the fuzz tests: thin triangles on which the primal-dual Newton
# iteration stalls. Newton on the dual (morphcore.dual_closing) closes them, so
# no frame needs the ECOS fallback any more, and every frame is certified.
THIN_TRIANGLES = [
    ([[0.00170859, 0.00266096], [-0.72958954, 0.46658504], [0.72788096, -0.46924601]],
     [[758.26381776, 0.0], [-578.3175598, 1.0016754], [-603.18889432, -1.04475381]], 8),
    ([[243.61982681, 0.0], [-99.39715325, 0.72926891], [-114.9655296, -0.84349283]],
     [[1e-3 * np.cos(0.3 + 2 * np.pi * k / 3), np.sin(0.3 + 2 * np.pi * k / 3)] for k in range(3)], 9),
]


@pytest.mark.parametrize("P0, P1, T", THIN_TRIANGLES, ids=["needle-to-wide", "wide-to-needle"])
def test_thin_triangles_are_closed_by_the_dual_rescue_and_certified(P0, P1, T):
    P0, P1 = np.array(P0), np.array(P1)
    m = morph(P0, P1, np.linspace(0, 1, T))
    assert m.fallback == ()
    assert_certified(m, P0, P1)
    assert m.certificates.closure.max() <= 1e-12


def test_fallback_closes_ecos_exactly(monkeypatch):
    """ECOS is accurate to ~1e-7; its frames are moved onto the closing constraints."""
    P0, P1 = ellipse(40), ellipse(40, 3.0, 0.2)
    break_newton(monkeypatch, [float(t) for t in TIMES])
    m = morph(P0, P1, TIMES)
    assert len(m.fallback) == len(TIMES)
    assert m.certificates.all_regular
    assert m.certificates.closure.max() <= 1e-12
