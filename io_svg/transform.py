"""SVG transform lists and viewports as 3x3 affine matrices.

svgpathtools turns a transform it cannot parse into the identity with only a
warning; regmorph parses transforms itself so that a bad one is an error
naming the element.

A matrix ``M`` maps a point ``(x, y)`` to ``M @ (x, y, 1)``. A transform list
``"A B C"`` is the product ``A @ B @ C`` (C applies first), as in SVG.
"""

from __future__ import annotations

import math
import re

import numpy as np

from morphcore.errors import InputError

__all__ = ["IDENTITY", "parse_transform", "apply", "apply_complex", "viewport_transform"]

IDENTITY = np.eye(3)

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_FUNC = re.compile(r"\s*,?\s*([A-Za-z]+)\s*\(([^()]*)\)\s*,?")
_ARGS = re.compile(_NUMBER)
_ARG_SEP = re.compile(r"^\s*(?:" + _NUMBER + r")(?:(?:\s*,\s*|\s+|(?=[+-.]))(?:" + _NUMBER + r"))*\s*$")

#: Number of arguments each transform function accepts.
_ARITY = {
    "matrix": (6,),
    "translate": (1, 2),
    "scale": (1, 2),
    "rotate": (1, 3),
    "skewX": (1,),
    "skewY": (1,),
}


def _rotation(deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _translation(tx: float, ty: float) -> np.ndarray:
    return np.array([[1.0, 0.0, tx], [0.0, 1.0, ty], [0.0, 0.0, 1.0]])


def _one(name: str, args: list[float]) -> np.ndarray:
    if name == "matrix":
        a, b, c, d, e, f = args
        return np.array([[a, c, e], [b, d, f], [0.0, 0.0, 1.0]])
    if name == "translate":
        tx = args[0]
        ty = args[1] if len(args) > 1 else 0.0
        return _translation(tx, ty)
    if name == "scale":
        sx = args[0]
        sy = args[1] if len(args) > 1 else sx
        return np.diag([sx, sy, 1.0])
    if name == "rotate":
        R = _rotation(args[0])
        if len(args) == 3:
            cx, cy = args[1], args[2]
            return _translation(cx, cy) @ R @ _translation(-cx, -cy)
        return R
    if name == "skewX":
        return np.array([[1.0, math.tan(math.radians(args[0])), 0.0], [0.0, 1.0, 0.0], [0, 0, 1.0]])
    # skewY
    return np.array([[1.0, 0.0, 0.0], [math.tan(math.radians(args[0])), 1.0, 0.0], [0, 0, 1.0]])


def parse_transform(text: str | None, where: str = "element") -> np.ndarray:
    """Parse an SVG ``transform`` attribute into a 3x3 matrix.

    Parameters
    ----------
    text : str or None
        The attribute value; None or blank means the identity.
    where : str
        The element, for error messages (e.g. ``'<g id="a">'``).

    Raises
    ------
    InputError
        Unknown function, wrong number of arguments, stray text, or a
        non-finite number; the message names ``where``.

    Examples
    --------
    >>> parse_transform("translate(10) scale(2)") @ [1, 1, 1]
    array([12.,  2.,  1.])
    """
    if text is None or not text.strip():
        return IDENTITY.copy()
    M = IDENTITY.copy()
    pos = 0
    text = text.strip()
    while pos < len(text):
        m = _FUNC.match(text, pos)
        if m is None or m.end() == pos:
            raise InputError(
                f"{where} has a transform that cannot be parsed near {text[pos:pos + 30]!r}; "
                f"expected a list of matrix(...), translate(...), scale(...), rotate(...), "
                f"skewX(...), skewY(...)"
            )
        name, argtext = m.group(1), m.group(2)
        if name not in _ARITY:
            raise InputError(
                f"{where} has an unknown transform function {name!r}; expected one of "
                f"matrix, translate, scale, rotate, skewX, skewY"
            )
        if argtext.strip() and not _ARG_SEP.match(argtext):
            raise InputError(f"{where} has transform {name}({argtext}) with arguments that are not numbers")
        args = [float(a) for a in _ARGS.findall(argtext)]
        if len(args) not in _ARITY[name]:
            want = " or ".join(str(k) for k in _ARITY[name])
            raise InputError(
                f"{where} has transform {name}(...) with {len(args)} arguments; expected {want}"
            )
        if not all(math.isfinite(a) for a in args):
            raise InputError(f"{where} has transform {name}(...) with a NaN or infinite argument")
        with np.errstate(all="ignore"):
            M = M @ _one(name, args)
        pos = m.end()
    if not np.all(np.isfinite(M)):
        raise InputError(f"{where} has a transform whose matrix overflows to a NaN or infinite value")
    return M


def apply(M: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Apply ``M`` to points ``(..., 2)``."""
    pts = np.asarray(pts, dtype=np.float64)
    return pts @ M[:2, :2].T + M[:2, 2]


def apply_complex(M: np.ndarray, z: complex) -> complex:
    """Apply ``M`` to one point given as a complex number."""
    x = M[0, 0] * z.real + M[0, 1] * z.imag + M[0, 2]
    y = M[1, 0] * z.real + M[1, 1] * z.imag + M[1, 2]
    return complex(x, y)


def viewport_transform(
    viewbox: tuple[float, float, float, float] | None,
    width: float,
    height: float,
    preserve: str | None = None,
    x: float = 0.0,
    y: float = 0.0,
) -> np.ndarray:
    """Map user coordinates of a viewBox onto a viewport (SVG 1.1, 7.8).

    ``preserve`` is the ``preserveAspectRatio`` value (default ``xMidYMid meet``).
    Without a viewBox the map is the translation by ``(x, y)``.
    """
    if viewbox is None:
        return _translation(x, y)
    vx, vy, vw, vh = viewbox
    sx, sy = width / vw, height / vh
    words = (preserve or "xMidYMid meet").split()
    align = words[0] if words else "xMidYMid"
    slice_ = len(words) > 1 and words[1] == "slice"
    if align == "none":
        return _translation(x, y) @ np.diag([sx, sy, 1.0]) @ _translation(-vx, -vy)
    s = max(sx, sy) if slice_ else min(sx, sy)
    tx = x - vx * s
    ty = y - vy * s
    if "xMid" in align:
        tx += (width - vw * s) / 2
    elif "xMax" in align:
        tx += width - vw * s
    if "YMid" in align:
        ty += (height - vh * s) / 2
    elif "YMax" in align:
        ty += height - vh * s
    return np.array([[s, 0.0, tx], [0.0, s, ty], [0.0, 0.0, 1.0]])
