"""Rebuilding frames from lengths and angles, and placing them (5.3)-(5.5).

A closed unit-length frame is rebuilt by summing its edges (5.3); it is then
scaled so that its diameter is the interpolated diameter of the inputs (5.5) and
translated so that its centre of mass (5.4) is the interpolated centre.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

__all__ = ["reconstruct", "diameter", "centre_of_mass", "place"]


def reconstruct(L: np.ndarray, cos_phi: np.ndarray, sin_phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices from edge lengths and directions: p_{j+1} - p_j = L_j e^{i phi_j} (5.3).

    Works on ``(T, n)`` inputs; returns ``(frames (T, n, 2), closure (T,))`` where
    ``closure`` is |p_n - p_0|, the amount by which the edge sum fails to close
    (zero up to rounding for solved lengths); p_0 is the origin.
    """
    T, n = L.shape
    P = np.zeros((T, n + 1, 2))
    np.cumsum(L * cos_phi, axis=1, out=P[:, 1:, 0])
    np.cumsum(L * sin_phi, axis=1, out=P[:, 1:, 1])
    closure = np.hypot(P[:, n, 0], P[:, n, 1])
    return P[:, :n], closure


def centre_of_mass(P: np.ndarray) -> np.ndarray:
    """Centre of mass (5.4): vertices weighted by half their two edges' lengths.

    This is the centroid of the polygon's boundary as a uniform wire, so it does
    not change when an edge is split. Works on ``(..., n, 2)``.
    """
    E = np.roll(P, -1, axis=-2) - P
    L = np.hypot(E[..., 0], E[..., 1])
    w = 0.5 * (L + np.roll(L, 1, axis=-1))
    return np.einsum("...n,...nk->...k", w, P) / w.sum(axis=-1)[..., None]


def diameter(P: np.ndarray) -> float | np.ndarray:
    """Largest distance between two vertices. Works on ``(n, 2)`` or ``(T, n, 2)``.

    The pair lies on the convex hull and is antipodal: for each hull edge, the
    hull vertex farthest beyond it is found by a search on the edges' sorted
    normal angles (rotating calipers without a Python loop), so the cost is
    that of the hull, O(n log n).
    """
    P = np.asarray(P, dtype=np.float64)
    if P.ndim == 3:
        return np.array([diameter(F) for F in P])
    try:
        hull = P[ConvexHull(P).vertices]  # counter-clockwise
    except (QhullError, ValueError):
        # Collinear points: the diameter is the extent along the line.
        centred = P - P.mean(axis=0)
        _, _, vt = np.linalg.svd(centred, full_matrices=False)
        proj = centred @ vt[0]
        return float(proj.max() - proj.min())
    h = len(hull)
    if h <= 3:
        D = hull[:, None, :] - hull[None, :, :]
        return float(np.sqrt((D**2).sum(-1)).max())
    E = np.roll(hull, -1, axis=0) - hull
    # Direction angles of hull edges increase by < 2 pi around the hull (CCW).
    ang = np.unwrap(np.arctan2(E[:, 1], E[:, 0]))
    ang = np.concatenate([ang, ang + 2 * np.pi, ang + 4 * np.pi])
    # Vertex j is extreme in direction u for edge angles between those of edges
    # j-1 and j; the vertex opposite edge i is reached where direction turns by pi.
    j = np.searchsorted(ang, ang[:h] + np.pi) % h
    i = np.arange(h)
    best = 0.0
    for di in (0, 1):
        for dj in (-1, 0, 1):
            A = hull[(i + di) % h]
            B = hull[(j + dj) % h]
            best = max(best, float(np.hypot(*(A - B).T).max()))
    return best


def place(
    unit_frames: np.ndarray,
    target_diameter: np.ndarray,
    target_centre: np.ndarray,
) -> np.ndarray:
    """Scale each frame to ``target_diameter`` and move its centre to ``target_centre``.

    ``unit_frames`` (T, n, 2); ``target_diameter`` (T,); ``target_centre`` (T, 2).
    """
    scale = target_diameter / diameter(unit_frames)
    F = unit_frames * scale[:, None, None]
    F += (target_centre - centre_of_mass(F))[:, None, :]
    return F
