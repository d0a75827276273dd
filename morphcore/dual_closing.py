"""A globally convergent solver for one closing problem: Newton on the dual.

The primal-dual Newton method of :mod:`morphcore.newton` is fast but, like any
infeasible-start method globalised on a residual norm, it can stall when the
closed lengths are far from the ideal ones (a needle-thin triangle whose ideal
edges are nowhere near closing). This module is the robust rung after it on
the fallback ladder (:mod:`morphcore.ladder`), for polygons (5.1) and
networks (8.1) alike.

Both minimise sum_j c_j a_j g(x_j), g(x) = 1/2 (x^2 - x - 1 + 1/x), in the
ratios x = L / a, subject to Q (a x) = b with b = (0, ..., 0, 1): for a
polygon Q has the three rows cos phi, sin phi, 1 and c = 1; for a network of F
faces the 2F + 1 rows of :func:`morphcore.network.constraint_matrix` and c the
multiplicities. The objective is separable and the constraints are few, so the
dual is a smooth concave function of the R multipliers v. With u = Q^T v,

    d(v) = sum_j c_j a_j h(u_j / c_j) - b . v,     h(u) = min_{x > 0} g(x) + x u.

The inner minimiser x(u) is the one positive root of g'(x) + u = 0, that is
2 x^3 + (2u - 1) x^2 - 1 = 0, found per edge by Newton's method from a point
left of the root: g' + u is increasing and concave, so those iterates rise
monotonically to the root without overshooting. Then

    grad d = Q (a x) - b                          (the primal closure residual),
    hess d = -Q diag(a / (c g''(x))) Q^T,

and Newton's method on d with a backtracking line search on d itself converges
from any start whenever the primal problem is strictly feasible (turning number
not 0, Theorem 5.1): d is then bounded above and strictly concave.
"""

from __future__ import annotations

import numpy as np

from dataclasses import dataclass

from .errors import SolverError
from .tolerances import ARMIJO, DUAL_MAX_ITER, DUAL_POLISH_BELOW, KKT_TOL, MIN_STEP

__all__ = ["DualClosing", "dual_close", "onto_constraints"]

#: Inner per-edge Newton iterations allowed for x(u) (quadratic from the left:
#: a few dozen at most; the cap only guards against NaN input).
_INNER_MAX_ITER = 100
#: The inner iteration stops when a step moves x by less than this, relative
#: (a few units in the last place).
_INNER_STEP = 1e-15


@dataclass(frozen=True)
class DualClosing:
    """Result of :func:`dual_close`: lengths ``L`` (M,), ``iterations``, the
    closure ``residual`` |Q L - b| and the multipliers ``v`` (R,)."""

    L: np.ndarray
    iterations: int
    residual: float
    v: np.ndarray


def _x_of_u(u: np.ndarray) -> np.ndarray:
    """The positive root x of x - 1/2 - 1/(2 x^2) + u = 0, for every entry of u."""
    # Start left of the root: at x = 1/sqrt(2(|u| + 2)) <= 1/2 the function is
    # <= x - 5/2 < 0; and x = 1/2 - u is also left of it when positive.
    x = np.maximum(1.0 / np.sqrt(2.0 * (np.abs(u) + 2.0)), 0.5 - u)
    for _ in range(_INNER_MAX_ITER):
        inv = 1.0 / x
        inv2 = inv * inv
        F = x - 0.5 - 0.5 * inv2 + u
        step = F / (1.0 + inv2 * inv)
        x = x - step
        if np.all(np.abs(step) <= _INNER_STEP * x):
            break
    return x


def onto_constraints(L: np.ndarray, Q: np.ndarray, b: np.ndarray) -> np.ndarray:
    """L - W Q^T (Q W Q^T)^{-1} (Q L - b) with W = diag(L^2): the nearest point
    of the linear constraints Q L = b in the relative metric.

    Each L_j moves relative to itself only by about the constraint error, so
    lengths accurate to a solver's tolerance land exactly on the constraints.
    Raises ``numpy.linalg.LinAlgError`` for degenerate directions.
    """
    W = L * L
    M = (Q * W) @ Q.T
    return L - W * (Q.T @ np.linalg.solve(M, Q @ L - b))


def _polished(L: np.ndarray, Q: np.ndarray, b: np.ndarray, resid: float, tol: float, it: int,
              v: np.ndarray) -> DualClosing | None:
    """Finish a stalled iteration by one correction onto the constraints, if close enough.

    When Newton has stopped gaining, rounding in u = q . v (|v| can be large
    when lengths differ by orders of magnitude) can leave a floor just above
    tol. Below DUAL_POLISH_BELOW one correction onto the linear constraints,
    weighted by L^2, removes it while moving each length relative to itself by
    ~resid. Returns None when that does not reach ``tol`` with positive lengths.
    """
    if resid > DUAL_POLISH_BELOW:
        return None
    L = onto_constraints(L, Q, b)
    r = float(np.linalg.norm(Q @ L - b))
    return DualClosing(L, it, r, v) if np.all(L > 0) and r <= tol else None


def _g(x: np.ndarray) -> np.ndarray:
    return 0.5 * (x * x - x - 1.0 + 1.0 / x)


def dual_close(a: np.ndarray, phi: np.ndarray | None = None, *, cos=None, sin=None, Q=None, c=None,
               tol: float = KKT_TOL, v0: np.ndarray | None = None, max_iter: int = DUAL_MAX_ITER) -> DualClosing:
    """Close one polygon: ideal lengths ``a`` (sum 1) and angles ``phi``, shape (n,).

    The directions may be given as ``cos``/``sin`` arrays instead of ``phi``,
    or the whole constraint matrix as ``Q`` (R, M) with multiplicities ``c``
    (M,) (default 1): a network's (8.1), ``a`` then summing to 1 weighted by c.
    The result's ``residual`` is the closure error |Q L - b| (the dual
    residual is zero by construction up to the inner solve's rounding).
    Raises :class:`SolverError` if it does not reach ``tol``, or when the line
    search finds no acceptable step (the iterate is never moved by a failed one).

    Examples
    --------
    >>> import numpy as np
    >>> r = dual_close(np.array([0.4, 0.2, 0.2, 0.2]), np.pi / 2 * np.arange(4))
    >>> bool(abs(r.L[0] - r.L[2]) < 1e-13 and r.residual < 1e-12)
    True
    """
    if Q is None:
        cs = np.cos(phi) if cos is None else cos
        Q = np.vstack([cs, np.sin(phi) if sin is None else sin, np.ones_like(cs)])  # (3, n)
    c = np.ones(Q.shape[1]) if c is None else np.asarray(c, dtype=np.float64)
    b = np.zeros(Q.shape[0])
    b[-1] = 1.0
    v = np.zeros(Q.shape[0]) if v0 is None else np.asarray(v0, dtype=np.float64).copy()

    def evaluate(v):
        u = v @ Q
        x = _x_of_u(u / c)
        value = float(a @ (c * _g(x) + x * u) - b @ v)
        return x, value

    x, value = evaluate(v)
    prev = np.inf
    for it in range(max_iter + 1):
        grad = Q @ (a * x) - b
        resid = float(np.sqrt(grad @ grad))
        if resid <= tol:
            return DualClosing(a * x, it, resid, v)
        stalled = resid > 0.5 * prev or it == max_iter
        prev = resid
        if stalled and (done := _polished(a * x, Q, b, resid, tol, it, v)) is not None:
            return done
        if it == max_iter:
            break
        inv = 1.0 / x
        h = a / (c * (1.0 + inv * inv * inv))
        S = (Q * h) @ Q.T
        try:
            dv = np.linalg.solve(S, grad)
        except np.linalg.LinAlgError:
            break
        slope = float(grad @ dv)  # > 0: an ascent direction
        alpha = 1.0
        while alpha >= MIN_STEP:
            x_t, value_t = evaluate(v + alpha * dv)
            if value_t >= value + ARMIJO * alpha * slope:
                break
            # Near the optimum the gain in d drowns in its rounding; a step that
            # halves the closure residual is then the better test.
            g_t = Q @ (a * x_t) - b
            if alpha == 1.0 and float(np.sqrt(g_t @ g_t)) <= 0.5 * resid:
                break
            alpha *= 0.5
        else:  # no acceptable step: never take a failing one
            if (done := _polished(a * x, Q, b, resid, tol, it, v)) is not None:
                return done
            break
        v = v + alpha * dv
        x, value = x_t, value_t
    raise SolverError(
        f"the dual closing solver did not converge: closure residual {resid:.3g} "
        f"after {it} iterations (tolerance {tol:g})"
    )
