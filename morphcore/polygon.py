"""Edges, external angles and turning numbers of closed polygons.

A polygon is an ``(n, 2)`` float64 array of vertices, closed implicitly: edge ``j``
goes from vertex ``j`` to vertex ``j + 1 (mod n)``. Batches ``(T, n, 2)`` are
accepted wherever the docstring says so (leading axes are frames).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError, LimitError, NotRegularError
from .tolerances import ANGLE_MARGIN, COORDINATE_LIMIT, MIN_EDGE_RATIO, WINDING_CHUNK_VALUES

__all__ = [
    "as_polygon",
    "next_vertices",
    "ring_neighbours",
    "edge_vectors",
    "edge_lengths",
    "arc_lengths",
    "arc_fractions",
    "mean_arc_fractions",
    "arc_places",
    "nearest_vertices",
    "external_angles",
    "turning_number",
    "turning_numbers",
    "turns_to_turning_number",
    "winding_numbers",
    "check_regular",
    "edge_angles",
    "remove_common_duplicates",
]


def as_polygon(P, name: str = "polygon") -> np.ndarray:
    """Check that ``P`` is an ``(n, 2)`` array of finite numbers with n >= 3."""
    P = np.asarray(P, dtype=np.float64)
    if P.ndim != 2 or P.shape[1] != 2:
        raise InputError(f"{name} should be an (n, 2) array of vertices, not shape {P.shape}")
    if P.shape[0] < 3:
        raise InputError(f"{name} needs at least 3 vertices, not {P.shape[0]}")
    if not np.all(np.isfinite(P)):
        bad = int(np.argwhere(~np.isfinite(P))[0, 0])
        raise InputError(f"{name} has a NaN or infinite coordinate at vertex {bad}")
    return P


def next_vertices(P: np.ndarray) -> np.ndarray:
    """Each vertex's successor, cyclically: the values of ``np.roll(P, -1, axis=-2)``, in a new
    C-ordered array, without np.roll's overhead. Works on ``(..., n, 2)`` arrays."""
    return np.concatenate([P[..., 1:, :], P[..., :1, :]], axis=-2)


def ring_neighbours(sizes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The successor and the predecessor of each item of rings laid end to end (``sizes``
    items each, at least one): indices into the concatenation, cyclic within each ring.

    >>> [a.tolist() for a in ring_neighbours(np.array([3, 2]))]
    [[1, 2, 0, 4, 3], [2, 0, 1, 4, 3]]
    """
    ends = np.cumsum(sizes)
    starts = ends - sizes
    nxt = np.arange(1, ends[-1] + 1)
    nxt[ends - 1] = starts
    prv = np.arange(-1, ends[-1] - 1)
    prv[starts] = ends - 1
    return nxt, prv


def edge_vectors(P: np.ndarray) -> np.ndarray:
    """Edge j = P[j+1] - P[j] (mod n). Works on ``(..., n, 2)``."""
    return next_vertices(P) - P


def edge_lengths(P: np.ndarray) -> np.ndarray:
    """Lengths of the edges, shape ``(..., n)``."""
    E = edge_vectors(P)
    return np.hypot(E[..., 0], E[..., 1])


def arc_lengths(P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Arc length from vertex 0 at each vertex of one polygon, and the edges' lengths: two ``(n,)``.

    >>> [a.tolist() for a in arc_lengths(np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float))]
    [[0.0, 2.0, 3.0, 5.0], [2.0, 1.0, 2.0, 1.0]]
    """
    e = edge_lengths(P)
    return np.cumsum(e) - e, e


def arc_fractions(P: np.ndarray) -> np.ndarray:
    """Normalised arc length at each vertex of one polygon (0 at vertex 0), shape ``(n,)``.

    >>> arc_fractions(np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float)).tolist()
    [0.0, 0.3333333333333333, 0.5, 0.8333333333333334]
    """
    s, e = arc_lengths(P)
    return s / max(float(e.sum()), 1e-300)


def mean_arc_fractions(P0: np.ndarray, P1: np.ndarray) -> np.ndarray:
    """The mean of two corresponding polygons' :func:`arc_fractions`: the common
    parameter along both curves at each vertex."""
    return 0.5 * (arc_fractions(P0) + arc_fractions(P1))


def arc_places(P0: np.ndarray, P1: np.ndarray, places: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(edge, t)``: the edge of two corresponding polygons that each value of the common
    parameter (:func:`mean_arc_fractions`, ``places`` in [0, 1)) falls in, and the fraction
    along it (the same on both polygons: corresponding points).

    >>> sq = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    >>> [a.tolist() for a in arc_places(sq, sq, np.array([0.125, 0.5, 0.9375]))]
    [[0, 2, 3], [0.5, 0.0, 0.75]]
    """
    x = np.append(mean_arc_fractions(P0, P1), 1.0)
    edge = np.clip(np.searchsorted(x, places, side="right") - 1, 0, len(P0) - 1)
    t = (places - x[edge]) / np.maximum(x[edge + 1] - x[edge], 1e-300)
    return edge, np.clip(t, 0.0, 1.0)


def nearest_vertices(edge: np.ndarray, t: np.ndarray, n: int) -> np.ndarray:
    """The vertex nearest to the point at fraction ``t`` along each edge ``edge`` of an
    n-gon (:func:`arc_places`): the edge's start up to half way, else its end."""
    return np.where(t <= 0.5, edge, np.where(edge + 1 < n, edge + 1, 0))


def external_angles(P: np.ndarray) -> np.ndarray:
    """External angle theta_j at vertex j: the turn from edge j-1 to edge j.

    Returned in [-pi, pi] by atan2(cross, dot); a value of +-pi is a cusp.
    Works on ``(..., n, 2)``.
    """
    E = edge_vectors(P)
    return _turns(np.roll(E, 1, axis=-2), E)  # edge j-1 arrives at vertex j


def _turns(Eprev: np.ndarray, E: np.ndarray) -> np.ndarray:
    """The angle from each edge of ``Eprev`` to the edge of ``E`` after it, in [-pi, pi]."""
    cross = Eprev[..., 0] * E[..., 1] - Eprev[..., 1] * E[..., 0]
    dot = Eprev[..., 0] * E[..., 0] + Eprev[..., 1] * E[..., 1]
    return np.arctan2(cross, dot)


def turning_number(P: ArrayLike) -> int:
    """Turning number tau = sum(theta_j) / 2pi of a closed regular polygon.

    Parameters
    ----------
    P : (n, 2) array_like
        Vertices; the last one joins the first. Checked: at least three
        finite vertices, no zero-length edge, no cusp.

    Returns
    -------
    int
        +1 for a simple counter-clockwise polygon, -1 clockwise, 0 for a
        figure-eight.

    Raises
    ------
    NotRegularError
        If the polygon has a zero-length edge or a cusp.

    Examples
    --------
    >>> turning_number([[0, 0], [1, 0], [1, 1], [0, 1]])
    1
    >>> turning_number([[0, 0], [0, 1], [1, 1], [1, 0]])
    -1
    """
    P = as_polygon(P)
    check_regular(P)
    return int(turning_numbers(P))


def turning_numbers(P: np.ndarray, sizes: np.ndarray | None = None) -> np.ndarray:
    """sum(theta_j) / 2pi rounded, per polygon of ``(..., n, 2)``, without checks; with
    ``sizes``, per polygon of ``(N, 2)`` vertices laid end to end (``sizes`` vertices each,
    at least one).

    The one place the formula is written; :func:`turning_number` is the checked
    form for one polygon.

    >>> turning_numbers(np.array([[[0, 0], [1, 0], [0, 1]], [[0, 0], [0, 1], [1, 0]]], float)).tolist()
    [1, -1]
    >>> turning_numbers(np.array([[0, 0], [1, 0], [0, 1], [0, 0], [0, 1], [1, 0]], float), np.array([3, 3])).tolist()
    [1, -1]
    """
    if sizes is None:
        return turns_to_turning_number(external_angles(P))
    nxt, prv = ring_neighbours(sizes)
    E = P[nxt] - P
    return turns_to_turning_number(_turns(E[prv], E), np.cumsum(sizes) - sizes)


def turns_to_turning_number(theta: np.ndarray, starts: np.ndarray | None = None) -> np.ndarray:
    """sum_j theta_j / 2 pi, rounded, over the last axis of external angles ``theta``; with
    ``starts``, over each run of a 1-d ``theta`` from one start to the next."""
    total = theta.sum(axis=-1) if starts is None else np.add.reduceat(theta, starts)
    return np.rint(total / (2 * np.pi)).astype(np.int64)


def winding_numbers(P: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Winding numbers of polygon ``P`` (n, 2) around each point of ``q`` (k, 2).

    The turning-number formula applied to the turns of the direction from
    each point to the polygon's vertices, each turn taken in [-pi, pi).
    Points go in blocks of about :data:`~morphcore.tolerances.WINDING_CHUNK_VALUES`
    point x vertex pairs, so the temporaries stay bounded (each point's sum is
    the same as in one block).

    >>> sq = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    >>> winding_numbers(sq, np.array([[1, 1], [3, 1]], float)).tolist()
    [1, 0]
    """
    step = max(1, WINDING_CHUNK_VALUES // max(1, len(P)))  # points per block: bounded temporaries
    out = np.empty(len(q), dtype=np.int64)
    for i in range(0, len(q), step):
        d = P[None, :, :] - q[i:i + step, None, :]
        ang = np.arctan2(d[..., 1], d[..., 0])
        turn = np.diff(np.concatenate([ang, ang[:, :1]], axis=1), axis=1)
        out[i:i + step] = turns_to_turning_number((turn + np.pi) % (2 * np.pi) - np.pi)
    return out


def check_regular(P: np.ndarray, name: str = "polygon") -> None:
    """Raise :class:`NotRegularError` naming the first bad vertex, if any.

    Raises :class:`~morphcore.errors.LimitError` for coordinates beyond
    :data:`COORDINATE_LIMIT` or a polygon smaller than its reciprocal.
    """
    _check_range(P, name)
    lengths = edge_lengths(P)
    perimeter = lengths.sum()
    if not perimeter > 0:
        raise NotRegularError(f"{name} is a single point (zero perimeter)")
    problems = [
        (lengths <= MIN_EDGE_RATIO * perimeter,
         "{name} has a zero-length edge from vertex {j} at ({x:.6g}, {y:.6g}) (shorter than "
         f"{MIN_EDGE_RATIO:g} of the perimeter)"),
        (np.abs(external_angles(P)) >= np.pi - ANGLE_MARGIN,
         "{name} is not regular: cusp at vertex {j} ({x:.6g}, {y:.6g}), where the direction reverses "
         f"(turn within {ANGLE_MARGIN:g} rad of pi)"),
    ]
    for bad, message in problems:  # the first bad vertex of the first problem found
        if bad.any():
            j = int(np.argmax(bad))
            raise NotRegularError(message.format(name=name, j=j, x=P[j, 0], y=P[j, 1]))


def _check_range(P: np.ndarray, name: str) -> None:
    big = float(np.max(np.abs(P)))
    if not big <= COORDINATE_LIMIT:
        raise LimitError(f"{name} has a coordinate of {big:.3g}, beyond the limit of "
                         f"{COORDINATE_LIMIT:g}; scale the drawing down")
    size = float(np.max(np.ptp(P, axis=0)))
    if 0 < size < 1 / COORDINATE_LIMIT:
        raise LimitError(f"{name} is only {size:.3g} across, below the limit of "
                         f"{1 / COORDINATE_LIMIT:g}; scale the drawing up")


def edge_angles(P: np.ndarray) -> np.ndarray:
    """Cumulative edge angles phi_j (radians), continuous along the polygon.

    phi_0 is the principal value atan2 of edge 0, in (-pi, pi]; then
    phi_j = phi_{j-1} + theta_j, so phi is *not* wrapped: it grows by about
    2 pi tau over the polygon. Works on ``(..., n, 2)``.
    """
    E = edge_vectors(P)
    phi0 = np.arctan2(E[..., 0, 1], E[..., 0, 0])
    theta = external_angles(P)
    # theta_0 is the turn into edge 0 (from edge n-1): not part of the run from edge 0.
    theta = theta.copy()
    theta[..., 0] = 0.0
    return phi0[..., None] + np.cumsum(theta, axis=-1)


def remove_common_duplicates(P0: np.ndarray, P1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop vertices that repeat their predecessor in *both* polygons at once.

    A vertex that repeats its predecessor in only one of the two polygons would
    give a zero-length edge that the other polygon cannot match; it is an error
    naming the vertex index.
    """
    if P0.shape != P1.shape:
        raise InputError(
            f"source and target need the same number of vertices, not {len(P0)} and {len(P1)}"
        )
    L0 = edge_lengths(P0)
    L1 = edge_lengths(P1)
    tol0 = MIN_EDGE_RATIO * L0.sum()
    tol1 = MIN_EDGE_RATIO * L1.sum()
    z0 = L0 <= tol0
    z1 = L1 <= tol1
    both = z0 & z1
    one = z0 ^ z1
    if np.any(one):
        j = int(np.flatnonzero(one)[0])
        which = "source" if z0[j] else "target"
        raise NotRegularError(
            f"{which} has a zero-length edge from vertex {j} (shorter than {MIN_EDGE_RATIO:g} of "
            f"the perimeter) where the other polygon does not; remove the repeated point or resample"
        )
    if np.any(both):
        # Edge j has zero length: vertex j+1 repeats vertex j. Drop vertex j+1.
        drop = (np.flatnonzero(both) + 1) % len(P0)
        keep = np.ones(len(P0), dtype=bool)
        keep[drop] = False
        P0, P1 = P0[keep], P1[keep]
    return P0, P1
