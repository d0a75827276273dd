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


def certify(frames: ArrayLike, expected_turning_number: int | ArrayLike, closure: np.ndarray | None = None, *,
            closure_ratio: np.ndarray | None = None) -> Certificate:
    """Check frames ``(T, n, 2)`` from their vertices.

    ``expected_turning_number`` is one int for every frame or a (T,) array.
    ``closure`` is the gap |p_n - p_0| left by rebuilding each frame from its
    edges, in the frames' units; ``closure_ratio`` the same gap already
    divided by the perimeter (the rebuild of a unit-perimeter frame knows it,
    so no second pass over the edges is needed); without either the frames
    count as closed (their last edge is implied).

    One pass over the edges, in separate x and y planes (contiguous, so every
    operation vectorises): lengths sqrt(x^2 + y^2) (coordinates are within
    ``COORDINATE_LIMIT``, so squares neither overflow nor underflow), and the
    turns theta_j = atan2(cross, dot) of consecutive edges.
    """
    frames = np.asarray(frames, dtype=np.float64)
    if frames.ndim == 2:
        frames = frames[None]
    T, n, _ = frames.shape
    ex, ey = _edge_planes(frames)
    L = np.sqrt(ex * ex + ey * ey)
    per = L.sum(axis=-1)
    theta = _turns(ex, ey)
    with np.errstate(invalid="ignore", divide="ignore"):
        min_edge = L.min(axis=-1) / per if n else np.zeros(T)
        if closure_ratio is not None:
            rel_closure = np.asarray(closure_ratio, dtype=np.float64)
        else:
            rel_closure = np.zeros(T) if closure is None else closure / per
    tau = turns_to_turning_number(theta)
    return Certificate(
        closure=np.nan_to_num(rel_closure, nan=np.inf),
        min_edge=np.nan_to_num(min_edge, nan=0.0),
        max_turn=np.abs(theta).max(axis=-1) if n else np.zeros(T),
        turning_number=tau,
        expected_turning_number=np.broadcast_to(
            np.asarray(expected_turning_number, dtype=np.int64), tau.shape).copy(),
    )


def _edge_planes(frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Edge j = p_{j+1} - p_j (the last back to p_0) as contiguous x and y arrays (T, n)."""
    T, n, _ = frames.shape
    planes = []
    for axis in (0, 1):
        c = frames[:, :, axis]
        e = np.empty((T, n))
        np.subtract(c[:, 1:], c[:, :-1], out=e[:, :-1])
        np.subtract(c[:, 0], c[:, -1], out=e[:, -1])
        planes.append(e)
    return planes[0], planes[1]


def _turns(ex: np.ndarray, ey: np.ndarray) -> np.ndarray:
    """theta_j, the turn at vertex j from edge j-1 to edge j: atan2(cross, dot), in [-pi, pi]."""
    cross = np.empty_like(ex)
    dot = np.empty_like(ex)
    # Vertices 1 .. n-1: edges j-1 and j side by side; vertex 0: edges n-1 and 0.
    a_x, a_y, b_x, b_y = ex[:, :-1], ey[:, :-1], ex[:, 1:], ey[:, 1:]
    np.subtract(a_x * b_y, a_y * b_x, out=cross[:, 1:])
    np.add(a_x * b_x, a_y * b_y, out=dot[:, 1:])
    cross[:, 0] = ex[:, -1] * ey[:, 0] - ey[:, -1] * ex[:, 0]
    dot[:, 0] = ex[:, -1] * ex[:, 0] + ey[:, -1] * ey[:, 0]
    return np.arctan2(cross, dot, out=cross)


def concat_certificates(certs: list[Certificate]) -> Certificate:
    """One certificate for consecutive blocks of frames."""
    return Certificate(*(np.concatenate([getattr(c, name) for c in certs])
                         for name in ("closure", "min_edge", "max_turn", "turning_number",
                                      "expected_turning_number")))
