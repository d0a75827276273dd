"""Elliptical arcs that are nearly straight, built without their centre.

svgpathtools builds an arc from its centre. When the radius R is huge
against the chord c, the centre lies about R away and every point of the arc
is a difference of numbers of size R, so it carries an error of about
R x 1e-16, while the arc leaves its chord by only its sagitta c^2 / 8R: from
R/c of about 1e7 the rounding is larger than the bulge (a "cusp" at 1e8, zero
area from 1e9, a wrong turning number at 1e40) and R^2 overflows past 1e154
(NaN). To rounding, such an arc is its chord.

:func:`flat_arc` builds any arc whose sweep angle is small as the cubic
Bezier with the same end points and end tangents, from the chord and the
angle alone, in the ellipse's own unit-circle frame (where the arc is a
piece of the unit circle) and mapped back linearly. For a sweep angle d the
cubic leaves the arc by about 1e-3 d^6 of the radius: below 1e-20 of the
chord for d <= :data:`FLAT_ANGLE`.
"""

from __future__ import annotations

import math

import numpy as np
from svgpathtools import CubicBezier

__all__ = ["FLAT_ANGLE", "flat_arc"]

#: Largest sweep angle (radians) of an arc built as a cubic from its chord.
FLAT_ANGLE = 1e-3


def flat_arc(E: np.ndarray, q0: complex, q1: complex, large: bool, sweep: bool) -> CubicBezier | None:
    """The arc from ``q0`` to ``q1`` as a cubic Bezier when its sweep is small, else None.

    Parameters
    ----------
    E : (2, 2) array
        The linear map from the ellipse's unit-circle frame to the document
        (transform x rotation x diag(|rx|, |ry|)).
    q0, q1 : complex
        End points in the document.
    large, sweep : bool
        The SVG arc flags (sweep: the positive-angle direction of the arc's own
        coordinates, before the transform).

    Examples
    --------
    >>> seg = flat_arc(np.eye(2) * 1e9, 0j, 10 + 0j, False, True)
    >>> round(seg.start.real, 9), round(seg.end.real, 9), abs(seg.point(0.5).imag) < 1e-6
    (0.0, 10.0, True)
    """
    if large:
        return None  # the long way round a huge ellipse: not flat
    try:
        w = np.linalg.solve(E, np.array([q1.real - q0.real, q1.imag - q0.imag]))
    except np.linalg.LinAlgError:
        return None
    c = math.hypot(w[0], w[1])
    if not (0 < c < 2 and math.isfinite(c)):
        return None  # a chord of 2 or more: the radii scale up to a half ellipse
    delta = 2 * math.asin(c / 2)
    if delta > FLAT_ANGLE:
        return None
    u = w / c
    half = -delta / 2 if sweep else delta / 2  # sweep 1: the angle grows, the arc bulges to the right

    def turned(angle: float) -> np.ndarray:
        ca, sa = math.cos(angle), math.sin(angle)
        return np.array([ca * u[0] - sa * u[1], sa * u[0] + ca * u[1]])

    k = 4 / 3 * math.tan(delta / 4)  # the cubic's handle length on the unit circle
    h0 = E @ (k * turned(half))
    h1 = E @ (k * turned(-half))
    return CubicBezier(q0, q0 + complex(h0[0], h0[1]), q1 - complex(h1[0], h1[1]), q1)
