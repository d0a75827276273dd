"""Algorithm 1: the regular homotopy between two polygons.

Steps (SPEC 2): check both inputs are regular with one turning number; scale to
unit length; edge angles with k* of (5.6); for every t the ideal curve
((1-t) L^0 + t L^1, (1-t) phi^0 + t phi^1) is closed by the projection (5.1);
frames are rebuilt (5.3), scaled to the interpolated diameter (5.5) and moved to
the interpolated centre of mass (5.4). Every frame is certified from its vertices.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .angles import aligned_angles
from .certificate import Certificate, certify
from .closing import close_interpolated, newton_close
from .errors import InfeasibleError, InputError, LimitError, SolverError, TurningNumberError
from .placement import centre_of_mass, diameter, place, rebuild
from .polygon import (
    as_polygon,
    check_regular,
    edge_angles,
    edge_lengths,
    external_angles,
    remove_common_duplicates,
)

__all__ = ["MorphSetup", "Morph", "prepare", "morph", "ideal_curve", "FEASIBILITY_MARGIN",
           "MAX_FRAME_VERTICES"]

#: For turning number 0 the ideal angles must spread over more than pi + this
#: (Theorem A.1) for the closing problem to have a strictly positive solution.
FEASIBILITY_MARGIN = 1e-9
#: Largest frames x vertices of one morph: every frame is held in memory (about
#: 120 bytes per vertex and frame at the peak, measured), so this bounds the
#: morph's memory near 600 MB.
MAX_FRAME_VERTICES = 5_000_000


@dataclass(frozen=True)
class MorphSetup:
    """Everything about a source/target pair that does not depend on t.

    ``L0``, ``L1`` are unit edge lengths; ``phi0``, ``phi1`` edge angles with
    ``phi1`` already shifted by 2 pi ``k``; ``tau`` the common turning number.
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


@dataclass(frozen=True)
class Morph:
    """The result of :func:`morph`.

    Attributes
    ----------
    frames : (T, n, 2) array of vertices
    times : (T,) array
    certificates : :class:`~morphcore.certificate.Certificate`
    iterations : (T,) int array of Newton iterations (zeros for ECOS)
    setup : :class:`MorphSetup`
    solver : str
    fallback : tuple of dict
        Frames the Newton solver could not close and the ECOS reference closed
        instead: ``{"t": ..., "newton": "<why Newton failed>"}`` each.
    crossings : CrossingReport or None
        What the crossing-free mode did (:mod:`morphcore.crossing_free`), when it ran.
    """

    frames: np.ndarray
    times: np.ndarray
    certificates: Certificate
    iterations: np.ndarray
    setup: MorphSetup
    solver: str
    notes: list = field(default_factory=list)
    fallback: tuple = ()
    crossings: object = None


def prepare(P0, P1, *, check_turning: bool = True) -> MorphSetup:
    """Validate a source/target pair and compute the t-independent quantities."""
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
    tau0 = int(np.rint(external_angles(P0).sum() / (2 * np.pi)))
    tau1 = int(np.rint(external_angles(P1).sum() / (2 * np.pi)))
    if check_turning and tau0 != tau1:
        raise TurningNumberError(
            f"source has turning number {tau0} and target {tau1}: no regular homotopy "
            f"joins curves with different turning numbers (Whitney-Graustein)"
            + ("; use --allow-flips to allow that many flips" if tau0 * tau1 > 0 else "")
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


def _check_feasible(setup: MorphSetup, times: np.ndarray) -> None:
    """Turning number 0: the closing needs angles spreading over more than pi."""
    if setup.tau != 0:
        return  # Theorem 5.1: always strictly feasible
    # max and min of (1-t) phi0 + t phi1 over j are convex/concave in t: check each t.
    spread = np.empty(len(times))
    for f, t in enumerate(times):
        phi = (1 - t) * setup.phi0 + t * setup.phi1
        spread[f] = phi.max() - phi.min()
    bad = np.flatnonzero(spread <= np.pi + FEASIBILITY_MARGIN)
    if bad.size:
        lo, hi = times[bad[0]], times[bad[-1]]
        raise InfeasibleError(
            f"turning number 0 and the ideal edge angles spread over only "
            f"{spread[bad[0]]:.4f} rad <= pi at t = {lo:.4g}"
            + (f" (infeasible for t in [{lo:.4g}, {hi:.4g}])" if hi > lo else "")
            + ": no closed polygon with these angles exists (Theorem A.1); "
            "try another correspondence or start point"
        )


def morph(P0, P1, times, *, solver: str = "newton", warm_start: bool = True,
          setup: MorphSetup | None = None, allow_flips: bool = False) -> Morph:
    """Regular homotopy from polygon ``P0`` to ``P1`` evaluated at ``times``.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Source and target vertices; vertex j of one corresponds to vertex j of
        the other. Both regular with the same turning number.
    times : array_like of floats in [0, 1]
    solver : {"newton", "ecos"}
    warm_start : bool
        Start each chunk of frames from the previous ones (Newton only).
    setup : MorphSetup, optional
        A prepared pair (from :func:`prepare`); ``P0``/``P1`` are then ignored.
    allow_flips : bool
        Different turning numbers of one sign are morphed with the fewest flips
        (:func:`morphcore.flips.prepare_with_flips`); frames are certified against
        the turning number before or after each flip.

    Returns
    -------
    Morph
        ``frames[f]`` is the polygon at ``times[f]``; frames at t = 0 and t = 1
        equal the inputs.

    Examples
    --------
    >>> import numpy as np
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> m = morph(sq, 2 * sq, [0, 0.5, 1])
    >>> bool(m.certificates.all_regular), np.allclose(m.frames[2], 2 * sq)
    (True, True)
    """
    if setup is None and allow_flips:
        from .flips import prepare_with_flips

        setup = prepare_with_flips(P0, P1)
    elif setup is None:
        setup = prepare(P0, P1)
    times = np.atleast_1d(np.asarray(times, dtype=np.float64))
    if times.ndim != 1 or not np.all(np.isfinite(times)) or np.any((times < 0) | (times > 1)):
        raise InputError("times must be a list of numbers between 0 and 1")
    if len(times) * setup.n > MAX_FRAME_VERTICES:
        raise LimitError(
            f"{len(times)} frames of {setup.n} vertices is {len(times) * setup.n} vertices, "
            f"above the limit of {MAX_FRAME_VERTICES}; use fewer frames or samples"
        )
    _check_feasible(setup, times)
    fallback: tuple = ()
    if solver == "newton":
        try:
            if not setup.flips:
                from .frames import solve_frames  # closing, rebuild, placement chunk by chunk

                frames, cert, iters = solve_frames(setup, times, warm_start=warm_start)
                return Morph(frames=frames, times=times, certificates=cert, iterations=iters,
                             setup=setup, solver=solver)
            res = close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, times,
                                     warm_start=warm_start, edges=True)
            E, iters = res.edges, res.iterations
        except SolverError:
            # Never an unconverged frame: close frame by frame, with ECOS where Newton fails.
            E, iters, fallback = _close_with_fallback(setup, times)
    elif solver == "ecos":
        from .reference import ecos_close  # cvxpy is imported only here

        E = np.empty((len(times), setup.n, 2))
        for f, t in enumerate(times):
            a, phi = ideal_curve(setup, t)
            L = ecos_close(a / a.sum(), phi)
            E[f, :, 0] = L * np.cos(phi)
            E[f, :, 1] = L * np.sin(phi)
        iters = np.zeros(len(times), dtype=np.int64)
    else:
        raise InputError(f"{solver!r} is not a valid solver, must be one of 'newton', 'ecos'")
    unit, closure = rebuild(E)  # (5.3); unit perimeter, so the closure is relative
    diam = (1 - times) * setup.diam0 + times * setup.diam1
    centre = (1 - times)[:, None] * setup.centre0 + times[:, None] * setup.centre1
    frames = place(unit, diam, centre, inplace=True)
    if setup.flips:  # the turning number steps at each flip (morphcore.flips)
        from .flips import expected_turning_numbers

        expected = expected_turning_numbers(setup, times)
    else:
        expected = setup.tau
    cert = certify(frames, expected, closure=closure * frames_perimeter(frames))
    notes = []
    if fallback:
        notes.append(f"the Newton solver did not converge for {len(fallback)} frame(s) "
                     f"(first at t = {fallback[0]['t']:.6g}); those frames were closed by "
                     f"the ECOS reference solver")
    return Morph(frames=frames, times=times, certificates=cert, iterations=iters,
                 setup=setup, solver=solver, notes=notes, fallback=fallback)


def _close_with_fallback(setup: MorphSetup, times: np.ndarray):
    """Close each frame alone with Newton from the ideal curve; ECOS where it fails.

    Returns edge vectors (T, n, 2), Newton iterations (T,) and the fallback
    records. Raises :class:`SolverError` naming t when ECOS fails as well.
    """
    E = np.empty((len(times), setup.n, 2))
    iters = np.zeros(len(times), dtype=np.int64)
    fallback = []
    for f, t in enumerate(times):
        a, phi = ideal_curve(setup, t)
        a = a / a.sum()
        try:
            res = newton_close(a[None], phi[None], times=np.array([t]), warm_start=False)
            L, iters[f] = res.lengths[0], res.iterations[0]
        except SolverError as exc:
            from .reference import ecos_close  # cvxpy is imported only here

            try:
                # A triangle has one closed polygon with these angles: solve A L = b.
                L = _triangle(phi) if setup.n == 3 else _exactly_closed(ecos_close(a, phi), phi)
            except SolverError as exc2:
                raise SolverError(f"{exc}; the ECOS reference failed too ({exc2})") from None
            fallback.append({"t": float(t), "newton": str(exc)})
        E[f, :, 0] = L * np.cos(phi)
        E[f, :, 1] = L * np.sin(phi)
    return E, iters, tuple(fallback)


def _triangle(phi: np.ndarray) -> np.ndarray:
    """The only lengths closing a triangle with edge angles ``phi`` (sum 1)."""
    A = np.vstack([np.cos(phi), np.sin(phi), np.ones(3)])
    try:
        L = np.linalg.solve(A, np.array([0.0, 0.0, 1.0]))
    except np.linalg.LinAlgError:
        raise SolverError("no triangle has these edge angles") from None
    if not np.all(L > 0):
        raise SolverError("no triangle has these edge angles (a length would be negative)")
    return L


def _exactly_closed(L: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """ECOS's lengths moved onto the constraints sum L e^{i phi} = 0, sum L = 1.

    ECOS is accurate to about 1e-7, looser than the certificate's closure
    tolerance. The constraints are linear (A L = b, rows cos phi, sin phi, 1),
    so one correction weighted by L^2, L - W A^T (A W A^T)^{-1} (A L - b) with
    W = diag(L^2), lands on them exactly while changing each L_j relative to
    itself only by the (tiny) constraint error.
    """
    A = np.vstack([np.cos(phi), np.sin(phi), np.ones_like(phi)])
    r = A @ L - np.array([0.0, 0.0, 1.0])
    W = L * L
    try:
        Lc = L - W * (A.T @ np.linalg.solve((A * W) @ A.T, r))
    except np.linalg.LinAlgError:
        raise SolverError("the ECOS solution cannot be closed (degenerate angles)") from None
    if not np.all(Lc > 0):
        raise SolverError("closing the ECOS solution made a length non-positive")
    return Lc


def frames_perimeter(frames: np.ndarray) -> np.ndarray:
    """Perimeter of each frame ``(T, n, 2)``."""
    return edge_lengths(frames).sum(axis=-1)
