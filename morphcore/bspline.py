"""Closed uniform B-splines morphed through their control polygons (Lemma 8.1).

A closed uniform B-spline of degree D >= 2 with control polygon p_0..p_{n-1}
(indices mod n) has n polynomial pieces; piece i is a combination of
p_i, ..., p_{i+D} and its derivative is a positive combination of the D edges
p_{i+1} - p_i, ..., p_{i+D} - p_{i+D-1} (inside the knot span). Lemma 8.1: if
both control polygons are regular with the same non-zero turning number and
every run of D + 1 consecutive control points is *monotone* - its D edge
directions fit in an open half-plane, i.e. their unwrapped angles spread over
less than pi - then morphing the control polygons with Algorithm 1 gives
splines whose derivative never vanishes: a regular homotopy of smooth curves.
The condition is convex in the angles (section 6), so it holds for every t.

When it fails, both control polygons are refined identically by uniform knot
insertion (Lane-Riesenfeld: double every point, then D rounds of averaging
neighbours), which keeps each spline the same curve, keeps the
correspondence, and makes the control polygon converge to the (regular)
curve, so the runs become monotone after a few rounds.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

from .errors import InputError, LimitError, TurningNumberError
from .polygon import as_polygon, check_regular, edge_angles, turning_numbers
from .tolerances import ANGLE_MARGIN

__all__ = [
    "MAX_ROUNDS",
    "MAX_CONTROL_POINTS",
    "MonotoneCheck",
    "check_monotone",
    "lemma_8_1",
    "subdivide",
    "SubdividedPair",
    "subdivide_until_monotone",
    "bezier_matrix",
    "bezier_segments",
    "evaluate",
]

#: Most rounds of subdivision tried before giving up (each doubles the points).
MAX_ROUNDS = 8
#: Most control points a subdivided polygon may reach.
MAX_CONTROL_POINTS = 200_000


@dataclass(frozen=True)
class MonotoneCheck:
    """Result of :func:`check_monotone`: ``spread`` (n,) angle spread of the run of
    D + 1 points starting at each vertex; ``bad`` indices of non-monotone runs."""

    spread: np.ndarray
    bad: np.ndarray

    @property
    def ok(self) -> bool:
        return self.bad.size == 0


def check_monotone(P: np.ndarray, degree: int) -> MonotoneCheck:
    """Spread of the edge directions of every run of ``degree + 1`` consecutive points.

    Run j holds edges j, ..., j + D - 1 (mod n). Their directions fit in an open
    half-plane exactly when their unwrapped angles (each turn in (-pi, pi))
    spread over less than pi.

    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> check_monotone(sq, 2).ok, check_monotone(sq, 3).ok
    (True, False)
    """
    P = np.asarray(P, dtype=np.float64)
    n = len(P)
    D = int(degree)
    phi = edge_angles(P)
    tau = turning_numbers(P)
    # Extend the angles by one lap: edge j + n has angle phi_j + 2 pi tau.
    ext = np.concatenate([phi, phi + 2 * np.pi * tau])
    idx = np.arange(n)[:, None] + np.arange(D)[None, :]
    win = ext[idx]
    spread = win.max(axis=1) - win.min(axis=1)
    return MonotoneCheck(spread, np.flatnonzero(spread >= np.pi - ANGLE_MARGIN))


def lemma_8_1(P0, P1, degree: int) -> tuple[bool, str]:
    """Whether Lemma 8.1's sufficient condition holds, and why not if it does not.

    Raises :class:`NotRegularError` / :class:`TurningNumberError` for control
    polygons that no subdivision can fix (not regular, different or zero
    turning numbers); returns ``(False, reason)`` when only monotonicity fails.
    """
    D = _check_degree(degree)
    P0 = as_polygon(P0, "source control polygon")
    P1 = as_polygon(P1, "target control polygon")
    if P0.shape != P1.shape:
        raise InputError(f"the control polygons need the same number of points, not {len(P0)} and {len(P1)}")
    if len(P0) <= D:
        raise InputError(f"a closed B-spline of degree {D} needs more than {D} control points, not {len(P0)}")
    check_regular(P0, "source control polygon")
    check_regular(P1, "target control polygon")
    t0, t1 = int(turning_numbers(P0)), int(turning_numbers(P1))
    if t0 != t1 or t0 == 0:
        raise TurningNumberError(
            f"the control polygons have turning numbers {t0} and {t1}; Lemma 8.1 needs one non-zero "
            f"turning number"
        )
    for name, P in (("source", P0), ("target", P1)):
        chk = check_monotone(P, D)
        if not chk.ok:
            j = int(chk.bad[0])
            return False, (f"{name} control points {j}..{(j + D) % len(P)} are not monotone "
                           f"(their edges turn through {chk.spread[j]:.3f} rad >= pi)")
    return True, ""


def subdivide(P: np.ndarray, degree: int) -> np.ndarray:
    """One round of uniform knot insertion for a closed uniform B-spline.

    Double every control point, then average neighbours ``degree`` times
    (Lane-Riesenfeld). The result has 2n points and defines the same curve.
    """
    Q = np.repeat(np.asarray(P, dtype=np.float64), 2, axis=0)
    for _ in range(int(degree)):
        Q = 0.5 * (Q + np.roll(Q, -1, axis=0))
    return Q


@dataclass(frozen=True)
class SubdividedPair:
    """Control polygons after :func:`subdivide_until_monotone` and the rounds used."""

    P0: np.ndarray
    P1: np.ndarray
    rounds: int


def subdivide_until_monotone(P0, P1, degree: int, *, max_rounds: int = MAX_ROUNDS) -> SubdividedPair:
    """Refine both control polygons identically until Lemma 8.1 holds.

    Returns the refined pair and the number of rounds (0 when the inputs pass).

    Raises
    ------
    InputError
        When the condition still fails after ``max_rounds`` rounds (a spline
        whose derivative vanishes somewhere never passes), naming the run.
    LimitError
        When refining would exceed :data:`MAX_CONTROL_POINTS`.

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> subdivide_until_monotone(sq, 2 * sq, 3).rounds
    1
    """
    D = _check_degree(degree)
    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    for r in range(max_rounds + 1):
        ok, why = lemma_8_1(P0, P1, D)
        if ok:
            return SubdividedPair(P0, P1, r)
        if r == max_rounds:
            break
        if 2 * len(P0) > MAX_CONTROL_POINTS:
            raise LimitError(f"subdividing {len(P0)} control points again would exceed the limit of "
                             f"{MAX_CONTROL_POINTS}; {why}")
        P0, P1 = subdivide(P0, D), subdivide(P1, D)
    raise InputError(
        f"Lemma 8.1's condition still fails after {max_rounds} rounds of subdivision: {why}; "
        f"the spline probably has a point where its derivative vanishes (a cusp)"
    )


def bezier_matrix(degree: int) -> np.ndarray:
    """(D+1, D+1) matrix B with Bezier points = B @ (D+1 consecutive control points).

    Computed by blossoming: on the knot span [D, D+1] of the uniform knots
    0, 1, 2, ..., Bezier point k is the blossom at (D, ..., D, D+1, ..., D+1)
    with k arguments D+1, evaluated by de Boor's recursion.

    >>> (6 * bezier_matrix(3)).round(12).tolist()
    [[1.0, 4.0, 1.0, 0.0], [0.0, 4.0, 2.0, 0.0], [0.0, 2.0, 4.0, 0.0], [0.0, 1.0, 4.0, 1.0]]
    """
    D = _check_degree(degree)
    B = np.empty((D + 1, D + 1))
    for k in range(D + 1):
        args = [float(D)] * (D - k) + [float(D + 1)] * k
        d = np.eye(D + 1)  # row i: control point i of the span (support [i, i+D+1])
        for r in range(1, D + 1):
            x = args[r - 1]
            new = d.copy()
            for i in range(r, D + 1):
                # knots of the recursion for point i at level r: [i, i + D + 1 - r]
                alpha = (x - i) / (D + 1 - r)
                new[i] = (1 - alpha) * d[i - 1] + alpha * d[i]
            d = new
        B[k] = d[D]
    return B


def bezier_segments(P: np.ndarray, degree: int) -> np.ndarray:
    """Exact Bezier pieces of the closed uniform B-spline with control polygon(s) ``P``.

    ``P`` (..., n, 2) -> (..., n, D+1, 2): piece i uses control points
    i..i+D (mod n). Degree 3 gives cubic pieces (SVG ``C``), 2 quadratic (``Q``).
    """
    D = _check_degree(degree)
    P = np.asarray(P, dtype=np.float64)
    n = P.shape[-2]
    idx = (np.arange(n)[:, None] + np.arange(D + 1)[None, :]) % n
    windows = P[..., idx, :]  # (..., n, D+1, 2)
    return np.einsum("kj,...njc->...nkc", bezier_matrix(D), windows)


def evaluate(P: np.ndarray, degree: int, per_piece: int = 64, derivative: bool = False) -> np.ndarray:
    """Dense points (or derivatives d/du per piece) of the closed B-spline, (n * per_piece, 2)."""
    seg = bezier_segments(P, degree)
    D = seg.shape[-2] - 1
    u = np.arange(per_piece) / per_piece
    if derivative:
        ctrl = D * np.diff(seg, axis=-2)
        deg = D - 1
    else:
        ctrl, deg = seg, D
    basis = np.stack([comb(deg, k) * u ** k * (1 - u) ** (deg - k) for k in range(deg + 1)], axis=1)
    pts = np.einsum("uk,nkc->nuc", basis, ctrl)
    return pts.reshape(-1, 2)


def _check_degree(degree) -> int:
    D = int(degree)
    if D != degree or D < 2:
        raise InputError(f"a B-spline degree must be an integer of at least 2, not {degree}")
    return D
