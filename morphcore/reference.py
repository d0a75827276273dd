"""Reference solver: the SOCP (5.2) through cvxpy with ECOS.

This is the textbook path of the paper (which used YALMIP and MOSEK), kept to
cross-check the dedicated Newton solver and for users who ask for it with
``--solver ecos``. cvxpy is imported here and nowhere else, so the rest of
regmorph does not pay its import time.

Scaling: written in the ratio x_j = L_j / a_j (x near 1) with the constraints and
objective multiplied by n, so every coefficient is of order one. The raw
formulation in L (entries near 1/n) makes ECOS fail at n of a few thousand.
"""

from __future__ import annotations

import numpy as np

from .errors import SolverError

__all__ = ["ecos_close", "ECOS_TOL"]

#: ECOS's absolute, relative and feasibility tolerances.
ECOS_TOL = 1e-10
#: The objective is multiplied by this so that ECOS's duality-gap test, which
#: bounds the error in x only by about sqrt(gap), stops near 1e-7 relative.
OBJECTIVE_SCALE = 1e3


def ecos_close(a: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Solve one closing problem (5.2) with cvxpy + ECOS; returns the lengths L.

    The problem is built anew for each call, as the paper does per frame.
    Minimise 1/2 sum a_j (x_j^2 - x_j - 1 + eta_j) subject to the rotated cone
    eta_j x_j >= 1 (as ||(2, x_j - eta_j)|| <= x_j + eta_j), closure and unit length.
    """
    import cvxpy as cp

    n = a.shape[0]
    w = n * a  # order-one weights
    x = cp.Variable(n)
    eta = cp.Variable(n)
    objective = 0.5 * OBJECTIVE_SCALE * (w @ (cp.square(x) - x + eta) - w.sum())
    cone = cp.SOC(x + eta, cp.vstack([2 * np.ones(n), x - eta]), axis=0)
    constraints = [
        cone,
        (w * np.cos(phi)) @ x == 0,
        (w * np.sin(phi)) @ x == 0,
        w @ x == n,
    ]
    problem = cp.Problem(cp.Minimize(objective), constraints)
    try:
        problem.solve(
            solver=cp.ECOS, abstol=ECOS_TOL, reltol=ECOS_TOL, feastol=ECOS_TOL, max_iters=200
        )
    except cp.error.SolverError as exc:
        raise SolverError(f"ECOS failed: {exc}") from None
    if problem.status not in ("optimal", "optimal_inaccurate") or x.value is None:
        raise SolverError(f"ECOS did not find the closed polygon (status {problem.status})")
    return a * np.asarray(x.value)
