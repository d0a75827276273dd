"""The one infeasible-start Newton iteration behind every closing (5.1) and (8.1).

Both closings minimise a separable objective sum_e c_e a_e g(x_e) in the ratios
x = L / a under linear constraints Q (a x) = b, with
g(x) = 1/2 (x^2 - x - 1 + 1/x). Their KKT residual is

    rho_e = c_e g'(x_e) + (Q^T v)_e  (dual),      Q (a x) - b  (primal),

and a Newton step needs only the Schur complement of the diagonal Hessian.
What differs is the constraint matrix: three rows for a polygon
(:mod:`morphcore.closing`, structured and cache-friendly), 2F + 1 for a network
of F faces (:mod:`morphcore.network`, dense). A *problem* object supplies the
two operations; this module owns the iteration, for a batch of frames at once:

- ``problem.kkt(x, v) -> (rel, norm)``: the relative KKT residual per frame
  (the dual part scaled by 1 + |v|_1, the primal part as it is) and the
  residual's norm, leaving whatever :meth:`direction` needs at (x, v);
- ``problem.direction(x, v) -> (dx, dv)``: the Newton step at the point of
  the last ``kkt`` call (raises ``numpy.linalg.LinAlgError`` when singular).

Globalisation: the step is cut to keep every x > 0 (fraction to the boundary,
:data:`~morphcore.tolerances.FRACTION_TO_BOUNDARY`), then halved until the
residual norm decreases by Armijo's rule (:data:`~morphcore.tolerances.ARMIJO`).
A frame whose step must shrink below :data:`~morphcore.tolerances.MIN_STEP`
stays where it is and stops: it is reported unconverged (for the next rung of
the fallback ladder), never moved by a step that failed the test.
"""

from __future__ import annotations

import numpy as np

from .tolerances import ARMIJO, FRACTION_TO_BOUNDARY, MIN_STEP

__all__ = ["newton_iterate", "boundary_step"]


def boundary_step(x: np.ndarray, dx: np.ndarray, ratio: np.ndarray | None = None) -> np.ndarray:
    """Largest step in (0, 1] per frame keeping x + alpha dx > 0, times FRACTION_TO_BOUNDARY.

    ``ratio`` optionally is a scratch array of x's shape for dx / x.

    >>> boundary_step(np.array([[1.0, 1.0]]), np.array([[-2.0, 1.0]])).tolist()
    [0.4975]
    """
    ratio = np.divide(dx, x, out=ratio)
    worst = ratio.min(axis=1)
    with np.errstate(divide="ignore"):
        return np.where(worst < 0, np.minimum(1.0, -FRACTION_TO_BOUNDARY / worst), 1.0)


def newton_iterate(problem, x: np.ndarray, v: np.ndarray, *, tol: float, max_iter: int,
                   xt: np.ndarray | None = None, ratio: np.ndarray | None = None):
    """Newton iterations on ``problem`` from (x, v), all frames of the batch together.

    Parameters
    ----------
    problem
        Supplies ``kkt`` and ``direction`` (see the module docstring).
    x : (m, N) array
        Starting ratios, all > 0; updated in place or swapped with ``xt``.
    v : (m, R) array
        Starting multipliers.
    tol : float
        Frames stop at a relative KKT residual <= tol.
    max_iter : int
    xt, ratio : (m, N) arrays, optional
        Scratch arrays (trial point, dx / x), to avoid allocating per iteration.

    Returns
    -------
    (x, v, iterations (m,), relative residual (m,))
        ``x`` may be the array passed as ``xt``.
    """
    m = x.shape[0]
    xt = np.empty_like(x) if xt is None else xt
    iters = np.zeros(m, dtype=np.int64)
    stalled = np.zeros(m, dtype=bool)
    rel, norm = problem.kkt(x, v)
    for _ in range(max_iter):
        todo = (rel > tol) & ~stalled
        if not np.any(todo):
            break
        iters += todo
        try:
            dx, dv = problem.direction(x, v)
        except np.linalg.LinAlgError:
            break  # a singular Schur complement: the angles do not span the plane
        alpha = boundary_step(x, dx, ratio)
        alpha[~todo] = 0.0
        while True:
            np.multiply(dx, alpha[:, None], out=xt)
            xt += x
            vt = v + alpha[:, None] * dv
            rel_t, norm_t = problem.kkt(xt, vt)
            fail = todo & ~(norm_t <= (1.0 - ARMIJO * alpha) * norm)
            if not np.any(fail):
                break
            alpha[fail] *= 0.5
            give_up = fail & (alpha < MIN_STEP)
            if np.any(give_up):  # no acceptable step: stay, and leave it to the next rung
                alpha[give_up] = 0.0
                stalled |= give_up
                todo &= ~give_up
        x, xt = xt, x
        v, rel, norm = vt, rel_t, norm_t
    return x, v, iters, rel
