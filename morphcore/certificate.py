"""Certificates of regularity, checked from a frame's own vertices (SPEC 2.2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .polygon import turns_to_turning_number
from .tolerances import ANGLE_MARGIN, CLOSURE_TOL, MIN_EDGE_RATIO

__all__ = ["Certificate", "certify", "concat_certificates"]


@dataclass(frozen=True)
class Certificate:
    """Per-frame regularity evidence; every field is an array over frames.

    Attributes
    ----------
    closure : (T,) relative closure error |sum of solved edges| / perimeter
    min_edge : (T,) shortest edge / perimeter
    max_turn : (T,) largest |theta_j| (radians; pi would be a cusp)
    turning_number : (T,) int
    expected_turning_number : (T,) int
        The turning number each frame must have: the inputs' one, or with
        flips the one before or after each flip
        (:func:`morphcore.ideal.expected_turning_numbers`).

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> c = certify(np.stack([sq, 2 * sq]), 1)
    >>> c.regular.tolist(), c.turning_number.tolist(), c.expected_turning_number.tolist()
    ([True, True], [1, 1], [1, 1])
    """

    closure: np.ndarray
    min_edge: np.ndarray
    max_turn: np.ndarray
    turning_number: np.ndarray
    expected_turning_number: np.ndarray

    @property
    def regular(self) -> np.ndarray:
        """(T,) bool: closed, no zero-length edge, no cusp, the expected turning number."""
        return (
            (self.closure <= CLOSURE_TOL)
            & (self.min_edge > MIN_EDGE_RATIO)
            & (self.max_turn < np.pi - ANGLE_MARGIN)
            & (self.turning_number == self.expected_turning_number)
        )

    @property
    def all_regular(self) -> bool:
        """True when every frame is certified regular."""
        return bool(np.all(self.regular))

    def frame(self, f: int) -> dict:
        """Frame ``f``'s certificate as plain numbers (for JSON reports)."""
        return {
            "closure_error": float(self.closure[f]),
            "min_edge_ratio": float(self.min_edge[f]),
            "max_abs_turn": float(self.max_turn[f]),
            "turning_number": int(self.turning_number[f]),
            "regular": bool(self.regular[f]),
        }


def certify(frames: ArrayLike | None, expected_turning_number: int | ArrayLike, closure: np.ndarray | None = None,
            *, closure_ratio: np.ndarray | None = None,
            planes: tuple[np.ndarray, np.ndarray] | None = None) -> Certificate:
    """Check frames ``(T, n, 2)`` from their vertices.

    ``expected_turning_number`` is one int for every frame or a (T,) array.
    ``closure`` is the gap |p_n - p_0| left by rebuilding each frame from its
    edges, in the frames' units; ``closure_ratio`` the same gap already
    divided by the perimeter (the rebuild of a unit-perimeter frame knows it,
    so no second pass over the edges is needed); without either the frames
    count as closed (their last edge is implied). ``planes`` gives the
    vertices as x and y arrays ``(T, n)`` instead of ``frames`` (the rebuild
    has them contiguous: :func:`morphcore.placement.placed_frames`).

    One pass over the edges, in separate x and y planes (contiguous, so every
    operation vectorises): lengths sqrt(x^2 + y^2) (coordinates are within
    ``COORDINATE_LIMIT``, so squares neither overflow nor underflow), the
    cross and dot products of consecutive edges, and from them

    - the largest turn: |theta| = atan2(|cross|, dot) at the vertex where
      cos theta = dot / (L_{j-1} L_j) is least (one arctangent per frame);
    - the turning number, exactly, as the winding number of the edge vectors
      e_0, e_1, ... around the origin (each step from e_{j-1} to e_j turns by
      theta_j in (-pi, pi), so the winding is sum theta_j / 2 pi): the signed
      count of steps crossing the positive x axis, read off the signs of
      e_y and of the cross products. Where every turn is clear of pi and no
      edge is zero that count is exactly the rounded angle sum of
      :func:`morphcore.polygon.turning_numbers` (a crossing step's cross
      product is a sum of two terms of one sign unless the turn is near pi);
      other frames take the angle sum itself.
    """
    if planes is None:
        frames = np.asarray(frames, dtype=np.float64)
        if frames.ndim == 2:
            frames = frames[None]
        x, y = frames[:, :, 0], frames[:, :, 1]
    else:
        x, y = (np.asarray(p, dtype=np.float64) for p in planes)
    T, n = x.shape
    ex, ey = _edge_planes(x, y)
    L = ex * ex
    L += ey * ey
    np.sqrt(L, out=L)
    per = L.sum(axis=-1)
    cross, dot = _cross_dot(ex, ey)
    with np.errstate(invalid="ignore", divide="ignore"):
        min_edge = L.min(axis=-1) / per if n else np.zeros(T)
        if closure_ratio is not None:
            rel_closure = np.asarray(closure_ratio, dtype=np.float64)
        else:
            rel_closure = np.zeros(T) if closure is None else closure / per
        max_turn = _max_turn(cross, dot, L) if n else np.zeros(T)
    tau = _winding(ey, cross) if n else np.zeros(T, dtype=np.int64)
    unclear = ~((max_turn < np.pi - ANGLE_MARGIN) & (min_edge > 0))
    if unclear.any():  # the angle sum itself
        tau[unclear] = turns_to_turning_number(np.arctan2(cross[unclear], dot[unclear]))
    return Certificate(
        closure=np.nan_to_num(rel_closure, nan=np.inf),
        min_edge=np.nan_to_num(min_edge, nan=0.0),
        max_turn=max_turn,
        turning_number=tau,
        expected_turning_number=np.broadcast_to(
            np.asarray(expected_turning_number, dtype=np.int64), tau.shape).copy(),
    )


def _edge_planes(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Edge j = p_{j+1} - p_j (the last back to p_0) as contiguous x and y arrays (T, n)."""
    T, n = x.shape
    planes = []
    for c in (x, y):
        e = np.empty((T, n))
        np.subtract(c[:, 1:], c[:, :-1], out=e[:, :-1])
        np.subtract(c[:, 0], c[:, -1], out=e[:, -1])
        planes.append(e)
    return planes[0], planes[1]


def _cross_dot(ex: np.ndarray, ey: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cross and dot products of edges j-1 and j at every vertex j (vertex 0: edges n-1 and 0)."""
    cross = np.empty_like(ex)
    dot = np.empty_like(ex)
    tmp = np.empty_like(ex[:, 1:])
    a_x, a_y, b_x, b_y = ex[:, :-1], ey[:, :-1], ex[:, 1:], ey[:, 1:]
    np.multiply(a_x, b_y, out=cross[:, 1:])
    np.multiply(a_y, b_x, out=tmp)
    cross[:, 1:] -= tmp
    np.multiply(a_x, b_x, out=dot[:, 1:])
    np.multiply(a_y, b_y, out=tmp)
    dot[:, 1:] += tmp
    cross[:, 0] = ex[:, -1] * ey[:, 0] - ey[:, -1] * ex[:, 0]
    dot[:, 0] = ex[:, -1] * ex[:, 0] + ey[:, -1] * ey[:, 0]
    return cross, dot


#: Below -1 + this, the least cosine does not single out the largest turn (turns within
#: about 1.4e-5 rad of pi): the frame's largest turn comes from every arctangent instead.
NEAR_PI_COS = 1e-10


def _max_turn(cross: np.ndarray, dot: np.ndarray, L: np.ndarray) -> np.ndarray:
    """max_j |theta_j| per frame: the arctangent at the vertex of least cos theta_j."""
    T = L.shape[0]
    cos = np.empty_like(L)
    np.multiply(L[:, :-1], L[:, 1:], out=cos[:, 1:])
    np.multiply(L[:, -1], L[:, 0], out=cos[:, 0])
    np.divide(dot, cos, out=cos)
    j = cos.argmin(axis=1)  # a NaN (a zero-length edge) is taken first
    rows = np.arange(T)
    out = np.abs(np.arctan2(cross[rows, j], dot[rows, j]))
    # A zero-length edge, or a turn so near pi that cos cannot tell it from another
    # (1 + cos ~ delta**2 / 2 drowns in rounding below delta ~ 1e-8, wider than
    # ANGLE_MARGIN): every arctangent of that frame.
    bad = ~np.isfinite(cos[rows, j]) | (cos[rows, j] < NEAR_PI_COS - 1.0)
    if bad.any():
        out[bad] = np.abs(np.arctan2(cross[bad], dot[bad])).max(axis=-1)
    return out


def _winding(ey: np.ndarray, cross: np.ndarray) -> np.ndarray:
    """Signed crossings of the positive x axis by the steps e_{j-1} -> e_j (see :func:`certify`)."""
    below = ey <= 0
    up = np.empty_like(below)
    down = np.empty_like(below)
    # Step into vertex j (edges j-1 -> j), vertex 0 from edge n-1.
    np.greater(below[:, :-1], below[:, 1:], out=up[:, 1:])  # e_{j-1}.y <= 0 < e_j.y
    np.less(below[:, :-1], below[:, 1:], out=down[:, 1:])  # e_{j-1}.y > 0 >= e_j.y
    up[:, 0] = below[:, -1] & ~below[:, 0]
    down[:, 0] = ~below[:, -1] & below[:, 0]
    up &= cross > 0
    down &= cross < 0
    return np.count_nonzero(up, axis=1).astype(np.int64) - np.count_nonzero(down, axis=1)


def concat_certificates(certs: list[Certificate]) -> Certificate:
    """One certificate for consecutive blocks of frames."""
    return Certificate(*(np.concatenate([getattr(c, name) for c in certs])
                         for name in ("closure", "min_edge", "max_turn", "turning_number",
                                      "expected_turning_number")))
