"""The fallback ladder: how every frame of every morph gets closed.

Every closing regmorph solves - the frames of a two-curve morph (plain, with
flips, the control polygons of a B-spline morph), the joint problem (8.1) of a
network, the blends of several polygons, :func:`morphcore.closing.close_lengths`
- has one form: minimise sum_j c_j a_j g(L_j / a_j) subject to Q L = b,
b = (0, ..., 0, 1) (:class:`FrameProblem`). Each frame climbs these rungs, one
at a time and only as far as it needs:

0. ``newton``: primal-dual Newton (:func:`morphcore.newton.newton_iterate`),
   all frames of a chunk together; a two-curve morph warm-starts each chunk
   from the chunks before it (:func:`morphcore.closing.interpolated_chunks`).
1. ``newton from the ideal curve``: the same again from x = 1, v = 0, for a
   chunk whose warm start failed (only where there was a warm start).
2. ``dual newton``: Newton on the R-variable dual
   (:func:`morphcore.dual_closing.dual_close`), one frame at a time; it
   converges from any start when the problem is strictly feasible.
3. ``ecos``: the cvxpy + ECOS reference (:mod:`morphcore.reference`,
   :mod:`morphcore.network_reference`), its lengths moved exactly onto the
   constraints; a problem whose constraints fix L outright (a triangle) is
   solved directly instead.

Rungs 0 and 1 are the batched solvers' own; :func:`climb` is rungs 2 and 3,
called by every batched solver on the frames it left unconverged. Every
result reports the rung that closed each of its frames (``rungs``, indices
into :data:`RUNGS`) and lists the frames ECOS closed (``fallback``: ``{"t":
..., "newton": "<why Newton failed>"}`` each, by time). A frame no rung
closes raises :class:`~morphcore.errors.SolverError` naming its t: an
unconverged frame is never returned.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .errors import SolverError
from .tolerances import KKT_TOL

__all__ = ["RUNGS", "NEWTON", "COLD", "DUAL", "ECOS", "FrameProblem", "polygon_problem", "climb",
           "unconverged_message", "fallback_note"]

#: The rungs, in the order a frame climbs them (``rungs`` arrays index this).
RUNGS = ("newton", "newton from the ideal curve", "dual newton", "ecos")
NEWTON, COLD, DUAL, ECOS = range(len(RUNGS))


@dataclass(frozen=True)
class FrameProblem:
    """One frame's closing: minimise sum c a g(L / a) subject to Q L = (0, ..., 0, 1).

    ``a`` (M,) ideal lengths (sum c a = 1); ``Q`` (R, M) the constraint rows
    (closure of every face, then the multiplicities); ``c`` (M,) the
    multiplicities, None for all ones (a polygon).
    """

    a: np.ndarray
    Q: np.ndarray
    c: np.ndarray | None = None


def polygon_problem(a: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> FrameProblem:
    """The closing (5.1) of one polygon with ideal lengths ``a`` and directions (cos, sin)."""
    return FrameProblem(a, np.vstack([cos, sin, np.ones_like(cos)]))


def climb(problem: Callable[[int], FrameProblem], lengths: np.ndarray, residual: np.ndarray,
          iterations: np.ndarray, rungs: np.ndarray, times=None, *, multipliers: np.ndarray | None = None,
          tol: float = KKT_TOL, what: str = "closing solver", first: int = 0) -> list[dict]:
    """Rungs 2 and 3 for the frames of a batch whose ``residual`` is above ``tol``.

    ``problem(f)`` gives frame f's :class:`FrameProblem`; ``lengths`` (m, M),
    ``residual``, ``iterations``, ``rungs`` (m,) and ``multipliers`` (m, R),
    if given, are updated in place for the frames it closes; ``times`` (m,)
    only serve messages (``what`` names the solver in them; without times a
    frame is named by its number, ``first`` for the batch's first). Returns the
    fallback records of the frames ECOS closed. Raises :class:`SolverError`
    for a frame neither rung closes.
    """
    records = []
    for f in np.flatnonzero(~(residual <= tol)):
        t = None if times is None else float(times[f])
        why = unconverged_message(t, residual[f], iterations[f], tol, first + int(f), what)
        p = problem(int(f))
        try:
            res = _dual(p, tol)
        except SolverError:
            lengths[f] = _reference(p, why)
            residual[f] = 0.0
            rungs[f] = ECOS
            records.append({"t": t if t is not None else first + int(f), "newton": why})
            continue
        lengths[f] = res.L
        residual[f] = res.residual
        iterations[f] += res.iterations
        rungs[f] = DUAL
        if multipliers is not None:
            multipliers[f] = res.v
    return records


def _dual(p: FrameProblem, tol: float):
    from . import dual_closing  # looked up at call time, so tests can make this rung fail

    return dual_closing.dual_close(p.a, Q=p.Q, c=p.c, tol=tol)


def _reference(p: FrameProblem, why: str) -> np.ndarray:
    """The last rung: lengths closing one frame by ECOS (solved directly when Q is square)."""
    from .dual_closing import onto_constraints

    b = np.zeros(p.Q.shape[0])
    b[-1] = 1.0
    try:
        if p.Q.shape[0] == p.Q.shape[1]:
            L = _determined(p.Q, b)
        else:
            L = _ecos(p)
            try:
                L = onto_constraints(L, p.Q, b)
            except np.linalg.LinAlgError:
                raise SolverError("the ECOS solution cannot be closed (degenerate angles)") from None
            if not np.all(L > 0):
                raise SolverError("closing the ECOS solution made a length non-positive")
    except SolverError as exc:
        raise SolverError(f"{why}; the ECOS reference failed too ({exc.message})") from None
    return L


def _ecos(p: FrameProblem) -> np.ndarray:
    """ECOS's lengths (accurate to ~1e-7); cvxpy is imported only here."""
    if p.c is None:
        from . import reference

        return reference.ecos_close(p.a, np.arctan2(p.Q[1], p.Q[0]))
    from . import network_reference

    return network_reference.ecos_network_close(p.a, p.Q, p.c)


def _determined(Q: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The only lengths with Q L = b when Q is square (a triangle's edge angles fix it)."""
    try:
        L = np.linalg.solve(Q, b)
    except np.linalg.LinAlgError:
        raise SolverError("no closed shape has these edge angles") from None
    if not np.all(L > 0):
        raise SolverError("no closed shape has these edge angles (a length would be negative)")
    return L


def unconverged_message(t, residual, iterations, tol=KKT_TOL, frame=0, what="closing solver") -> str:
    """Why a batched Newton solver gave up on a frame (for errors and fallback records)."""
    when = f"t = {t:.6g}" if t is not None else f"frame {frame}"
    return (f"the {what} did not converge at {when}: relative KKT residual "
            f"{residual:.3g} after {iterations} iterations (tolerance {tol:g})")


def fallback_note(records) -> list[str]:
    """The note a result carries when ECOS closed some of its frames (none otherwise)."""
    if not records:
        return []
    first = records[0]["t"]
    at = f"t = {first:.6g}" if isinstance(first, float) else f"frame {first}"
    return [f"the Newton solver did not converge for {len(records)} frame(s) (first at {at}); those "
            f"frames were closed by the ECOS reference solver"]
