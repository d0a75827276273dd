"""The closing projection (5.1): the closed polygon nearest to the ideal one.

Given ideal unit edge lengths a_j = Lbar_j > 0 and ideal edge angles phi_j, find

    minimise   sum_j f(L_j; a_j),   f(L; a) = 1/2 (L^2/a - L - a + a^2/L)
    subject to sum_j L_j e^{i phi_j} = 0   (the polygon closes)
               sum_j L_j = 1               (unit perimeter).

The dedicated solver works in the ratio x_j = L_j / a_j, where f(L; a) =
a g(x) with g(x) = 1/2 (x^2 - x - 1 + 1/x): every unknown is near 1 whatever n is,
so one tolerance fits every problem size. It is an infeasible-start Newton method
on the KKT system

    a_j (g'(x_j) + q_j . v) = 0,      sum_j a_j x_j q_j = b,

with q_j = (cos phi_j, sin phi_j, 1) and b = (0, 0, 1). The Hessian of the
objective is diagonal, h_j = a_j g''(x_j), so each Newton step needs only the 3x3
Schur complement S = sum_j (a_j / g''_j) q_j q_j^T: O(n) work per iteration.
All frames of a morph are solved together as one batch (leading axis = frame),
in chunks small enough for the working arrays to stay in cache.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError
from .ladder import COLD, DUAL, NEWTON, climb, polygon_problem
from .newton import newton_iterate
from .tolerances import CLOSING_CHUNK_VALUES, KKT_TOL, MAX_NEWTON_ITER, TIME_STEP_TOL

__all__ = [
    "KKT_TOL",
    "MAX_NEWTON_ITER",
    "ClosingResult",
    "close_lengths",
    "newton_close",
    "close_interpolated",
    "interpolated_chunks",
    "ClosedChunk",
    "climb_chunk",
]

#: With evenly spaced times, directions are rotated chunk to chunk and recomputed
#: exactly every this many chunks (rounding grows by ~1e-16 per rotation).
_REANCHOR = 16


def _rowdot(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Row-wise dot products of two (m, n) arrays.

    einsum rather than np.vecdot: vecdot calls BLAS ddot, which OpenBLAS runs
    on several threads above 10 000 entries; on a loaded machine the threads'
    start-up and spin-waiting cost more than the sums (seconds per morph).
    """
    return np.einsum("ij,ij->i", x, y)


@dataclass(frozen=True)
class ClosingResult:
    """Solution of a batch of closing problems.

    Attributes
    ----------
    lengths : (T, n) array
        Closed unit edge lengths L (sum 1 per frame).
    iterations : (T,) int array
        Newton iterations each frame needed (0 for a frame already optimal).
    residual : (T,) array
        Final relative KKT residual of each frame.
    multipliers : (T, 3) array
        Lagrange multipliers v, useful to warm-start a neighbouring problem.
    edges : (T, n, 2) array or None
        Edge vectors L_j (cos phi_j, sin phi_j), when asked for.
    rungs : (T,) int array or None
        The rung of the fallback ladder that closed each frame
        (:data:`morphcore.ladder.RUNGS`).
    fallback : tuple of dict
        The frames ECOS closed (:mod:`morphcore.ladder`).
    """

    lengths: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    multipliers: np.ndarray
    edges: np.ndarray | None = None
    rungs: np.ndarray | None = None
    fallback: tuple = ()


def close_lengths(ideal_lengths, angles, *, solver: str = "newton") -> np.ndarray:
    """Close polygons: the lengths L solving (5.1) for ideal lengths and angles.

    Parameters
    ----------
    ideal_lengths : (n,) or (T, n) array_like
        Ideal edge lengths, all > 0. They are scaled to sum to one per frame.
    angles : same shape as ``ideal_lengths``
        Ideal edge angles phi (radians).
    solver : {"newton", "ecos"}
        The dedicated batched Newton solver, or the cvxpy + ECOS SOCP reference.

    Returns
    -------
    lengths : array of the input's shape
        Strictly positive lengths summing to one, with sum L e^{i phi} = 0.

    Raises
    ------
    SolverError
        If a frame does not converge (the problem is infeasible or degenerate).

    Examples
    --------
    A rectangle's edges already close; a square's directions with unequal
    ideal lengths close with opposite sides made equal:

    >>> close_lengths([0.3, 0.2, 0.3, 0.2], np.pi / 2 * np.arange(4)).round(6).tolist()
    [0.3, 0.2, 0.3, 0.2]
    >>> close_lengths([0.4, 0.2, 0.2, 0.2], np.pi / 2 * np.arange(4)).round(6).tolist()
    [0.296005, 0.203995, 0.296005, 0.203995]
    """
    a = np.asarray(ideal_lengths, dtype=np.float64)
    phi = np.asarray(angles, dtype=np.float64)
    if a.shape != phi.shape or a.ndim not in (1, 2):
        raise InputError(
            f"ideal lengths and angles should both have shape (n,) or (T, n), "
            f"not {a.shape} and {phi.shape}"
        )
    single = a.ndim == 1
    a2 = a[None, :] if single else a
    phi2 = phi[None, :] if single else phi
    if a2.shape[1] < 3:
        raise InputError(f"a polygon needs at least 3 edges, not {a2.shape[1]}")
    if not (np.all(np.isfinite(a2)) and np.all(np.isfinite(phi2))):
        raise InputError("ideal lengths and angles must be finite numbers")
    if np.any(a2 <= 0):
        raise InputError("ideal lengths must all be positive")
    a2 = a2 / a2.sum(axis=1, keepdims=True)
    if solver == "newton":
        L = newton_close(a2, phi2).lengths
    elif solver == "ecos":
        from .reference import ecos_close  # cvxpy is imported only here

        L = np.stack([ecos_close(a2[f], phi2[f]) for f in range(a2.shape[0])])
    else:
        raise InputError(f"{solver!r} is not a valid solver, must be one of 'newton', 'ecos'")
    return L[0] if single else L


def newton_close(
    a: np.ndarray,
    phi: np.ndarray,
    *,
    x0: np.ndarray | None = None,
    v0: np.ndarray | None = None,
    tol: float = KKT_TOL,
    max_iter: int = MAX_NEWTON_ITER,
    times: np.ndarray | None = None,
    warm_start: bool = True,
) -> ClosingResult:
    """Solve a batch of closing problems by infeasible-start Newton (see module doc).

    ``a`` (T, n) must be positive with rows summing to one; ``phi`` (T, n).
    ``x0``/``v0`` optionally start the first chunk (ratios L/a and multipliers).
    With ``warm_start`` each later chunk starts from the last solution of the
    chunk before it (the solution is smooth in t, Lemma 5.2); otherwise every
    frame starts at the ideal curve x = 1, v = 0. Frames Newton leaves
    unconverged climb the fallback ladder (:mod:`morphcore.ladder`); ``times``
    only serves its messages. Raises :class:`SolverError` naming a frame no
    rung closes.
    """
    T, n = a.shape
    L = np.empty_like(a)
    iters = np.zeros(T, dtype=np.int64)
    resid = np.zeros(T)
    mult = np.zeros((T, 3))
    rungs = np.zeros(T, dtype=np.int8)
    fallback = []
    chunk = max(1, min(T, CLOSING_CHUNK_VALUES // n))
    work = _Chunk(chunk, n)
    x_start, v_start = x0, v0
    for lo in range(0, T, chunk):
        hi = min(T, lo + chunk)
        m = work.load(a[lo:hi], phi[lo:hi])
        x, v, it, r = _newton_chunk(work, m, x_start, v_start, tol, max_iter)
        np.multiply(a[lo:hi], x, out=L[lo:hi])
        fallback += climb(lambda f: polygon_problem(work.a[f], work.c[f], work.s[f]), L[lo:hi], r, it,
                          rungs[lo:hi], None if times is None else times[lo:hi], multipliers=v, tol=tol,
                          first=lo)
        iters[lo:hi] = it
        resid[lo:hi] = r
        mult[lo:hi] = v
        if warm_start:  # from the last frame's solution, whichever rung found it
            x_start = L[hi - 1] / a[hi - 1] if rungs[hi - 1] >= DUAL else x[-1].copy()
            v_start = v[-1]
    return ClosingResult(L, iters, resid, mult, rungs=rungs, fallback=tuple(fallback))


def close_interpolated(
    L0: np.ndarray,
    L1: np.ndarray,
    phi0: np.ndarray,
    phi1: np.ndarray,
    times: np.ndarray,
    *,
    warm_start: bool = True,
    edges: bool = False,
    tol: float = KKT_TOL,
    max_iter: int = MAX_NEWTON_ITER,
) -> ClosingResult:
    """Close the ideal curves of a two-curve morph at every time in ``times``.

    The ideal curve at t has lengths (1-t) L0 + t L1 and angles
    (1-t) phi0 + t phi1 (Algorithm 1). Frames are grouped in chunks that stride
    through time: chunk k holds frames k, k+K, k+2K, ... so that each frame of
    chunk k+1 is the time neighbour of one frame of chunk k. With
    ``warm_start`` every chunk after the second starts from an extrapolation of
    the two chunks before it (x0 = x_{k-1}^2 / x_{k-2}, which stays positive;
    v0 = 2 v_{k-1} - v_{k-2}). When the times are evenly spaced the directions of
    chunk k+1 are those of chunk k rotated by dt (phi1 - phi0): one complex
    multiplication instead of a cosine and a sine per entry, re-anchored
    exactly every few chunks. With ``edges`` the result carries the edge
    vectors, computed from the directions already at hand. Frames Newton
    leaves unconverged climb the fallback ladder (:func:`climb_chunk`).
    """
    times = np.asarray(times, dtype=np.float64)
    T = times.shape[0]
    n = L0.shape[0]
    L = np.empty((T, n))
    iters = np.zeros(T, dtype=np.int64)
    resid = np.zeros(T)
    mult = np.zeros((T, 3))
    E = np.empty((T, n, 2)) if edges else None
    rungs = np.zeros(T, dtype=np.int8)
    fallback = []
    for ch in interpolated_chunks(L0, L1, phi0, phi1, times, warm_start=warm_start,
                                  tol=tol, max_iter=max_iter):
        idx = ch.index
        fallback += climb_chunk(ch, times[idx], tol=tol)
        L[idx] = ch.lengths
        if edges:
            E[idx, :, 0] = ch.lengths * ch.cos
            E[idx, :, 1] = ch.lengths * ch.sin
        iters[idx] = ch.iterations
        resid[idx] = ch.residual
        mult[idx] = ch.multipliers
        rungs[idx] = ch.rungs
    fallback.sort(key=lambda rec: rec["t"])
    return ClosingResult(L, iters, resid, mult, E, rungs, tuple(fallback))


@dataclass(frozen=True)
class ClosedChunk:
    """One chunk of closed frames from :func:`interpolated_chunks`.

    ``index`` (m,) frame numbers; ``lengths`` (m, n) closed unit lengths;
    ``cos``/``sin`` (m, n) edge directions; ``iterations``, ``residual`` (m,);
    ``multipliers`` (m, 3); ``ideal`` (m, n) the ideal unit lengths;
    ``rungs`` (m,) the ladder rung each frame reached (:mod:`morphcore.ladder`).
    A frame whose ``residual`` is above the tolerance did not converge (its
    lengths are not a solution: :func:`climb_chunk` closes it). ``cos``,
    ``sin`` and ``ideal`` are views into reused working arrays: valid only
    until the next chunk is produced.
    """

    index: np.ndarray
    lengths: np.ndarray
    cos: np.ndarray
    sin: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    multipliers: np.ndarray
    ideal: np.ndarray
    rungs: np.ndarray


def climb_chunk(ch: ClosedChunk, times=None, *, tol: float = KKT_TOL) -> list[dict]:
    """The fallback ladder (:func:`morphcore.ladder.climb`) on a chunk's
    unconverged frames, in place; returns the ECOS records."""
    return climb(lambda f: polygon_problem(ch.ideal[f], ch.cos[f], ch.sin[f]), ch.lengths, ch.residual,
                 ch.iterations, ch.rungs, times, multipliers=ch.multipliers, tol=tol)


def interpolated_chunks(L0, L1, phi0, phi1, times, *, warm_start: bool = True,
                        tol: float = KKT_TOL, max_iter: int = MAX_NEWTON_ITER):
    """Generator behind :func:`close_interpolated`: yields a :class:`ClosedChunk`
    per chunk of frames (chunk k = frames k, k+K, ...), so that a caller can
    rebuild and place each chunk while its arrays are still in cache.

    Frames are solved by the primal-dual Newton method from the warm start
    and again from the ideal curve where that fails (rungs 0 and 1 of
    :mod:`morphcore.ladder`); frames still unconverged are yielded with their
    residual above ``tol``, for the caller to finish with :func:`climb_chunk`.
    """
    times = np.asarray(times, dtype=np.float64)
    T = times.shape[0]
    n = L0.shape[0]
    if T == 0:
        return
    m = max(1, min(T, CLOSING_CHUNK_VALUES // n))
    K = -(-T // m)  # number of chunks
    d = phi1 - phi0
    dL = L1 - L0
    steps = np.diff(times)
    uniform = T > 1 and np.all(np.abs(steps - steps[0]) <= TIME_STEP_TOL * max(1.0, abs(steps[0])))
    if uniform:
        cos_step, sin_step = np.cos(steps[0] * d), np.sin(steps[0] * d)
    work = _Chunk(m, n)
    a = np.empty((m, n))
    prev = prev2 = None  # (x, v) of the last two chunks
    rows_prev = 0
    for k in range(K):
        idx = np.arange(k, T, K)[:m]
        rows = idx.size
        tk = times[idx][:, None]
        ak = a[:rows]
        np.multiply(dL, tk, out=ak)
        ak += L0
        ak /= ak.sum(axis=1, keepdims=True)
        work.a = ak
        if uniform and k % _REANCHOR and rows <= rows_prev:
            work.rotate(rows, cos_step, sin_step)
        else:
            work.load(ak, phi0 + tk * d)
        rows_prev = rows
        x0 = v0 = None
        if warm_start and prev is not None:
            if prev2 is None:
                x0, v0 = prev[0][:rows], prev[1][:rows]
            else:
                x0 = prev[0][:rows] * (prev[0][:rows] / prev2[0][:rows])
                v0 = 2.0 * prev[1][:rows] - prev2[1][:rows]
        x, v, it, r = _newton_chunk(work, rows, x0, v0, tol, max_iter)
        rungs = np.full(rows, NEWTON, dtype=np.int8)
        if x0 is not None and np.any(~(r <= tol)):
            # A poor extrapolation: retry the chunk from the ideal curve.
            x, v, it2, r = _newton_chunk(work, rows, None, None, tol, max_iter)
            it = it + it2
            rungs[:] = COLD
        yield ClosedChunk(idx, ak * x, work.c[:rows], work.s[:rows], it, r, v, ak, rungs)
        prev2, prev = prev, (x.copy(), v)


class _Chunk:
    """Preallocated working arrays for one chunk of frames.

    Every n-sized array of the iteration lives here and is reused in place:
    allocating fresh arrays each iteration costs more (page faults) than the
    arithmetic itself at the sizes the solver sees.
    """

    def __init__(self, m: int, n: int) -> None:
        shape = (m, n)
        for name in ("c", "s", "cc", "cs", "ss", "x", "xt", "inv", "inv2", "rho", "tmp",
                     "gpp", "h", "dx"):
            setattr(self, name, np.empty(shape))

    def load(self, a, phi=None, cos=None, sin=None):
        """Set the problem: lengths a and directions (from phi, or given cos/sin)."""
        m = a.shape[0]
        self.a = a
        c, s = self.c[:m], self.s[:m]
        if cos is None:
            np.cos(phi, out=c)
            np.sin(phi, out=s)
        else:
            c[...] = cos
            s[...] = sin
        np.multiply(c, c, out=self.cc[:m])
        np.multiply(c, s, out=self.cs[:m])
        np.multiply(s, s, out=self.ss[:m])
        return m

    def rotate(self, m: int, cos_step: np.ndarray, sin_step: np.ndarray) -> None:
        """Advance every direction by the same angle step: (c, s) <- R(step) (c, s)."""
        c, s, tmp = self.c[:m], self.s[:m], self.tmp[:m]
        np.multiply(s, sin_step, out=tmp)
        np.multiply(c, sin_step, out=self.cs[:m])  # cs as scratch, refilled below
        c *= cos_step
        c -= tmp
        s *= cos_step
        s += self.cs[:m]
        np.multiply(c, c, out=self.cc[:m])
        np.multiply(c, s, out=self.cs[:m])
        np.multiply(s, s, out=self.ss[:m])

    def residual(self, m: int, x: np.ndarray, v: np.ndarray):
        """Fill inv, inv2, rho at (x, v); return (dual norm, primal residual (m, 3))."""
        a, c, s = self.a, self.c[:m], self.s[:m]
        tmp, rho, inv, inv2 = self.tmp[:m], self.rho[:m], self.inv[:m], self.inv2[:m]
        np.divide(1.0, x, out=inv)
        np.multiply(inv, inv, out=inv2)
        # rho_j = g'(x_j) + q_j . v, with g'(x) = x - 1/2 - 1/(2 x^2)
        np.multiply(inv2, -0.5, out=rho)
        rho += x
        rho += (v[:, 2] - 0.5)[:, None]
        np.multiply(c, v[:, 0:1], out=tmp)
        rho += tmp
        np.multiply(s, v[:, 1:2], out=tmp)
        rho += tmp
        np.multiply(a, x, out=tmp)
        rp = np.empty((m, 3))
        rp[:, 0] = _rowdot(tmp, c)
        rp[:, 1] = _rowdot(tmp, s)
        rp[:, 2] = tmp.sum(axis=1) - 1.0
        np.multiply(rho, rho, out=tmp)
        dual = np.sqrt(_rowdot(a, tmp))
        return dual, rp


    def kkt(self, x: np.ndarray, v: np.ndarray):
        """Relative KKT residual and norm of the ``self.m`` frames at (x, v) (see morphcore.newton)."""
        dual, self.rp = self.residual(self.m, x, v)
        return _relative(dual, self.rp, v)

    def direction(self, x: np.ndarray, v: np.ndarray):
        """The Newton step at the point of the last :meth:`kkt` call, through the 3x3 Schur complement."""
        m, a = self.m, self.a
        c, s, cc, cs, ss = self.c[:m], self.s[:m], self.cc[:m], self.cs[:m], self.ss[:m]
        inv, inv2, rho, tmp = self.inv[:m], self.inv2[:m], self.rho[:m], self.tmp[:m]
        gpp, h, dx = self.gpp[:m], self.h[:m], self.dx[:m]
        # g''(x) = 1 + 1/x^3 and h = a / g''
        np.multiply(inv2, inv, out=gpp)
        gpp += 1.0
        np.divide(a, gpp, out=h)
        S = np.empty((m, 3, 3))
        S[:, 0, 0] = _rowdot(h, cc)
        S[:, 0, 1] = S[:, 1, 0] = _rowdot(h, cs)
        S[:, 0, 2] = S[:, 2, 0] = _rowdot(h, c)
        S[:, 1, 1] = _rowdot(h, ss)
        S[:, 1, 2] = S[:, 2, 1] = _rowdot(h, s)
        S[:, 2, 2] = h.sum(axis=1)
        np.multiply(h, rho, out=tmp)
        rhs = self.rp.copy()
        rhs[:, 0] -= _rowdot(tmp, c)
        rhs[:, 1] -= _rowdot(tmp, s)
        rhs[:, 2] -= tmp.sum(axis=1)
        dv = np.linalg.solve(S, rhs[:, :, None])[:, :, 0]
        # dx = -(rho + q . dv) / g''
        np.multiply(c, dv[:, 0:1], out=dx)
        np.multiply(s, dv[:, 1:2], out=tmp)
        dx += tmp
        dx += dv[:, 2:3]
        dx += rho
        np.divide(dx, gpp, out=dx)
        np.negative(dx, out=dx)
        return dx, dv


def _relative(dual, rp, v):
    """Relative KKT residual (dual part scaled by the multipliers' size) and the norm."""
    primal = np.sqrt(np.einsum("ij,ij->i", rp, rp))
    return np.maximum(dual / (1.0 + np.abs(v).sum(axis=1)), primal), np.hypot(dual, primal)


def _newton_chunk(w: _Chunk, m: int, x0, v0, tol, max_iter):
    """Newton iterations (:func:`morphcore.newton.newton_iterate`) on the chunk loaded in ``w``.

    Returns (x, v, iterations, relative residual); ``x`` is a view into ``w``.
    """
    x = w.x[:m]
    if x0 is None:
        x.fill(1.0)
    else:
        x[...] = x0
    v = np.zeros((m, 3)) if v0 is None else np.array(np.broadcast_to(v0, (m, 3)), dtype=np.float64)
    w.m = m
    return newton_iterate(w, x, v, tol=tol, max_iter=max_iter, xt=w.xt[:m], ratio=w.tmp[:m])
