"""Easing: how animation time maps to morph time.

An easing is a monotone map E: [0, 1] -> [0, 1] with E(0) = 0 and E(1) = 1 from
the fraction tau of the animation's duration to the morph parameter t.
``ease-in-out`` is CSS's ``cubic-bezier(0.42, 0, 0.58, 1)``: the curve
B(u) = (x(u), y(u)) with control points (0, 0), (0.42, 0), (0.58, 1), (1, 1),
read as t = y(u) at tau = x(u).

Two uses:

- Frame sequences (PNG, GIF, static SVG frames) are shown at equal intervals,
  so the morph is evaluated at non-uniform times t_f = E(f / (T - 1))
  (:func:`sequence_times`).
- The animated SVG keeps its frames at uniform t_f = f / (T - 1) and eases
  the clock instead (:func:`smil_timing`): keyframe f sits at key time
  tau_f = E^{-1}(t_f) and the interval between keyframes f and f + 1 gets the
  keySpline that is exactly the piece u in [u_f, u_{f+1}] of B, rescaled to
  the unit square. One spline per interval would otherwise ease every
  interval on its own (the motion would stop at every keyframe); the pieces
  together are the one global curve.
"""

from __future__ import annotations

import numpy as np

__all__ = ["EASINGS", "EASE_IN_OUT", "ease", "inverse_ease", "sequence_times", "smil_timing"]

#: Valid ``--easing`` values.
EASINGS = ("linear", "ease-in-out")
#: Inner control points (x1, y1, x2, y2) of CSS ease-in-out.
EASE_IN_OUT = (0.42, 0.0, 0.58, 1.0)
#: Bisection steps when inverting a Bezier component (2**-60: below float64 resolution).
_BISECT = 60


def _bezier(c1: float, c2: float, u: np.ndarray) -> np.ndarray:
    """One component of the cubic Bezier with end values 0, 1 and inner values c1, c2."""
    v = 1.0 - u
    return 3.0 * v * v * u * c1 + 3.0 * v * u * u * c2 + u * u * u


def _solve(c1: float, c2: float, value: np.ndarray) -> np.ndarray:
    """u with component(u) = value for a monotone component, by bisection."""
    lo = np.zeros_like(value)
    hi = np.ones_like(value)
    for _ in range(_BISECT):
        mid = 0.5 * (lo + hi)
        below = _bezier(c1, c2, mid) < value
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def _check(easing: str) -> None:
    if easing not in EASINGS:
        raise ValueError(f"{easing!r} is not a valid easing option, must be one of {', '.join(EASINGS)}")


def ease(tau, easing: str = "ease-in-out") -> np.ndarray:
    """Morph time t = E(tau) for animation fractions ``tau`` in [0, 1].

    Examples
    --------
    >>> [round(float(v), 6) for v in ease([0.0, 0.5, 1.0])]
    [0.0, 0.5, 1.0]
    >>> float(ease(0.1)) < 0.1 < float(ease(0.9, "linear")) + 0.1
    True
    """
    return _through(tau, easing, inverse=False)


def inverse_ease(t, easing: str = "ease-in-out") -> np.ndarray:
    """Animation fraction tau with E(tau) = t (the inverse of :func:`ease`)."""
    return _through(t, easing, inverse=True)


def _through(values, easing: str, *, inverse: bool) -> np.ndarray:
    """E(values), or its inverse: the inverse swaps the curve's x and y components."""
    _check(easing)
    values = np.clip(np.asarray(values, dtype=np.float64), 0.0, 1.0)
    if easing == "linear":
        return values
    x1, y1, x2, y2 = EASE_IN_OUT
    if inverse:
        x1, y1, x2, y2 = y1, x1, y2, x2
    return _bezier(y1, y2, _solve(x1, x2, values))


def sequence_times(count: int, easing: str = "linear") -> np.ndarray:
    """Morph times of ``count`` frames shown at equal intervals."""
    tau = np.linspace(0.0, 1.0, count)
    t = ease(tau, easing)
    t[0], t[-1] = 0.0, 1.0  # exact ends: the first and last frames are the inputs
    return t


def _blossom(c: tuple[float, float, float, float], a: float, b: float, d: float) -> float:
    """The blossom f(a, b, d) of the cubic with Bezier values c (de Casteljau, one level each)."""
    p = [(1 - a) * c[i] + a * c[i + 1] for i in range(3)]
    q = [(1 - b) * p[i] + b * p[i + 1] for i in range(2)]
    return (1 - d) * q[0] + d * q[1]


def smil_timing(times: np.ndarray, easing: str = "linear") -> tuple[np.ndarray, str | None]:
    """Key times and keySplines that play frames at morph ``times`` with ``easing``.

    Parameters
    ----------
    times : (T,) increasing array in [0, 1], first 0 and last 1
        Morph times of the keyframes.
    easing : {"linear", "ease-in-out"}

    Returns
    -------
    key_times : (T,) array
        Where each keyframe sits on the animation clock (fractions of the duration).
    key_splines : str or None
        ``"x1 y1 x2 y2;..."``, one per interval, for ``calcMode="spline"``;
        None for linear easing.

    Examples
    --------
    >>> kt, ks = smil_timing(np.array([0.0, 0.5, 1.0]), "ease-in-out")
    >>> [round(float(v), 6) for v in kt]
    [0.0, 0.5, 1.0]
    >>> ks
    '0.42 0 0.71 0.5;0.29 0.5 0.58 1'
    """
    times = np.asarray(times, dtype=np.float64)
    _check(easing)
    if easing == "linear":
        return times.copy(), None
    x1, y1, x2, y2 = EASE_IN_OUT
    u = _solve(y1, y2, times)
    u[0], u[-1] = 0.0, 1.0
    key_times = _bezier(x1, x2, u)
    cx, cy = (0.0, x1, x2, 1.0), (0.0, y1, y2, 1.0)
    splines = []
    for a, b in zip(u[:-1].tolist(), u[1:].tolist()):
        pts = []
        for c in (cx, cy):
            q0, q1 = _blossom(c, a, a, a), _blossom(c, a, a, b)
            q2, q3 = _blossom(c, a, b, b), _blossom(c, b, b, b)
            span = q3 - q0
            pts.append([(q1 - q0) / span, (q2 - q0) / span] if span > 0 else [1 / 3, 2 / 3])
        # SMIL wants every control value in [0, 1]; the pieces of this monotone
        # curve stay inside up to rounding.
        vals = [pts[0][0], pts[1][0], pts[0][1], pts[1][1]]
        splines.append(" ".join(_num(min(1.0, max(0.0, v))) for v in vals))
    return key_times, ";".join(splines)


def _num(v: float) -> str:
    s = f"{v:.6f}".rstrip("0").rstrip(".")
    return s if s not in ("", "-0") else "0"
