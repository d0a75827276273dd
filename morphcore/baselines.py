"""Baseline morphs that regmorph is compared with (SPEC 4, paper section 7).

All three run on the same correspondence and times as :func:`morphcore.morph`
and return a batch of frames ``(T, n, 2)``. Unlike regmorph they give no
guarantee: the angle-length closing may produce zero or negative edge lengths
(a negative length reverses an edge, which is a cusp at both of its ends and
usually changes the turning number), and linear interpolation may pinch.
That failure is what they exist to show, so nothing here raises on it.

Angle-length (Sederberg, Gao, Wang, Mu, SIGGRAPH 1993)
------------------------------------------------------
The ideal curve is regmorph's own: unit lengths Lbar = (1-t) L^0 + t L^1 and
edge angles phibar = (1-t) phi^0 + t phi^1 with phi^1 aligned by k* (5.6). It
is closed by the smallest weighted change of the lengths::

    minimise  sum_j (L_j - Lbar_j)^2 / S_j^2
    subject to sum_j L_j cos phibar_j = 0,  sum_j L_j sin phibar_j = 0.

With Lagrange multipliers (l1, l2), L_j = Lbar_j + S_j^2 (l1 cos phibar_j +
l2 sin phibar_j), and the two constraints become the 2x2 system

    [sum S^2 c^2   sum S^2 c s] [l1]     [sum Lbar c]
    [sum S^2 c s   sum S^2 s^2] [l2] = - [sum Lbar s]

(c = cos phibar, s = sin phibar). Sederberg's weights are
S_j = max(|L^0_j - L^1_j|, L_tol) with L_tol = 1e-4 max_j |L^0_j - L^1_j|:
an edge whose length does not change is (almost) not allowed to change during
the morph either, which is what breaks the quadrilaterals of Figure 8.
``angle-length-uniform`` uses S_j = 1 (Figure 9).

The closed unit frames are placed like regmorph's (5.4)-(5.5): scaled to the
interpolated diameter and moved to the interpolated centre of mass.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError
from .ideal import MorphSetup, check_times, prepare
from .placement import centre_of_mass, diameter
from .tolerances import L_TOL_FLOOR, L_TOL_RATIO
from .polygon import edge_lengths

__all__ = [
    "METHODS",
    "BASELINES",
    "L_TOL_RATIO",
    "L_TOL_FLOOR",
    "Baseline",
    "baseline",
    "sederberg_weights",
    "angle_length_lengths",
    "angle_length",
    "linear",
]

#: The baselines, by the names the CLI uses.
BASELINES = ("angle-length", "angle-length-uniform", "linear")
#: Every method ``compare`` and ``morph --method`` know, regmorph first.
METHODS = ("regmorph",) + BASELINES


def sederberg_weights(L0: np.ndarray, L1: np.ndarray) -> np.ndarray:
    """S_j = max(|L^0_j - L^1_j|, L_tol), L_tol = 1e-4 max_j |L^0_j - L^1_j|.

    >>> sederberg_weights(np.array([0.5, 0.25, 0.25]), np.array([0.5, 0.5, 0.0])).tolist()
    [2.5e-05, 0.25, 0.25]
    """
    d = np.abs(np.asarray(L0, dtype=np.float64) - np.asarray(L1, dtype=np.float64))
    tol = max(L_TOL_RATIO * float(d.max(initial=0.0)), L_TOL_FLOOR)
    return np.maximum(d, tol)


def angle_length_lengths(Lbar: np.ndarray, phi: np.ndarray, S: np.ndarray) -> np.ndarray:
    """Closed lengths of the weighted least-squares correction (closed form).

    Parameters
    ----------
    Lbar, phi : (T, n) arrays
        Ideal lengths and angles of each frame.
    S : (n,) or (T, n) array
        Weights S_j (> 0).

    Returns
    -------
    (T, n) array
        L with sum L e^{i phi} = 0; entries may be zero or negative.

    Examples
    --------
    >>> phi = np.pi / 2 * np.arange(4)[None]
    >>> angle_length_lengths(np.array([[0.3, 0.2, 0.3, 0.2]]), phi, np.ones(4)).round(6).tolist()
    [[0.3, 0.2, 0.3, 0.2]]
    """
    c, s = np.cos(phi), np.sin(phi)
    S2 = np.broadcast_to(np.asarray(S, dtype=np.float64) ** 2, Lbar.shape)
    a11 = np.sum(S2 * c * c, axis=-1)
    a12 = np.sum(S2 * c * s, axis=-1)
    a22 = np.sum(S2 * s * s, axis=-1)
    r1 = -np.sum(Lbar * c, axis=-1)
    r2 = -np.sum(Lbar * s, axis=-1)
    det = a11 * a22 - a12 * a12
    # det > 0 unless every edge with a non-negligible weight is parallel to one line;
    # such a frame cannot be closed at all and is returned unclosed (lambda = 0).
    ok = det > np.finfo(np.float64).tiny
    safe = np.where(ok, det, 1.0)
    l1 = np.where(ok, (a22 * r1 - a12 * r2) / safe, 0.0)
    l2 = np.where(ok, (a11 * r2 - a12 * r1) / safe, 0.0)
    return Lbar + S2 * (l1[..., None] * c + l2[..., None] * s)


def _place_signed(unit: np.ndarray, setup: MorphSetup, times: np.ndarray) -> np.ndarray:
    """Scale and move frames like :func:`morphcore.placement.place`, tolerating
    degenerate frames (a frame collapsed to a point keeps its unit size)."""
    d = diameter(unit)
    target = (1 - times) * setup.diam0 + times * setup.diam1
    scale = np.where(d > 0, target / np.where(d > 0, d, 1.0), 1.0)
    F = unit * scale[:, None, None]
    centre = (1 - times)[:, None] * setup.centre0 + times[:, None] * setup.centre1
    with np.errstate(invalid="ignore", divide="ignore"):
        com = centre_of_mass(F)
    com = np.where(np.isfinite(com), com, F.mean(axis=1))
    return F + (centre - com)[:, None, :]


@dataclass(frozen=True)
class Baseline:
    """Frames of a baseline and the signed unit edge lengths that built them.

    ``lengths`` (T, n): for angle-length the corrected L (sum 1, may be <= 0: a
    negative L_j is edge j drawn backwards along phibar_j); for linear the frames'
    own edge lengths over their perimeter (never negative).
    """

    name: str
    frames: np.ndarray
    lengths: np.ndarray


def angle_length(P0, P1, times, *, weights: str = "sederberg", setup: MorphSetup | None = None) -> np.ndarray:
    """Frames of the angle-length morph (Sederberg et al. 1993).

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Corresponding source and target vertices (ignored when ``setup`` is given).
    times : array_like of floats in [0, 1]
    weights : {"sederberg", "uniform"}
        S_j = max(|L^0_j - L^1_j|, L_tol), or S_j = 1.
    setup : MorphSetup, optional
        A prepared pair (:func:`morphcore.ideal.prepare`), to share the ideal curve
        with regmorph.

    Returns
    -------
    (T, n, 2) array
        Frames; edges may have zero or negative length (see the module doc).

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> F = angle_length(sq, 2 * sq, [0, 1])
    >>> bool(np.allclose(F[1], 2 * sq))
    True
    """
    return _angle_length(P0, P1, times, weights, setup)[0]


def _angle_length(P0, P1, times, weights, setup):
    if setup is None:
        setup = prepare(P0, P1, check_turning=False)
    times = check_times(times)
    if weights == "sederberg":
        S = sederberg_weights(setup.L0, setup.L1)
    elif weights == "uniform":
        S = np.ones(setup.n)
    else:
        raise InputError(f"{weights!r} is not a valid weights option, must be one of 'sederberg', 'uniform'")
    t = times[:, None]
    Lbar = (1 - t) * setup.L0 + t * setup.L1
    phi = (1 - t) * setup.phi0 + t * setup.phi1
    L = angle_length_lengths(Lbar, phi, S)
    # (5.3) with the corrected (possibly negative) lengths; the last edge closes the frame.
    unit = np.zeros((len(times), setup.n, 2))
    np.cumsum((L * np.cos(phi))[:, :-1], axis=1, out=unit[:, 1:, 0])
    np.cumsum((L * np.sin(phi))[:, :-1], axis=1, out=unit[:, 1:, 1])
    return _place_signed(unit, setup, times), L


def linear(P0, P1, times) -> np.ndarray:
    """Straight-line vertex paths: frame(t) = (1-t) P0 + t P1.

    >>> linear([[0, 0], [1, 0], [0, 1]], [[0, 0], [2, 0], [0, 2]], [0.5])[0].tolist()
    [[0.0, 0.0], [1.5, 0.0], [0.0, 1.5]]
    """
    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    if P0.shape != P1.shape:
        raise InputError(f"source and target need the same number of vertices, not {len(P0)} and {len(P1)}")
    t = check_times(times)[:, None, None]
    return (1 - t) * P0 + t * P1


def baseline(name: str, P0, P1, times, *, setup: MorphSetup | None = None) -> Baseline:
    """Run the baseline called ``name`` (one of :data:`BASELINES`).

    ``setup`` (from ``prepare(P0, P1, check_turning=False)``) shares the ideal
    curve with regmorph; ``P0``/``P1`` are then ignored.

    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> b = baseline("linear", sq, 2 * sq, [0.5])
    >>> b.frames.shape, b.lengths.round(3).tolist()
    ((1, 4, 2), [[0.25, 0.25, 0.25, 0.25]])
    """
    if name in ("angle-length", "angle-length-uniform"):
        w = "sederberg" if name == "angle-length" else "uniform"
        frames, L = _angle_length(P0, P1, times, w, setup)
        return Baseline(name, frames, L)
    if name == "linear":
        if setup is not None:
            P0, P1 = setup.P0, setup.P1
        frames = linear(P0, P1, times)
        ell = edge_lengths(frames)
        with np.errstate(invalid="ignore", divide="ignore"):
            return Baseline(name, frames, ell / ell.sum(axis=-1, keepdims=True))
    raise InputError(f"{name!r} is not a valid method, must be one of {', '.join(repr(m) for m in BASELINES)}")
