"""Convex combinations of several polygons (section 8, Figure 13).

The ideal curve of a blend of polygons P^0, ..., P^{m-1} with weights t_l >= 0,
sum t_l = 1, is

    Lbar = sum_l t_l L^l,        phibar = sum_l t_l phi^l,

with every phi^l aligned to phi^0 by its own integer k_l of (5.6) (weights
(L^0 + L^l) / 2). It is closed by the same projection (5.1) as a two-curve
morph; the frame is scaled to the weighted diameter and moved to the weighted
centre of mass. A weight vector with a single 1 gives back that input.

Feasibility: for a common turning number tau != 0 every phi^l satisfies
phi^l_{n-1} - phi^l_0 in (2 pi tau - pi, 2 pi tau + pi), a convex condition,
so the blend's angles do too and Theorem 5.1's argument applies unchanged. For
tau = 0 every blend is checked against Theorem A.1 (angle spread > pi).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .angles import aligned_angles
from .certificate import Certificate, certify
from .closing import newton_close
from .errors import InfeasibleError, InputError, RegmorphError, TurningNumberError
from .ladder import fallback_note
from .placement import centre_of_mass, diameter, placed_frames
from .polygon import as_polygon, check_regular, edge_angles, edge_lengths, turning_numbers
from .tolerances import ANGLE_MARGIN, MAX_NEWTON_ITER, WEIGHT_TOL

__all__ = [
    "BlendSetup",
    "Blend",
    "prepare_blend",
    "check_weights",
    "grid_weights",
    "blend",
]



@dataclass(frozen=True)
class BlendSetup:
    """The t-independent data of m corresponding polygons.

    ``L`` (m, n) unit edge lengths; ``phi`` (m, n) edge angles, row l shifted by
    2 pi ``k[l]`` to align with row 0; ``diam`` (m,); ``centre`` (m, 2).
    """

    polygons: np.ndarray
    L: np.ndarray
    phi: np.ndarray
    k: np.ndarray
    tau: int
    diam: np.ndarray
    centre: np.ndarray

    @property
    def m(self) -> int:
        return self.polygons.shape[0]

    @property
    def n(self) -> int:
        return self.polygons.shape[1]


@dataclass(frozen=True)
class Blend:
    """Result of :func:`blend`: ``frames`` (B, n, 2) for the B weight rows in
    ``weights`` (B, m), their ``certificates`` and Newton ``iterations``;
    ``rungs`` (B,) and ``fallback``: how the fallback ladder closed each frame
    (:mod:`morphcore.ladder`), with a note in ``notes`` when ECOS closed some."""

    frames: np.ndarray
    weights: np.ndarray
    certificates: Certificate
    iterations: np.ndarray
    setup: BlendSetup
    rungs: np.ndarray | None = None
    fallback: tuple = ()
    notes: list = field(default_factory=list)


def prepare_blend(polygons, names=None) -> BlendSetup:
    """Check m >= 2 corresponding polygons and compute their lengths and aligned angles.

    Parameters
    ----------
    polygons : sequence of (n, 2) array_like
        Vertex j of every polygon corresponds to vertex j of the others.
    names : sequence of str, optional
        Names for error messages (default ``input 0``, ``input 1``, ...).

    Raises
    ------
    InputError
        Fewer than two polygons, or different vertex counts.
    NotRegularError
        A polygon with a zero-length edge or a cusp.
    TurningNumberError
        Polygons with different turning numbers (no regular homotopy joins them).
    """
    polys = list(polygons)
    m = len(polys)
    if m < 2:
        raise InputError(f"a blend needs at least 2 polygons, not {m}")
    names = list(names) if names is not None else [f"input {l}" for l in range(m)]
    P = [as_polygon(p, names[l]) for l, p in enumerate(polys)]
    n = P[0].shape[0]
    for l, p in enumerate(P):
        if p.shape[0] != n:
            raise InputError(
                f"all polygons of a blend need the same number of vertices (vertex j of one corresponds "
                f"to vertex j of the others); {names[0]} has {n} and {names[l]} has {p.shape[0]}"
            )
        try:
            check_regular(p, "the shape")
        except RegmorphError as exc:
            raise exc.with_source(names[l])  # name the file that is not regular
    taus = [int(turning_numbers(p)) for p in P]
    for l in range(1, m):
        if taus[l] != taus[0]:
            raise TurningNumberError(
                f"{names[0]} has turning number {taus[0]} and {names[l]} has {taus[l]}: a blend needs one "
                f"turning number for all its inputs (Whitney-Graustein)"
            )
    lengths = np.stack([edge_lengths(p) for p in P])
    L = lengths / lengths.sum(axis=1, keepdims=True)
    phi = np.empty((m, n))
    k = np.zeros(m, dtype=np.int64)
    phi[0] = edge_angles(P[0])
    for l in range(1, m):
        # Each input's angles are defined up to 2 pi; align each to input 0 by (5.6).
        phi[l], k[l] = aligned_angles(phi[0], edge_angles(P[l]), 0.5 * (L[0] + L[l]))
    return BlendSetup(
        polygons=np.stack(P), L=L, phi=phi, k=k, tau=taus[0],
        diam=np.array([float(diameter(p)) for p in P]),
        centre=np.stack([centre_of_mass(p) for p in P]),
    )


def check_weights(weights, m: int) -> np.ndarray:
    """Validate blend weights: shape (m,) or (B, m), non-negative, each row summing to 1.

    Returns a float64 (B, m) array whose rows sum to 1 exactly (up to rounding).

    Examples
    --------
    >>> check_weights([0.25, 0.75], 2).tolist()
    [[0.25, 0.75]]
    >>> check_weights([0.5, 0.6], 2)
    Traceback (most recent call last):
    ...
    morphcore.errors.InputError: blend weights must sum to 1, but 0.5, 0.6 sum to 1.1
    """
    W = np.asarray(weights, dtype=np.float64)
    if W.ndim == 1:
        W = W[None, :]
    if W.ndim != 2 or W.shape[1] != m:
        raise InputError(f"expected {m} blend weights (one per input), not {W.shape[-1] if W.ndim else 1}")
    if not np.all(np.isfinite(W)):
        raise InputError("blend weights must be finite numbers")
    for row in W:
        shown = ", ".join(f"{w:g}" for w in row)
        if np.any(row < 0):
            raise InputError(f"blend weights must be non-negative, but {shown} has {row[row < 0][0]:g}")
        total = float(row.sum())
        if abs(total - 1.0) > WEIGHT_TOL:
            raise InputError(f"blend weights must sum to 1, but {shown} sum to {total:.12g}")
    return W / W.sum(axis=1, keepdims=True)


def grid_weights(rows: int, cols: int) -> np.ndarray:
    """Bilinear weights of the Figure 13 grid for four corner inputs.

    Corner order: top-left, top-right, bottom-left, bottom-right. Cell (r, c)
    has u = c / (cols - 1), v = r / (rows - 1) and weights
    ((1-u)(1-v), u(1-v), (1-u)v, uv). Rows are returned in reading order,
    shape (rows * cols, 4).

    >>> grid_weights(2, 2).tolist()
    [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    """
    if rows < 2 or cols < 2:
        raise InputError(f"a blend grid needs at least 2 rows and 2 columns, not {rows}x{cols}")
    v, u = np.meshgrid(np.linspace(0, 1, rows), np.linspace(0, 1, cols), indexing="ij")
    u, v = u.ravel(), v.ravel()
    return np.column_stack([(1 - u) * (1 - v), u * (1 - v), (1 - u) * v, u * v])


def blend(polygons: Sequence[ArrayLike] | None, weights: ArrayLike, *, setup: BlendSetup | None = None,
          names: Sequence[str] | None = None, max_iter: int = MAX_NEWTON_ITER) -> Blend:
    """Convex combinations of corresponding polygons (section 8, Figure 13).

    Parameters
    ----------
    polygons : sequence of m (n, 2) array_like
        Corresponding regular polygons with one turning number (ignored when
        ``setup`` is given).
    weights : (m,) or (B, m) array_like
        One row of non-negative weights summing to 1 per output polygon.
    setup : BlendSetup, optional
        From :func:`prepare_blend`, to reuse across calls.
    max_iter : int
        Newton iterations a blend gets before Newton on the dual, then ECOS,
        close it instead (:mod:`morphcore.ladder`; ``rungs`` says which did).

    Returns
    -------
    Blend
        ``frames[b]`` is the blend with weights ``weights[b]``.

    Raises
    ------
    InputError, TurningNumberError, InfeasibleError, SolverError

    Examples
    --------
    >>> import numpy as np
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> b = blend([sq, 2 * sq, 3 * sq], [0.5, 0.5, 0.0])
    >>> np.allclose(b.frames[0], 1.5 * sq), b.certificates.all_regular
    (True, True)
    """
    if setup is None:
        setup = prepare_blend(polygons, names)
    W = check_weights(weights, setup.m)
    a = W @ setup.L
    a /= a.sum(axis=1, keepdims=True)
    phi = W @ setup.phi
    if setup.tau == 0:
        spread = phi.max(axis=1) - phi.min(axis=1)
        bad = np.flatnonzero(spread <= np.pi + ANGLE_MARGIN)
        if bad.size:
            b = int(bad[0])
            raise InfeasibleError(
                f"turning number 0 and the blended edge angles for weights "
                f"{', '.join(f'{w:g}' for w in W[b])} spread over only {spread[b]:.4f} rad <= pi: no closed "
                f"polygon with these angles exists (Theorem A.1); try other weights or another correspondence"
            )
    res = newton_close(a, phi, warm_start=False, max_iter=max_iter)  # through the fallback ladder
    L = res.lengths
    # Rebuild (5.3) and place (5.4, 5.5) as every frame pipeline does; certified on the
    # rebuilt vertices (placing only scales and moves them); unit perimeter: the gap is relative.
    frames, x, y, closure = placed_frames(L, L * np.cos(phi), L * np.sin(phi), W @ setup.diam, W @ setup.centre)
    cert = certify(None, setup.tau, closure_ratio=closure, planes=(x, y))
    return Blend(frames=frames, weights=W, certificates=cert, iterations=res.iterations, setup=setup,
                 rungs=res.rungs, fallback=res.fallback, notes=fallback_note(res.fallback))
