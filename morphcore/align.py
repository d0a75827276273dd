"""Cyclic start-shift search for corresponding closed polygons (SPEC 3, --align).

Both searches run in O(n log n) through FFT cross-correlation.

Angle criterion (the work of (5.6) extended over shifts delta)::

    cost(delta, k) = sum_j w_j (phi1_{j+delta} + 2 pi k - phi0_j)^2

with the wrap phi1_{j+n} = phi1_j + 2 pi tau1 (the edge angles of a closed
curve of turning number tau1 grow by 2 pi tau1 per lap). Writing
c = 2 pi tau1, g_m = phi1_m - (c/n) m (a periodic sequence) and
h_j = phi0_j - (c/n) j, the index m = (j + delta) mod n satisfies
j + delta - m = n [j + delta >= n], so

    phi1_{j+delta} (with wrap) = g_m + (c/n)(j + delta)

and the cost becomes sum_j w_j (g_{j+delta mod n} - h_j + beta)^2 with the scalar
beta = (c/n) delta + 2 pi k. Its three delta-dependent sums are circular
cross-correlations of (w, g^2), (w h, g) and (w, g); the best integer k for a
shift is the rounding of the unconstrained optimum (the cost is a convex
parabola in k).
"""

from __future__ import annotations

import numpy as np

from .errors import InputError
from .polygon import edge_angles, turning_numbers

__all__ = ["ALIGNMENTS", "best_cyclic_shift", "best_cyclic_shifts", "best_cyclic_shift_position", "shift_cost",
           "shift_costs", "start_shift"]

#: The ways to choose the target's start point (``--align``).
ALIGNMENTS = ("angle", "position", "none")

#: Candidates from the FFT ranking that are re-scored exactly (guards FFT rounding).
_RESCORE = 8


def _corr(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Circular cross-correlation r[d] = sum_j a_j b_{(j+d) mod n} (real inputs)."""
    n = len(a)
    return np.fft.irfft(np.conj(np.fft.rfft(a)) * np.fft.rfft(b), n)


def shift_cost(phi0, phi1, tau1: int, shift: int, k: int, w=None) -> float:
    """The angle cost of one (shift, k), computed directly in O(n)."""
    phi0, phi1, w = _pairs(phi0, phi1, w, "length n > 0")
    return float(_exact_costs(phi0[None], phi1[None], [tau1], np.array([[shift]]), np.array([[[k]]]), w)[0, 0, 0])


def _exact_costs(phi0: np.ndarray, phi1: np.ndarray, tau1: list, shifts: np.ndarray, ks: np.ndarray,
                 w: np.ndarray) -> np.ndarray:
    """sum_j w_j (phi1_{j+delta} + 2 pi k - phi0_j)^2 of every row of ``phi0`` and ``phi1``
    ((p, n), target turning numbers ``tau1``) at its shifts delta ``shifts`` (p, s), each
    with its values of k ``ks`` (p, s, c): (p, s, c), every one in one array operation."""
    n = phi0.shape[1]
    idx = np.arange(n) + shifts[:, :, None]
    wraps = idx // n  # how many laps past the end: each adds 2 pi tau1
    psi = np.take_along_axis(phi1[:, None, :], idx % n, axis=2) + (np.array([2 * np.pi * t for t in tau1])
                                                                    [:, None, None] * wraps)
    terms = w * (psi[:, :, None, :] + (2 * np.pi * ks)[:, :, :, None] - phi0[:, None, None, :]) ** 2
    return np.sum(terms, axis=-1)


def _costs(phi0: np.ndarray, phi1: np.ndarray, tau1: list[int], w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`shift_costs` of every row of ``phi0`` and ``phi1`` ((p, n), target turning
    numbers ``tau1``, edge weights ``w`` (n,)): ``(cost (p, n), k (p, n))``. Each row gets
    the same operations on the same numbers as it would alone."""
    p, n = phi0.shape
    c = np.array([2 * np.pi * t for t in tau1])[:, None]
    j = np.arange(n)
    g = phi1 - (c / n) * j  # periodic part of phi1
    h = phi0 - (c / n) * j
    # Centre g and h to keep the correlations well conditioned; constants move into beta.
    g0, h0 = g.mean(axis=1, keepdims=True), h.mean(axis=1, keepdims=True)
    g, h = g - g0, h - h0
    W = w.sum()
    # The three correlations (see _corr) with their four distinct transforms in one call:
    # A = sum_j w_j g_m^2, B = sum_j w_j h_j g_m, C = sum_j w_j g_m.
    F = np.fft.rfft(np.concatenate([np.broadcast_to(w, (p, n)), w * h, g * g, g]))
    Fw, Fwh, Fgg, Fg = np.conj(F[:p]), np.conj(F[p:2 * p]), F[2 * p:3 * p], F[3 * p:]
    R = np.fft.irfft(np.concatenate([Fw * Fgg, Fwh * Fg, Fw * Fg]), n)
    A, B, C = R[:p], R[p:2 * p], R[2 * p:]
    Swh, Swhh = np.sum(w * h, axis=1, keepdims=True), np.sum(w * h * h, axis=1, keepdims=True)
    D = C - Swh  # sum_j w_j (g_m - h_j)
    # beta = (c/n) delta + 2 pi k + (g0 - h0); best real beta = -D / W; k rounds it.
    delta = np.arange(n)
    base = (c / n) * delta + (g0 - h0)
    k = np.rint((-D / W - base) / (2 * np.pi))
    beta = base + 2 * np.pi * k
    cost = A - 2 * B + Swhh + 2 * beta * D + beta * beta * W
    return cost, k


def _pairs(phi0, phi1, w, shape_text: str):
    """``phi0``, ``phi1`` as float arrays of one shape with n > 0, and the weights (n,)."""
    phi0 = np.asarray(phi0, dtype=np.float64)
    phi1 = np.asarray(phi1, dtype=np.float64)
    if phi1.shape != phi0.shape or phi0.size == 0 or phi0.shape[-1] == 0:
        raise InputError(f"phi0 and phi1 should have the same {shape_text}, not {phi0.shape} and {phi1.shape}")
    n = phi0.shape[-1]
    return phi0, phi1, (np.ones(n) if w is None else np.asarray(w, dtype=np.float64))


def shift_costs(phi0, phi1, tau1: int, w=None) -> tuple[np.ndarray, np.ndarray]:
    """The angle cost of every shift delta (with its best real k, rounded), by FFT:
    ``(cost (n,), k (n,))``, O(n log n). Accurate to FFT rounding; re-score the
    shifts you pick with :func:`shift_cost`."""
    phi0, phi1, w = _pairs(phi0, phi1, w, "length n > 0")
    cost, k = _costs(phi0[None], phi1[None], [int(tau1)], w)
    return cost[0], k[0]


def best_cyclic_shift(phi0, phi1, tau1: int, w=None) -> tuple[int, int, float]:
    """Shift delta and integer k minimising the angle work between two polygons.

    Parameters
    ----------
    phi0, phi1 : (n,) array_like
        Unwrapped edge angles (``morphcore.polygon.edge_angles``) of source and
        target, same n.
    tau1 : int
        Turning number of the target (gives the wrap phi1_{j+n} = phi1_j + 2 pi tau1).
    w : (n,) array_like, optional
        Weights per source edge j (default all ones).

    Returns
    -------
    shift : int
        delta in [0, n): the target's edge ``shift`` should correspond to edge 0.
    k : int
        The multiple of 2 pi added to the shifted target's angles.
    cost : float
        sum_j w_j (phi1_{j+delta} + 2 pi k - phi0_j)^2 at the optimum.

    Examples
    --------
    The target below is the source started at its vertex 2, so the source's
    vertex 0 is the target's vertex 3:

    >>> P = np.array([[0, 0], [3, 0], [4, 1], [2, 3], [0, 2]], float)
    >>> best_cyclic_shift(edge_angles(P), edge_angles(np.roll(P, -2, axis=0)), 1)[0]
    3
    """
    phi0, phi1, w = _pairs(phi0, phi1, w, "length n > 0")
    return _best(phi0[None], phi1[None], [int(tau1)], w)[0]


def best_cyclic_shifts(phi0: np.ndarray, phi1: np.ndarray, tau1, w=None) -> list[tuple[int, int, float]]:
    """:func:`best_cyclic_shift` of every row of ``phi0`` and ``phi1`` (both (p, n)) with
    the target turning numbers ``tau1`` (p,) and edge weights ``w`` (n,), in a fixed number
    of array operations: the same operations on the same numbers, row by row, so the
    same results."""
    phi0, phi1, w = _pairs(phi0, phi1, w, "shape (p, n > 0)")
    return _best(phi0, phi1, [int(t) for t in tau1], w)


def _best(phi0: np.ndarray, phi1: np.ndarray, tau1: list[int], w: np.ndarray) -> list[tuple[int, int, float]]:
    """The FFT's best few shifts of every row (:func:`_costs`) re-scored exactly, each with
    its k and the two next to it (rounding an FFT-noisy optimum can be off by one), all
    rows and shifts in one array operation; the least exact cost wins, the first on ties."""
    n = phi0.shape[1]
    cost, k = _costs(phi0, phi1, tau1, w)
    order = np.argsort(cost, axis=1)[:, : min(_RESCORE, n)]
    kk = np.take_along_axis(k, order, axis=1).astype(np.int64)
    ks = kk[:, :, None] + np.array([0, -1, 1])
    exact = _exact_costs(phi0, phi1, tau1, order, ks, w).tolist()
    out = []
    for r in range(len(tau1)):
        best = None
        for i, d in enumerate(order[r].tolist()):
            e, kbest = exact[r][i][0], int(ks[r, i, 0])
            for col in (1, 2):
                if exact[r][i][col] < e:
                    e, kbest = exact[r][i][col], int(ks[r, i, col])
            if best is None or e < best[2]:
                best = (d, kbest, e)
        out.append(best)
    return out


def best_cyclic_shift_position(P0, P1) -> tuple[int, float]:
    """Shift delta minimising sum_j |p1_{j+delta} - p0_j|^2 after centring both.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like

    Returns
    -------
    shift : int
        Target vertex ``shift`` corresponds to source vertex 0.
    cost : float

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> best_cyclic_shift_position(sq, np.roll(sq, -1, axis=0))[0]
    3
    """
    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    if P0.shape != P1.shape:
        raise InputError(f"P0 and P1 should have the same shape, not {P0.shape} and {P1.shape}")
    z0 = (P0[:, 0] - P0[:, 0].mean()) + 1j * (P0[:, 1] - P0[:, 1].mean())
    z1 = (P1[:, 0] - P1[:, 0].mean()) + 1j * (P1[:, 1] - P1[:, 1].mean())
    # sum_j |z1_{j+d} - z0_j|^2 = |z0|^2 + |z1|^2 - 2 Re sum_j conj(z0_j) z1_{j+d}
    r = np.fft.ifft(np.conj(np.fft.fft(z0)) * np.fft.fft(z1))
    cost = np.sum(np.abs(z0) ** 2) + np.sum(np.abs(z1) ** 2) - 2 * r.real
    d = int(np.argmin(cost))
    exact = float(np.sum(np.abs(np.roll(z1, -d) - z0) ** 2))
    return d, exact


def start_shift(P0, P1, align: str = "angle") -> int:
    """The target vertex that should correspond to source vertex 0.

    ``align`` is ``"angle"`` (least work in angle space, :func:`best_cyclic_shift`
    with the target's turning number), ``"position"`` (least squared distance
    after centring, :func:`best_cyclic_shift_position`) or ``"none"`` (0).
    Roll the target by it: ``np.roll(P1, -shift, axis=0)``.

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> start_shift(sq, np.roll(sq, -1, axis=0), "position"), start_shift(sq, sq, "none")
    (3, 0)
    """
    if align == "angle":
        P1 = np.asarray(P1, dtype=np.float64)
        return best_cyclic_shift(edge_angles(np.asarray(P0, dtype=np.float64)), edge_angles(P1),
                                 int(turning_numbers(P1)))[0]
    if align == "position":
        return best_cyclic_shift_position(P0, P1)[0]
    if align == "none":
        return 0
    raise InputError(f"{align!r} is not a valid alignment, must be one of "
                     f"{', '.join(repr(a) for a in ALIGNMENTS)}")
