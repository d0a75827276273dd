"""Edge angles of source and target, and the integer k* of (5.6).

The edge-angle functions phi^0, phi^1 are each defined only up to a multiple of
2 pi. Interpolating them needs one consistent choice: phi^0 keeps its principal
start value, phi^1 is shifted by 2 pi k* where k* minimises the work in angle
space (5.6) weighted by the average unit edge lengths.
"""

from __future__ import annotations

import numpy as np

__all__ = ["k_star", "aligned_angles"]


def k_star(phi0: np.ndarray, phi1: np.ndarray, w: np.ndarray) -> int:
    """The integer k minimising sum_j w_j (phi1_j + 2 pi k - phi0_j)^2, eq. (5.6).

    The objective is a parabola in k with its vertex at
    k = sum w (phi0 - phi1) / (2 pi sum w); the best integer is the nearest one.
    numpy's round-half-to-even is symmetric (round(-x) == -round(x)), which keeps
    the morph time-reversible even on an exact tie.

    >>> import numpy as np
    >>> k_star(np.zeros(3), np.full(3, 2 * np.pi), np.ones(3))
    -1
    """
    m = float(np.dot(w, phi0 - phi1) / (2 * np.pi * np.sum(w)))
    return int(np.round(m))


def aligned_angles(
    phi0: np.ndarray, phi1: np.ndarray, w: np.ndarray
) -> tuple[np.ndarray, int]:
    """Return phi1 + 2 pi k* and k* (see :func:`k_star`)."""
    k = k_star(phi0, phi1, w)
    return phi1 + 2 * np.pi * k, k
