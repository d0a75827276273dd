"""Fixed-point numbers as text, a whole animation's coordinates at once.

``"%.{d}f" % round(v, d)`` costs a Python call per number: at a few thousand
vertices per frame it was most of a frame's cost. Here every number of every
frame is formatted by array operations: with k = rint(v 10^d) (the integer
``numpy.round`` computes on the way), the text of round(v, d) with d decimals
is the decimal digits of |k| with a point d places from the right, a minus
sign when k < 0 (so -0 is written 0), and at least one digit before the point.
That holds while |k| < 2^53, where k / 10^d rounds back to k; beyond it (and
for non-finite values) the caller formats the numbers one by one, so the text
is the same in every case.

Each number is laid out in a fixed-width slot of bytes: sign, integer digits
(right-aligned), point, the d decimals, then the separator that follows it.
Bytes a number does not use (no sign, leading zeros) are NUL, and one
``bytes.translate`` per frame deletes them. A slot is built in 64-bit lanes,
each field a table lookup (the text of up to four digits, as one word)
shifted to its place, and the lanes are stored into the packed slots with
native-width writes: a handful of array operations per number, in blocks of
frames small enough to stay in cache. Integer parts of more than eight digits
or more than eight decimals take :func:`_rows_wide`, the same text by
byte-column assembly.
"""

from __future__ import annotations

import functools
from fractions import Fraction

import numpy as np

__all__ = ["fixed_rows", "coincident_neighbours", "EXACT_LIMIT"]

#: |v| 10^d below this: the integer k = rint(v 10^d) is exact and k / 10^d rounds back to it.
EXACT_LIMIT = float(2 ** 53)
#: The bytes "0000" ... "9999", one row per number below 10^4.
_DIGITS4 = np.frombuffer("".join(f"{i:04d}" for i in range(10_000)).encode("ascii"),
                         dtype=np.uint8).reshape(10_000, 4)
#: The same four bytes as one word each, so that a gather moves words, not bytes.
_DIGITS4_WORDS = _DIGITS4.view(np.uint32).reshape(-1)
#: 10^0 ... 10^19 as floats (exact).
_POW10F = 10.0 ** np.arange(20)


#: Largest |rint(v 10^d)| of the lane layout: its divisions by powers of ten are exact (:func:`_divmod_exact`).
_FAST_LIMIT = float(2 ** 49)
#: Numbers per block of frames formatted together (the working arrays stay in cache).
_BLOCK_NUMBERS = 1 << 15
#: Widest integer part and most decimals the lane layout handles (two 4-digit groups each).
_LANE_DIGITS = 8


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
    scale = 10.0 ** decimals
    top = float(np.rint(max(values.max(), -values.min()) * scale))  # max |rint(v 10^d)|; NaN if any is
    if not top < EXACT_LIMIT:  # also NaN and infinity
        return None
    wi = max(1, len(str(int(top))) - decimals)  # integer digits of the widest number
    if wi > _LANE_DIGITS or decimals > _LANE_DIGITS or not top < _FAST_LIMIT:
        return _rows_wide(values, decimals, prefix, suffix)
    layout = _Layout(wi, decimals, np.asarray(prefix, dtype=np.uint8), np.asarray(suffix, dtype=np.uint8))
    lead = chr(int(prefix[0])) if prefix[0] else ""
    out = []
    step = max(1, _BLOCK_NUMBERS // N)
    for lo in range(0, R, step):
        data = layout.slots(values[lo:lo + step], scale)
        out.extend(lead + data[r].tobytes().translate(None, b"\0").decode("ascii") for r in range(data.shape[0]))
    return out


class _Layout:
    """The slot of every number of a row: ``[sign][integer digits][.][decimals][separator]``.

    The separator of number j is ``suffix[j]`` then ``prefix[j + 1]`` (the
    row's first prefix is written before the row). The point and the
    separators are the same in every row: one constant per column and lane.
    The sign with the integer digits, and the decimals, are table words
    (already shifted to their byte offset) OR-ed into the lanes.
    """

    def __init__(self, wi: int, d: int, prefix: np.ndarray, suffix: np.ndarray) -> None:
        N = suffix.shape[0]
        sep = np.zeros((N, 2), dtype=np.uint64)
        sep[:, 0] = suffix
        sep[:-1, 1] = prefix[1:]
        # Separator bytes packed to the left: a NUL suffix followed by a prefix byte moves up.
        empty = sep[:, 0] == 0
        sep[empty, 0], sep[empty, 1] = sep[empty, 1], 0
        ws = 2 if sep[:, 1].any() else (1 if sep[:, 0].any() else 0)
        self.wi, self.d = wi, d
        self.width = 1 + wi + (1 + d if d else 0) + ws
        self.lanes = -(-self.width // 8)
        const = np.zeros((N, self.lanes), dtype=np.uint64)
        o = 1 + wi
        if d:
            _or_field(const, o, 1, np.uint64(ord(".")))
            o += 1 + d
        for c in range(ws):
            _or_field(const, o + c, 1, sep[:, c])
        self.const = const
        # Lanes holding any per-number byte (the others are constants).
        self.varying = sorted({b // 8 for b in range(0, 1 + wi + (1 + d if d else 0)) if b != 1 + wi or not d})

    def slots(self, values: np.ndarray, scale: float) -> np.ndarray:
        """The slots of a block of rows, as a ``(rows, N * width)`` uint8 array."""
        B, N = values.shape
        wi, d = self.wi, self.d
        M = B * N
        k = values.reshape(M) * scale
        np.rint(k, out=k)
        neg = k < 0
        np.abs(k, out=k)
        lanes = {lane: np.empty(M, dtype=np.uint64) for lane in self.varying}
        filled = set()

        def put(offset, width, kind, idx):
            for lane, table in _shifted(width, kind, offset):
                if lane in filled:
                    lanes[lane] |= table[idx]
                else:
                    np.take(table, idx, out=lanes[lane])
                    filled.add(lane)

        ip, fp = _divmod_exact(k, 10 ** d) if d else (k, None)
        # Sign and integer digits (right-aligned, NUL-padded; "0" when the integer part is 0).
        if wi <= 4:
            idx = ip.astype(np.intp)
            idx += neg * (10 ** wi)
            put(0, 1 + wi, "signed", idx)
        else:
            hi, low = _divmod_exact(ip, 10 ** 4)
            idx = hi.astype(np.intp)
            idx += neg * (10 ** (wi - 4))
            put(0, wi - 3, "signed lead", idx)
            idx = low.astype(np.intp)
            idx[hi > 0] += 10_000  # zero-padded when digits precede them
            put(1 + wi - 4, 4, "units+zeros", idx)
        if d:  # d decimals, zero-padded
            if d <= 4:
                put(2 + wi, d, "zeros", fp.astype(np.intp))
            else:
                hi, low = _divmod_exact(fp, 10 ** 4)
                put(2 + wi, d - 4, "zeros", hi.astype(np.intp))
                put(2 + wi + d - 4, 4, "zeros", low.astype(np.intp))
        full = []
        for lane in range(self.lanes):
            if lane in lanes:
                v = lanes[lane].reshape(B, N)
                v |= self.const[:, lane]
                full.append(v.reshape(M))
            else:
                full.append(np.broadcast_to(self.const[:, lane], (B, N)).reshape(M))
        return _pack(full, self.width).reshape(B, N * self.width)


def coincident_neighbours(frames: np.ndarray, decimals: int) -> np.ndarray:
    """(T,) bool: frames ``(T, n, 2)`` where some vertex rounds (to ``decimals``) onto the next one.

    Compares the integers rint(v 10^d), which are what :func:`fixed_rows`
    writes (equal integers, equal text); in blocks of frames, x and y apart.
    """
    T, n, _ = frames.shape
    out = np.zeros(T, dtype=bool)
    if n < 2:
        return out
    scale = 10.0 ** decimals
    step = max(1, _BLOCK_NUMBERS // (2 * n))
    for lo in range(0, T, step):
        k = frames[lo:lo + step] * scale
        np.rint(k, out=k)
        x, y = k[:, :, 0], k[:, :, 1]
        same = x[:, 1:] == x[:, :-1]
        same &= y[:, 1:] == y[:, :-1]
        out[lo:lo + step] = same.any(axis=1) | ((x[:, 0] == x[:, -1]) & (y[:, 0] == y[:, -1]))
    return out


def _divmod_exact(a: np.ndarray, p: int) -> tuple[np.ndarray, np.ndarray]:
    """floor(a / p) and a mod p for integers 0 <= a < :data:`_FAST_LIMIT` held as floats.

    With w >= 1/p the float just above or at 1/p (:func:`_reciprocal_up`), a w
    is never below the integer floor(a / p), and its excess (at most
    (a + p) 2^-51 / p, under 1/(2p) for such a) cannot reach the next
    integer: the floor of the rounded product is exact, so is the remainder.
    """
    q = a * _reciprocal_up(p)
    np.floor(q, out=q)
    r = q * float(p)
    np.subtract(a, r, out=r)
    return q, r


@functools.lru_cache(maxsize=32)
def _reciprocal_up(p: int) -> float:
    """The float nearest 1/p from above (1/p itself when exact)."""
    w = 1.0 / p
    return w if Fraction(w) >= Fraction(1, p) else float(np.nextafter(w, np.inf))


def _or_field(lanes: np.ndarray, offset: int, width: int, words) -> None:
    """OR ``words`` (little-endian bytes, ``width`` of them) into ``lanes`` at byte ``offset``."""
    lane, shift = divmod(offset, 8)
    words = np.asarray(words, dtype=np.uint64)
    if shift == 0:
        lanes[:, lane] |= words
        return
    lanes[:, lane] |= words << np.uint64(8 * shift)
    if shift + width > 8:
        lanes[:, lane + 1] |= words >> np.uint64(64 - 8 * shift)


def _pack(lanes: list, width: int) -> np.ndarray:
    """The first ``width`` bytes of every slot's lanes (each (M,) uint64), back to back: (M * width,) uint8."""
    M = lanes[0].shape[0]
    buf = np.empty(M * width, dtype=np.uint8)
    for lane, word in enumerate(lanes):
        rest = min(8, width - 8 * lane)
        done = 0
        for size in (8, 4, 2, 1):
            while rest - done >= size:
                view = np.ndarray((M,), dtype=f"<u{size}", buffer=buf, offset=8 * lane + done,
                                  strides=(width,))
                view[...] = word >> np.uint64(8 * done) if done else word  # the low bytes
                done += size
    return buf


@functools.lru_cache(maxsize=32)
def _shifted(width: int, kind: str, offset: int) -> tuple:
    """``(lane, words)`` pairs placing :func:`_table` words at byte ``offset`` of a slot's lanes."""
    words = _table(width, kind)
    lane, shift = divmod(offset, 8)
    if shift == 0:
        return ((lane, words),)
    out = [(lane, words << np.uint64(8 * shift))]
    if shift + width > 8:
        out.append((lane + 1, words >> np.uint64(64 - 8 * shift)))
    return tuple(out)


@functools.lru_cache(maxsize=32)
def _table(width: int, kind: str) -> np.ndarray:
    """Text of 0 ... 10^width - 1 in ``width`` bytes as little-endian words.

    ``zeros``: zero-padded; ``units``: right-aligned NUL-padded, 0 as "0";
    ``lead``: the same but 0 all NUL (more digits follow); ``units+zeros``:
    ``units`` then ``zeros`` (indices 10^width and up); ``signed`` and
    ``signed lead``: a sign byte (NUL) then ``units`` or ``lead`` of
    width - 1, then the same with "-" (indices 10^(width - 1) and up).
    """
    if kind == "units+zeros":
        return np.concatenate([_table(width, "units"), _table(width, "zeros")])
    if kind.startswith("signed"):
        digits = _table(width - 1, "lead" if kind == "signed lead" else "units") << np.uint64(8)
        return np.concatenate([digits, digits | np.uint64(ord("-"))])
    i = np.arange(10 ** width, dtype=np.int64)[:, None]
    place = 10 ** np.arange(width - 1, -1, -1, dtype=np.int64)  # most significant first
    digits = (i // place) % 10 + ord("0")
    if kind != "zeros":
        digits[i < place] = 0  # leading zeros
        if kind == "units":
            digits[0, -1] = ord("0")
    return (digits.astype(np.uint64) << (np.uint64(8) * np.arange(width, dtype=np.uint64))).sum(
        axis=1, dtype=np.uint64)


def _rows_wide(values: np.ndarray, decimals: int, prefix: np.ndarray, suffix: np.ndarray) -> list[str] | None:
    """:func:`fixed_rows` for any width: digits four at a time, assembled by byte columns."""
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
