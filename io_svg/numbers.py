"""Fixed-point numbers as text, a whole animation's coordinates at once.

``"%.{d}f" % round(v, d)`` costs a Python call per number: at a few thousand
vertices per frame it was most of a frame's cost. Here every number of every
frame is formatted by array operations: with k = rint(v 10^d) (the integer
``numpy.round`` computes on the way), the text of round(v, d) with d decimals
is the decimal digits of |k| with a point d places from the right, a minus
sign when k < 0 (so -0 is written 0), and at least one digit before the point.
That holds while |k| < 2^53, where k / 10^d rounds back to k; beyond it (and
for non-finite values) the numbers are formatted one by one as before, so the
text is the same in every case.

The digits come four at a time from a table of "0000" ... "9999"; each number
is laid out in a fixed-width row of bytes (prefix, sign, digits, point,
digits, suffix) whose unused bytes (leading zeros, no sign, no prefix) are
NUL, and one ``bytes.translate`` per frame deletes them.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fixed_rows", "EXACT_LIMIT"]

#: |v| 10^d below this: the integer k = rint(v 10^d) is exact and k / 10^d rounds back to it.
EXACT_LIMIT = float(2 ** 53)
#: The bytes "0000" ... "9999", one row per number below 10^4.
_DIGITS4 = np.frombuffer("".join(f"{i:04d}" for i in range(10_000)).encode("ascii"),
                         dtype=np.uint8).reshape(10_000, 4)
#: The same four bytes as one word each, so that a gather moves words, not bytes.
_DIGITS4_WORDS = _DIGITS4.view(np.uint32).reshape(-1)
#: 10^0 ... 10^19 as floats (exact).
_POW10F = 10.0 ** np.arange(20)


def fixed_rows(values: np.ndarray, decimals: int, prefix: np.ndarray, suffix: np.ndarray) -> list[str] | None:
    """Each row of ``values`` as one string of its numbers with ``decimals`` decimals.

    ``values`` is ``(R, N)``; number j of every row is preceded by the byte
    ``prefix[j]`` (0 for none) and followed by ``suffix[j]`` (0 for none).
    Returns the R strings, or None when some number is not finite or too
    large for exact integer digits (the caller formats those rows itself).

    Examples
    --------
    >>> v = np.array([[1.25, -0.0004, 12.5, 3.0]])
    >>> fixed_rows(v, 3, np.array([77, 0, 0, 0]), np.array([32, 76, 32, 90]))
    ['M1.250 0.000L12.500 3.000Z']
    """
    R, N = values.shape
    if R * N == 0:
        return [""] * R
    k = values * (10.0 ** decimals)  # the product numpy.round rounds
    np.rint(k, out=k)
    neg = k < 0
    np.abs(k, out=k)
    top = float(k.max())
    if not top < EXACT_LIMIT:  # also NaN and infinity
        return None
    a = k.astype(np.int64).reshape(-1)
    # Digits of |k|: at least decimals + 1 (one before the point), in groups of four.
    ndig = max(decimals + 1, len(str(int(top))))
    groups = -(-ndig // 4)
    width = 4 * groups
    G = np.empty((a.size, groups), dtype=np.int64)
    rest = a
    for g in range(groups - 1, 0, -1):
        q = rest // 10_000
        G[:, g] = rest - q * 10_000
        rest = q
    G[:, 0] = rest
    digits = np.take(_DIGITS4_WORDS, G).view(np.uint8).reshape(a.size, width)
    wi = width - decimals  # integer columns
    point = 1 if decimals > 0 else 0
    cols = 2 + width + point + 1  # prefix, sign, digits, point, suffix
    # Bytes left 0 are dropped at the end (bytes.translate), so a row needs no
    # length: leading zeros (all but the last integer digit), a missing sign or
    # prefix or suffix are simply 0.
    rows = np.empty((R, N, cols), dtype=np.uint8)
    rows[:, :, 0] = prefix.astype(np.uint8)
    np.multiply(neg, 45, out=rows[:, :, 1], casting="unsafe")  # "-"
    flat = rows.reshape(a.size, cols)
    # Integer digit c (of width digits) is a leading zero iff |k| < 10^(width - 1 - c).
    lead = k.reshape(-1, 1) >= _POW10F[width - 1:decimals:-1]
    np.multiply(digits[:, :wi - 1], lead, out=flat[:, 2:1 + wi], casting="unsafe")
    flat[:, 1 + wi] = digits[:, wi - 1]
    if point:
        flat[:, 2 + wi] = 46  # "."
        flat[:, 3 + wi:3 + wi + decimals] = digits[:, wi:]
    rows[:, :, -1] = suffix.astype(np.uint8)
    data = rows.reshape(R, -1)
    return [data[r].tobytes().translate(None, b"\0").decode("ascii") for r in range(R)]
