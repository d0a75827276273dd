"""SVG lengths and viewBoxes: attribute text -> numbers in user units (px).

Used by the document walk (:mod:`io_svg.drawing`: nested viewports, ``<use>``
positions) and the outline builder (:mod:`io_svg.outline`: rect, circle and
ellipse geometry). Problems are :class:`~morphcore.errors.InputError` naming
the element and the attribute.
"""

from __future__ import annotations

import math
import re

from morphcore.errors import InputError

__all__ = ["UNITS", "NUMBER", "length", "viewbox"]

#: px per unit (CSS: 96 px per inch; em/ex at a 16 px font).
UNITS = {"": 1.0, "px": 1.0, "pt": 4 / 3, "pc": 16.0, "mm": 96 / 25.4, "cm": 96 / 2.54,
         "in": 96.0, "em": 16.0, "ex": 8.0}
_LENGTH = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(px|pt|pc|mm|cm|in|em|ex|%)?\s*$",
                     re.IGNORECASE)
#: One number in a list attribute (points, viewBox).
NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


def length(text: str | None, where: str, attr: str, ref: float = 100.0,
           default: float | None = 0.0) -> float | None:
    """A length attribute in px; ``%`` is relative to ``ref``; absent: ``default``.

    >>> length("2mm", "<rect>", "width") == 2 * 96 / 25.4
    True
    >>> length("50%", "<rect>", "width", ref=24)
    12.0
    """
    if text is None or not str(text).strip():
        return default
    m = _LENGTH.match(str(text))
    if m is None:
        raise InputError(f"{where} has {attr}={text!r}; expected a number with an optional unit")
    value = float(m.group(1))
    unit = m.group(2) or ""
    if not math.isfinite(value):
        raise InputError(f"{where} has {attr}={text!r}, which is not finite")
    if unit == "%":
        return value / 100.0 * ref
    return value * UNITS[unit]


def viewbox(text: str | None, where: str) -> tuple[float, float, float, float] | None:
    """``viewBox`` as (min-x, min-y, width, height); None when absent or of no size."""
    if text is None or not text.strip():
        return None
    nums = NUMBER.findall(text)
    if len(nums) != 4:
        raise InputError(f"{where} has viewBox={text!r}; expected four numbers")
    vb = tuple(float(v) for v in nums)
    if not all(math.isfinite(v) for v in vb) or vb[2] <= 0 or vb[3] <= 0:
        return None  # a viewBox with zero or negative size is ignored (SVG 1.1)
    return vb  # type: ignore[return-value]
