"""Certificates of regularity, checked from a frame's own vertices (SPEC 2.2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .polygon import edge_lengths, external_angles, turns_to_turning_number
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


def certify(frames: ArrayLike, expected_turning_number: int | ArrayLike,
            closure: np.ndarray | None = None) -> Certificate:
    """Check frames ``(T, n, 2)`` from their vertices.

    ``expected_turning_number`` is one int for every frame or a (T,) array.
    ``closure`` is the gap |p_n - p_0| left by rebuilding each frame from its
    edges, in the frames' units; without it the frames count as closed (their
    last edge is implied).
    """
    frames = np.asarray(frames, dtype=np.float64)
    if frames.ndim == 2:
        frames = frames[None]
    L = edge_lengths(frames)
    per = L.sum(axis=-1)
    theta = external_angles(frames)
    with np.errstate(invalid="ignore", divide="ignore"):
        min_edge = L.min(axis=-1) / per
        rel_closure = np.zeros(len(frames)) if closure is None else closure / per
    tau = turns_to_turning_number(theta)
    return Certificate(
        closure=np.nan_to_num(rel_closure, nan=np.inf),
        min_edge=np.nan_to_num(min_edge, nan=0.0),
        max_turn=np.abs(theta).max(axis=-1),
        turning_number=tau,
        expected_turning_number=np.broadcast_to(
            np.asarray(expected_turning_number, dtype=np.int64), tau.shape).copy(),
    )


def concat_certificates(certs: list[Certificate]) -> Certificate:
    """One certificate for consecutive blocks of frames."""
    return Certificate(*(np.concatenate([getattr(c, name) for c in certs])
                         for name in ("closure", "min_edge", "max_turn", "turning_number",
                                      "expected_turning_number")))
