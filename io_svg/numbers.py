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
    if wi > _LANE_DIGITS or decimals > _LANE_DIGITS:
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
    row's first prefix is written before the row). Each field is a table
    word OR-ed into the slot's 64-bit lanes at its byte offset.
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
        self.int_at, self.frac_at = 1, 2 + wi

    def slots(self, values: np.ndarray, scale: float) -> np.ndarray:
        """The slots of a block of rows, as a ``(rows, N * width)`` uint8 array."""
        B, N = values.shape
        wi, d = self.wi, self.d
        k = values * scale
        np.rint(k, out=k)
        neg = k < 0
        np.abs(k, out=k)
        lanes = np.empty((B, N, self.lanes), dtype=np.uint64)
        lanes[...] = self.const
        lanes = lanes.reshape(B * N, self.lanes)
        k = k.reshape(-1)
        _or_field(lanes, 0, 1, neg.reshape(-1).astype(np.uint64) * np.uint64(ord("-")))
        ip, fp = _divmod_exact(k, scale) if d else (k, None)
        # Integer digits, right-aligned, NUL-padded; "0" when the integer part is 0.
        if wi <= 4:
            _or_field(lanes, self.int_at, wi, _table(wi, "units")[ip.astype(np.intp)])
        else:
            hi, low = _divmod_exact(ip, 1e4)
            _or_field(lanes, self.int_at, wi - 4, _table(wi - 4, "lead")[hi.astype(np.intp)])
            idx = low.astype(np.intp)
            idx[hi > 0] += 10_000  # zero-padded when digits precede them
            _or_field(lanes, self.int_at + wi - 4, 4, _table(4, "units+zeros")[idx])
        if d:  # d decimals, zero-padded
            if d <= 4:
                _or_field(lanes, self.frac_at, d, _table(d, "zeros")[fp.astype(np.intp)])
            else:
                hi, low = _divmod_exact(fp, 1e4)
                _or_field(lanes, self.frac_at, d - 4, _table(d - 4, "zeros")[hi.astype(np.intp)])
                _or_field(lanes, self.frac_at + d - 4, 4, _table(4, "zeros")[low.astype(np.intp)])
        return _pack(lanes, self.width).reshape(B, N * self.width)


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


def _divmod_exact(a: np.ndarray, p: float) -> tuple[np.ndarray, np.ndarray]:
    """floor(a / p) and a mod p for integers 0 <= a < 2^53 held as floats (p a power of ten)."""
    q = a * (1.0 / p)
    np.floor(q, out=q)
    r = a - q * p  # exact: every term is an integer below 2^53
    # The product by 1/p can round across an integer: one step back or forward.
    low, high = r < 0, r >= p
    if low.any():
        q[low] -= 1.0
        r[low] += p
    if high.any():
        q[high] += 1.0
        r[high] -= p
    return q, r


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


def _pack(lanes: np.ndarray, width: int) -> np.ndarray:
    """The first ``width`` bytes of every row of ``lanes`` (M, L), back to back: (M * width,) uint8."""
    M, L = lanes.shape
    buf = np.empty(M * width, dtype=np.uint8)
    for lane in range(L):
        rest = min(8, width - 8 * lane)
        done = 0
        for size in (8, 4, 2, 1):
            while rest - done >= size:
                view = np.ndarray((M,), dtype=f"<u{size}", buffer=buf, offset=8 * lane + done,
                                  strides=(width,))
                word = lanes[:, lane] >> np.uint64(8 * done) if done else lanes[:, lane]
                view[...] = word  # truncating cast: the low bytes
                done += size
    return buf


@functools.lru_cache(maxsize=16)
def _table(width: int, kind: str) -> np.ndarray:
    """Text of 0 ... 10^width - 1 in ``width`` bytes as little-endian words.

    ``zeros``: zero-padded; ``units``: right-aligned NUL-padded, 0 as "0";
    ``lead``: the same but 0 all NUL (more digits follow); ``units+zeros``:
    ``units`` then ``zeros`` (indices 10^width and up).
    """
    if kind == "units+zeros":
        return np.concatenate([_table(width, "units"), _table(width, "zeros")])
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
