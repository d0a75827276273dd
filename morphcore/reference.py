"""Reference solver: the SOCP (5.2) through cvxpy with ECOS.

This is the textbook path of the paper (which used YALMIP and MOSEK), kept to
cross-check the dedicated Newton solver and for users who ask for it with
``--solver ecos``. cvxpy is imported here and nowhere else, so the rest of
regmorph does not pay its import time.

Scaling. ECOS stops on a duality gap relative to its objective, and the error
in the solution is only about the square root of the gap, so the formulation
matters (the raw one in L, entries near 1/n, fails outright at n of a few
thousand). Here the unknowns are the deviations y = L/a - 1 and
zeta = eta - 1 of the ratio and of its reciprocal slack, both near 0; the
constraints and objective are multiplied by n so every coefficient is of order
one; and the constant part of the objective is dropped, so the objective ECOS
sees is itself near 0 at the optimum and its relative gap test bites:

    minimise   1/2 sum_j w_j (y_j^2 + y_j + zeta_j)          (w = n a)
    subject to (1 + y_j)(1 + zeta_j) >= 1                    (5.2b, rotated cone)
               sum_j w_j (1 + y_j) e^{i phi_j} = 0,  sum_j w_j y_j = 0.
"""

from __future__ import annotations

import warnings

import numpy as np

from .errors import SolverError

__all__ = ["ecos_close", "ECOS_TOL", "OBJECTIVE_SCALE"]

#: ECOS's absolute, relative and feasibility tolerances.
ECOS_TOL = 1e-10
#: The objective is multiplied by this so the absolute gap test is tight too.
OBJECTIVE_SCALE = 1e3


def ecos_close(a: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Solve one closing problem (5.2) with cvxpy + ECOS; returns the lengths L.

    The problem is built anew for each call, as the paper does per frame.
    ``a`` are the ideal lengths (summing to one), ``phi`` the ideal angles.
    """
    import cvxpy as cp

    n = a.shape[0]
    w = n * a  # order-one weights
    wc = w * np.cos(phi)
    ws = w * np.sin(phi)
    y = cp.Variable(n)
    zeta = cp.Variable(n)
    objective = 0.5 * OBJECTIVE_SCALE * (w @ (cp.square(y) + y + zeta))
    # eta x >= 1 as the second-order cone ||(2, x - eta)|| <= x + eta.
    cone = cp.SOC(2 + y + zeta, cp.vstack([2 * np.ones(n), y - zeta]), axis=0)
    constraints = [cone, wc @ y == -wc.sum(), ws @ y == -ws.sum(), w @ y == 0]
    problem = cp.Problem(cp.Minimize(objective), constraints)
    # "optimal_inaccurate" is judged by the status check below, not printed.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        try:
            problem.solve(solver=cp.ECOS, abstol=ECOS_TOL, reltol=ECOS_TOL, feastol=ECOS_TOL,
                          max_iters=200)
        except cp.error.SolverError as exc:
            raise SolverError(f"ECOS failed: {exc}") from None
    if problem.status not in ("optimal", "optimal_inaccurate") or y.value is None:
        raise SolverError(f"ECOS did not find the closed polygon (status {problem.status})")
    return a * (1.0 + np.asarray(y.value))
