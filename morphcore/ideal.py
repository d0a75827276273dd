"""The ideal curve of a source/target pair (Algorithm 1, steps 1-4).

:func:`prepare` checks that both polygons are regular with one turning number,
scales their edge lengths to unit perimeter and aligns the target's edge angles
by 2 pi k* of (5.6). The result, a :class:`MorphSetup`, holds everything that
does not depend on t; the ideal curve at t is

    Lbar(t) = (1-t) L^0 + t L^1,      phibar(t) = (1-t) phi^0 + t phi^1

(:func:`ideal_curve`), closed by the projection (5.1) in :mod:`morphcore.frames`.
A setup with flips (:func:`morphcore.flips.prepare_with_flips`) has the same
form, with phi^1 rebuilt from the flipped turns; :func:`expected_turning_numbers`
then says which turning number each frame must have.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .angles import aligned_angles
from .errors import InfeasibleError, InputError, TurningNumberError
from .placement import centre_of_mass, diameter
from .polygon import (
    as_polygon,
    check_regular,
    edge_angles,
    edge_lengths,
    remove_common_duplicates,
    turning_numbers,
)
from .tolerances import ANGLE_MARGIN, STREAM_VALUES

__all__ = ["MorphSetup", "prepare", "ideal_curve", "spread", "check_feasible", "expected_turning_numbers",
           "check_times"]


@dataclass(frozen=True)
class MorphSetup:
    """Everything about a source/target pair that does not depend on t.

    Attributes
    ----------
    P0, P1 : (n, 2) arrays
        The polygons as prepared (repeated points common to both removed).
    L0, L1 : (n,) arrays
        Unit edge lengths (each sums to one).
    phi0, phi1 : (n,) arrays
        Edge angles, ``phi1`` already shifted by 2 pi ``k`` (and rebuilt from
        the flipped turns when there are flips).
    k : int
    tau, tau1 : int
        Turning numbers of source and target (equal unless there are flips).
    diam0, diam1 : float
    centre0, centre1 : (2,) arrays
    flips : tuple of :class:`morphcore.flips.Flip`
    """

    P0: np.ndarray
    P1: np.ndarray
    L0: np.ndarray
    L1: np.ndarray
    phi0: np.ndarray
    phi1: np.ndarray
    k: int
    tau: int
    tau1: int
    diam0: float
    diam1: float
    centre0: np.ndarray
    centre1: np.ndarray
    flips: tuple = ()

    @property
    def n(self) -> int:
        return self.P0.shape[0]


def prepare(P0, P1, *, check_turning: bool = True) -> MorphSetup:
    """Validate a source/target pair and compute the t-independent quantities.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Corresponding source and target vertices.
    check_turning : bool
        Refuse different turning numbers (:class:`TurningNumberError`).

    Returns
    -------
    MorphSetup

    Examples
    --------
    A square and its double: one turning number, unit lengths of a quarter
    each, and no extra turn of the target's angles (k* = 0).

    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> s = prepare(sq, 2 * sq)
    >>> s.n, s.tau, s.k, s.L0.tolist()
    (4, 1, 0, [0.25, 0.25, 0.25, 0.25])
    """
    P0 = as_polygon(P0, "source")
    P1 = as_polygon(P1, "target")
    if P0.shape != P1.shape:
        raise InputError(
            f"source and target need the same number of vertices (vertex j of one "
            f"corresponds to vertex j of the other), not {len(P0)} and {len(P1)}"
        )
    P0, P1 = remove_common_duplicates(P0, P1)
    if len(P0) < 3:
        raise InputError("after removing repeated points fewer than 3 vertices are left")
    check_regular(P0, "source")
    check_regular(P1, "target")
    tau0, tau1 = int(turning_numbers(P0)), int(turning_numbers(P1))
    if check_turning and tau0 != tau1:
        raise TurningNumberError(
            f"source has turning number {tau0} and target {tau1}: no regular homotopy "
            f"joins curves with different turning numbers (Whitney-Graustein)"
            + ("; pass allow_flips=True to allow that many flips" if tau0 * tau1 > 0 else "")
        )
    l0 = edge_lengths(P0)
    l1 = edge_lengths(P1)
    L0 = l0 / l0.sum()
    L1 = l1 / l1.sum()
    phi0 = edge_angles(P0)
    phi1, k = aligned_angles(phi0, edge_angles(P1), 0.5 * (L0 + L1))
    return MorphSetup(
        P0=P0, P1=P1, L0=L0, L1=L1, phi0=phi0, phi1=phi1, k=k, tau=tau0, tau1=tau1,
        diam0=float(diameter(P0)), diam1=float(diameter(P1)),
        centre0=centre_of_mass(P0), centre1=centre_of_mass(P1),
    )


def ideal_curve(setup: MorphSetup, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Ideal unit lengths and angles at time t (the curve before closing)."""
    return (1 - t) * setup.L0 + t * setup.L1, (1 - t) * setup.phi0 + t * setup.phi1


def spread(phi0: np.ndarray, phi1: np.ndarray, times) -> np.ndarray:
    """max_j phibar_j - min_j phibar_j at each time; phi0/phi1 ``(..., n)`` broadcast with times.

    For turning number 0 the closing is feasible at t iff this exceeds pi
    (Theorem A.1); it is convex in t (:mod:`morphcore.feasibility`).

    >>> float(spread(np.array([0.0, 2.0]), np.array([0.0, -2.0]), [0.5])[0])
    0.0
    """
    t = np.asarray(times, dtype=np.float64)[..., None]
    phi = (1 - t) * phi0 + t * phi1
    return phi.max(axis=-1) - phi.min(axis=-1)


def check_times(times) -> np.ndarray:
    """``times`` as a float64 (T,) array of numbers in [0, 1] (:class:`InputError` if not).

    >>> check_times(0.5).tolist()
    [0.5]
    """
    times = np.atleast_1d(np.asarray(times, dtype=np.float64))
    if times.ndim != 1 or not np.all(np.isfinite(times)) or np.any((times < 0) | (times > 1)):
        raise InputError("times must be a list of numbers between 0 and 1")
    return times


def check_feasible(setup: MorphSetup, times: np.ndarray) -> None:
    """Turning number 0: the closing needs ideal angles spreading over more than pi.

    Raises :class:`InfeasibleError` naming the first infeasible t (Theorem A.1).
    """
    if setup.tau != 0:
        return  # Theorem 5.1: always strictly feasible
    step = max(1, STREAM_VALUES // max(1, setup.n))  # bounded temporaries
    s = np.concatenate([spread(setup.phi0, setup.phi1, times[lo:lo + step])
                        for lo in range(0, len(times), step)])
    bad = np.flatnonzero(s <= np.pi + ANGLE_MARGIN)
    if bad.size:
        lo, hi = times[bad[0]], times[bad[-1]]
        raise InfeasibleError(
            f"turning number 0 and the ideal edge angles spread over only "
            f"{s[bad[0]]:.4f} rad <= pi at t = {lo:.4g}"
            + (f" (infeasible for t in [{lo:.4g}, {hi:.4g}])" if hi > lo else "")
            + ": no closed polygon with these angles exists (Theorem A.1); "
            "try another correspondence or start point"
        )


def expected_turning_numbers(setup: MorphSetup, times) -> np.ndarray:
    """Turning number each frame should have: tau0 plus the flips already made.

    A frame at exactly a flip time is a cusp (irregular whatever it is compared
    with); it is counted with the frames after the flip. Without flips every
    entry is ``setup.tau``.

    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> expected_turning_numbers(prepare(sq, 2 * sq), [0, 1]).tolist()
    [1, 1]
    """
    times = np.atleast_1d(np.asarray(times, dtype=np.float64))
    tau = np.full(times.shape, setup.tau, dtype=np.int64)
    for f in setup.flips:
        tau += f.direction * (times >= f.t)
    return tau
