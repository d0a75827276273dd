"""Reference solver for the joint network problem (8.1): cvxpy with ECOS.

The same formulation as :mod:`morphcore.reference` (the SOCP (5.2) in the ratio
x = L / a, rotated cones eta x >= 1), with one variable per mesh edge, the
multiplicity c_e (2 for a diagonal shared by two faces) in the objective and the
unit-length row, and two closure rows per face. It exists to cross-check
:func:`morphcore.network.newton_network`; cvxpy is imported here only.
"""

from __future__ import annotations

import numpy as np

from .errors import SolverError
from .reference import ECOS_TOL, OBJECTIVE_SCALE

__all__ = ["ecos_network_close"]


def ecos_network_close(a: np.ndarray, Q: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Solve one joint closing problem (8.1) with cvxpy + ECOS; returns lengths L (M,).

    ``a`` (M,) ideal lengths with sum c a = 1; ``Q`` (2F+1, M) the constraint
    matrix of :func:`morphcore.network.constraint_matrix` (last row: c);
    ``c`` (M,) multiplicities. Minimise 1/2 sum c_j a_j (x_j^2 - x_j - 1 + eta_j)
    subject to ||(2, x_j - eta_j)|| <= x_j + eta_j and Q (a x) = (0, ..., 0, 1).
    """
    import cvxpy as cp

    M = a.shape[0]
    w = M * a  # order-one weights, as in the single-curve reference
    x = cp.Variable(M)
    eta = cp.Variable(M)
    cw = c * w
    objective = 0.5 * OBJECTIVE_SCALE * (cw @ (cp.square(x) - x + eta) - cw.sum())
    cone = cp.SOC(x + eta, cp.vstack([2 * np.ones(M), x - eta]), axis=0)
    rhs = np.zeros(Q.shape[0])
    rhs[-1] = M
    problem = cp.Problem(cp.Minimize(objective), [cone, (Q * w) @ x == rhs])
    try:
        problem.solve(solver=cp.ECOS, abstol=ECOS_TOL, reltol=ECOS_TOL, feastol=ECOS_TOL, max_iters=200)
    except cp.error.SolverError as exc:
        raise SolverError(f"ECOS failed on the network problem: {exc}") from None
    if problem.status not in ("optimal", "optimal_inaccurate") or x.value is None:
        raise SolverError(f"ECOS did not find the closed network (status {problem.status})")
    return a * np.asarray(x.value)
