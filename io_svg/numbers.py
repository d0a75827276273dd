"""Short path data: integer coordinates as the fewest characters SVG reads back exactly.

regmorph writes coordinates rounded to a number of decimals d, as integers
k = rint(v 10^d) (relative coordinates are differences of these integers, so
rounding never accumulates along a path). :func:`compact_rows` writes a whole
animation's integers at once by array operations: each number is the digits of
|k| with a point d places from the right, then

- trailing zeros of the fraction are dropped, and the point with them (``3``,
  not ``3.00``), and a zero integer part too (``.5``, ``-.25``; ``0`` for 0);
- no separator before a minus sign, nor between a number with a point and one
  that starts with a point (``.5.25`` is 0.5 then 0.25 to every SVG parser);
  elsewhere one space; command letters (``m``, ``l``, ``z``...) need none.

Most numbers of a path are small relative moves: in big jobs every |k| below 10^5
takes its whole text (and whether it has or starts with a point) from one table
built once per number of decimals. The other digits come four at a time from a
table of "0000" ... "9999". Each number is laid out in one 8-byte word (sign or
separator, then its characters; marks before them in the few columns with a
command letter; a second word in the columns with a longer number) whose unused
bytes are NUL, and one ``bytes.translate`` per block of rows deletes them. :func:`compact_text` is the same text one number at a
time (for integers beyond the exact range of the arrays).
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["compact_rows", "compact_text", "rounded_ints", "EXACT_LIMIT", "MAX_DECIMALS"]

#: |k| below this: k is exact in a float and in the digit arrays.
EXACT_LIMIT = 2 ** 53
#: Most decimals :func:`compact_rows` lays out (10^d stays an exact int64).
MAX_DECIMALS = 17
#: The bytes "0000" ... "9999", one row per number below 10^4.
_DIGITS4 = np.frombuffer("".join(f"{i:04d}" for i in range(10_000)).encode("ascii"),
                         dtype=np.uint8).reshape(10_000, 4)
#: The same four bytes as one word each, so that a gather moves words, not bytes.
_DIGITS4_WORDS = _DIGITS4.view(np.uint32).reshape(-1)
#: 10^0 ... 10^18 as int64 (exact).
_POW10 = 10 ** np.arange(19, dtype=np.int64)
_SPACE, _MINUS, _POINT = 32, 45, 46


def compact_rows(ints: np.ndarray, decimals: int, prefix: np.ndarray, suffix: np.ndarray) -> list[str] | None:
    """Each row of integers ``ints`` (R, N) as the text of its numbers k / 10^decimals.

    Number j of every row is preceded by the byte ``prefix[j]`` (0 for none, else
    a command letter: no separator then) and followed by ``suffix[j]`` (0 for
    none). Returns None when some |k| is not below :data:`EXACT_LIMIT` or
    ``decimals`` is above :data:`MAX_DECIMALS` (use :func:`compact_text`).

    Examples
    --------
    >>> k = np.array([[125, -4, 1250, 3, 0, -30]])
    >>> compact_rows(k, 2, np.array([109, 0, 0, 0, 0, 0]), np.array([0, 0, 0, 0, 0, 122]))
    ['m1.25-.04 12.5.03 0-.3z']
    """
    R, N = ints.shape
    if R * N == 0:
        return [""] * R
    if decimals > MAX_DECIMALS:
        return None
    a = np.asarray(ints, dtype=np.int64).reshape(-1)
    m = np.abs(a)
    top = int(m.max())
    if not top < EXACT_LIMIT:
        return None
    a, m = a.reshape(R, N), m.reshape(R, N)
    step = max(1, _BLOCK_VALUES // N)  # rows at a time: the temporaries stay in cache, bounded
    if decimals <= _SHORT_DECIMALS and top < _SHORT_WHOLE * 10 ** decimals:
        table = R * N >= _TABLE_MIN_VALUES  # enough numbers to pay for the table of moves
        return [text for lo in range(0, R, step)
                for text in _short_rows(a[lo:lo + step], m[lo:lo + step], decimals, prefix, suffix, table)]
    ndig = max(decimals + 1, len(str(top)))
    return [text for lo in range(0, R, step)
            for text in _long_rows(a[lo:lo + step], m[lo:lo + step], decimals, prefix, suffix, ndig)]


def _long_rows(a: np.ndarray, m: np.ndarray, decimals: int, prefix, suffix, ndig: int) -> list[str]:
    """:func:`compact_rows` of the rows ``a`` (R, N) (``m`` = |a|), every number written in
    ``ndig`` digit places before the unused ones are dropped (the same for every block)."""
    R, N = a.shape
    a, m = a.reshape(-1), m.reshape(-1)
    scale = int(_POW10[decimals])
    groups = -(-ndig // 4)
    width = 4 * groups
    G = np.empty((a.size, groups), dtype=np.int64)
    rest = m
    for g in range(groups - 1, 0, -1):
        q = rest // 10_000
        G[:, g] = rest - q * 10_000
        rest = q
    G[:, 0] = rest
    digits = np.take(_DIGITS4_WORDS, G).view(np.uint8).reshape(a.size, width)
    wi = width - decimals  # integer columns
    point = 1 if decimals > 0 else 0
    cols = 3 + width + point + 1  # prefix, separator, sign, digits, point, suffix
    rows = np.zeros((a.size, cols), dtype=np.uint8)
    pre = np.tile(np.asarray(prefix, dtype=np.uint8), R)
    rows[:, 0] = pre
    neg = a < 0
    frac = m % scale
    has_point = frac != 0
    starts_point = (m < scale) & (m != 0)
    # A separator unless a command letter, a minus sign, or ".5" after a number with a point.
    after_point = np.zeros(a.size, dtype=bool)
    after_point[1:] = has_point[:-1]
    after_point.reshape(R, N)[:, 0] = False  # rows are separate texts
    sep = (pre == 0) & ~neg & ~(starts_point & after_point)
    np.multiply(sep, _SPACE, out=rows[:, 1], casting="unsafe")
    np.multiply(neg, _MINUS, out=rows[:, 2], casting="unsafe")
    # Integer digit c (of width digits) is kept iff |k| >= 10^(width - 1 - c); the last
    # one also for k = 0 (written "0").
    mf = m.astype(np.float64).reshape(-1, 1)  # exact: m < 2^53
    lead = mf >= (10.0 ** np.arange(width - 1, decimals - 1, -1))
    lead[:, -1] |= m == 0
    np.multiply(digits[:, :wi], lead, out=rows[:, 3:3 + wi], casting="unsafe")
    if point:
        np.multiply(has_point, _POINT, out=rows[:, 3 + wi], casting="unsafe")
        # Fraction digit c is kept iff some digit from c on is not 0: k mod 10^(d - c) != 0.
        keep = (m.reshape(-1, 1) % _POW10[decimals:0:-1]) != 0
        np.multiply(digits[:, wi:], keep, out=rows[:, 4 + wi:4 + wi + decimals], casting="unsafe")
    rows[:, -1] = np.tile(np.asarray(suffix, dtype=np.uint8), R)
    data = rows.reshape(R, -1)
    return [data[r].tobytes().translate(None, b"\0").decode("ascii") for r in range(R)]


#: Numbers with at most this many decimals and an integer part below _SHORT_WHOLE are
#: written by :func:`_short_rows`: at most 4 + 1 + 8 characters, from tables; with at most
#: _TABLE_DECIMALS decimals the fraction comes from one table of all fractions.
_SHORT_DECIMALS = 8
_SHORT_WHOLE = 10_000
_TABLE_DECIMALS = 4
#: Numbers per block of rows written together.
_BLOCK_VALUES = 1 << 17


@functools.lru_cache(maxsize=1)
def _whole_words():
    """The integer parts 0 ... 9999 as little-endian words of their ASCII digits ("" for 0),
    and their lengths."""
    return _words([str(i).encode() if i else b"" for i in range(_SHORT_WHOLE)])


@functools.lru_cache(maxsize=8)
def _fraction_words(decimals: int):
    """The fractions 0 ... 10^decimals - 1 as words of "." and their digits without trailing
    zeros ("" for 0), and their lengths."""
    return _words([b"." + str(f).rjust(decimals, "0").rstrip("0").encode() if f else b""
                   for f in range(10 ** decimals)])


def _words(texts):
    raw = b"".join(t.ljust(8, b"\0") for t in texts)
    return np.frombuffer(raw, dtype="<u8").copy(), np.array([len(t) for t in texts], dtype=np.uint64)


#: The digit table as one word per group (the high four bytes zero).
_DIGITS4_U64 = _DIGITS4_WORDS.astype(np.uint64)
#: Each group of four digits as a word: the digits, and in the top byte how many are left
#: without the trailing zeros (0 for 0000).
_GROUPS = _DIGITS4_U64 | (np.array([len(f"{i:04d}".rstrip("0")) for i in range(10_000)],
                                   dtype=np.uint64) << np.uint64(56))
#: The low k bytes of a word, k = 0 ... 8.
_BYTE_MASKS = np.array([(1 << (8 * k)) - 1 for k in range(9)], dtype=np.uint64)


def _short_rows(a: np.ndarray, m: np.ndarray, decimals: int, prefix, suffix, table: bool = True) -> list[str]:
    """:func:`compact_rows` for numbers of at most :data:`_SHORT_DECIMALS` decimals and an
    integer part below :data:`_SHORT_WHOLE`: each number is one 8-byte word, all rows at
    once, and one ``bytes.translate`` deletes the NUL padding of the whole block.

    A number's word is its sign or separator, then up to seven characters; in the
    columns with marks (the suffix of the number before, or a prefix) the suffix, the
    prefix, the sign or separator, then up to five. Columns with a longer number get
    a second word for up to eight more.

    With at most :data:`_TABLE_MAX_DECIMALS` decimals and ``table`` (enough numbers), every |k|
    below :data:`_SMALL` (the relative moves, mostly) takes its text and flags from
    one table (:func:`_small_table`): two gathers instead of the arithmetic of
    :func:`_texts`, which only the others go through."""
    R, N = a.shape
    neg = a < 0
    pre = np.asarray(prefix, dtype=np.uint64)
    marks = np.zeros(N, dtype=np.uint64)  # the suffix of the number before, then the prefix
    marks[1:] = np.asarray(suffix, dtype=np.uint64)[:-1]
    marked = (marks != 0) | (pre != 0)
    marks_len = int(np.count_nonzero(marks)) + int(np.count_nonzero(pre))
    marks |= pre << np.uint64(8)
    shift = np.where(marked, np.uint64(24), np.uint64(8))  # where the text starts, per column
    room = np.where(marked, 5, 7).astype(np.uint8)  # its characters in the first word
    if decimals <= _TABLE_MAX_DECIMALS and table:
        words, flags = _small_table(decimals)
        t0 = np.take(words, m, mode="clip")  # |k| >= _SMALL: the last entry, replaced below
        info = np.take(flags, m, mode="clip")
        big = np.flatnonzero(m >= words.size)
        if big.size:
            bt0, bt1, blen, bil = _texts(m.reshape(-1)[big], decimals)
            t0.reshape(-1)[big] = bt0
            info.reshape(-1)[big] = _flag_bits(blen, bil)
        length = info & np.uint8(15)
        has_point = (info >> np.uint8(4)) & np.uint8(1)
        starts_point = info >> np.uint8(5)
        t1 = None  # zero but for the big ones (the table's texts fit one word)
    else:
        t0, t1, length, il = _texts(m, decimals)
        has_point = (length > il).view(np.uint8)
        starts_point = (il == 0).view(np.uint8) & has_point
        length = length.astype(np.uint8)
    wide = (length > room).any(axis=0)  # columns with a number longer than its first word holds
    w0 = t0 << np.uint64(8)
    marked_at = np.flatnonzero(marked)
    if marked_at.size:
        w0[:, marked_at] = t0[:, marked_at] << np.uint64(24)
    # A separator unless a prefix, a minus sign, or ".5" right after a number with a point.
    nosep = starts_point
    nosep[:, 1:] &= has_point[:, :-1]
    nosep[:, 0] = 0
    nosep |= neg.view(np.uint8)
    nosep |= (pre != 0).view(np.uint8)
    head = nosep ^ np.uint8(1)  # the separator " " (never with a minus sign: "-" needs none)
    head *= np.uint8(_SPACE)
    head |= neg.view(np.uint8) * np.uint8(_MINUS)
    head_word = head.astype(np.uint64)
    if marked_at.size:  # there it is byte 2, after the marks
        head_word[:, marked_at] <<= np.uint64(16)
    w0 |= head_word
    w0 |= marks
    row_len = (length.sum(axis=1, dtype=np.int64) + np.count_nonzero(head, axis=1) + marks_len).tolist()
    if wide.any():
        cols = np.flatnonzero(wide)
        sc = shift[cols]
        rest = t0[:, cols] >> (np.uint64(64) - sc)
        if t1 is None:
            if big.size:
                col_at = np.full(N, -1, dtype=np.intp)
                col_at[cols] = np.arange(cols.size)
                r_, c_ = np.divmod(big, N)
                inside = col_at[c_] >= 0
                rest[r_[inside], col_at[c_[inside]]] |= bt1[inside] << sc[col_at[c_[inside]]]
        else:
            rest |= t1[:, cols] << sc
        if cols.size == N:
            out = np.empty((R, N, 2), dtype=np.uint64)
            out[:, :, 0] = w0
            out[:, :, 1] = rest
        else:  # the runs of columns between wide ones, each wide one followed by its second word
            out = np.empty((R, N + cols.size), dtype=np.uint64)
            lo = 0
            for i, c in enumerate(cols.tolist()):
                out[:, lo + i:c + 1 + i] = w0[:, lo:c + 1]
                out[:, c + 1 + i] = rest[:, i]
                lo = c + 1
            out[:, lo + cols.size:] = w0[:, lo:]
    else:
        out = w0
    flat = out.tobytes().translate(None, b"\0").decode("ascii")
    end = chr(int(suffix[-1])) if suffix[-1] else ""
    rows, at = [], 0
    for n in row_len:
        rows.append(flat[at:at + n] + end)
        at += n
    return rows


#: |k| below this take their text from :func:`_small_table` (at most seven characters with
#: at most :data:`_TABLE_MAX_DECIMALS` decimals), when a job has at least
#: :data:`_TABLE_MIN_VALUES` numbers (smaller jobs do not pay for the table).
_SMALL = 100_000
_TABLE_MAX_DECIMALS = 6
_TABLE_MIN_VALUES = 1 << 15


def _flag_bits(length: np.ndarray, il: np.ndarray) -> np.ndarray:
    """Per number: its length (bits 0-3), whether it has a point (bit 4), whether it starts
    with one (bit 5), as uint8."""
    has_point = length > il
    bits = length.astype(np.uint8)
    bits |= has_point.view(np.uint8) << np.uint8(4)
    bits |= ((il == 0) & has_point).view(np.uint8) << np.uint8(5)
    return bits


@functools.lru_cache(maxsize=8)
def _small_table(decimals: int):
    """The text words (as :func:`_texts` has them) and flags (:func:`_flag_bits`)
    of every |k| below :data:`_SMALL` (and below 10^4 in whole units), from :func:`_texts` itself."""
    t0, _, length, il = _texts(np.arange(min(_SMALL, _SHORT_WHOLE * 10 ** decimals), dtype=np.int64), decimals)
    return t0, _flag_bits(length, il)


def _texts(m: np.ndarray, decimals: int):
    """The text of each |k| / 10^decimals (:func:`_short_rows`) as two little-endian words
    (characters 0-7 and 8-12), its length and the length of its integer part."""
    whole, whole_len = _whole_words()
    scale = 10 ** decimals
    ip = m // scale
    fp = m - ip * scale
    iw, il = whole[ip], whole_len[ip]
    zero = m == 0  # written "0"
    iw[zero] = ord("0")
    il[zero] = 1
    shift = il << np.uint64(3)
    if decimals <= _TABLE_DECIMALS:  # "." and the fraction's digits from one table
        frac, frac_len = _fraction_words(decimals)
        fw = frac[fp]
        t0 = fw << shift
        t0 |= iw
        return t0, fw >> (np.uint64(64) - shift), il + frac_len[fp], il
    # The fraction as 8 digits (two groups of four from the digit table), less its trailing zeros.
    f8 = fp * 10 ** (8 - decimals)
    hi = f8 // 10_000
    lo = f8 - hi * 10_000
    gh, gl = _GROUPS[hi], _GROUPS[lo]  # digits in the low four bytes, 4 - trailing zeros in the top one
    kept = gl >> np.uint64(56)
    kept += np.uint64(4)
    np.copyto(kept, gh >> np.uint64(56), where=lo == 0)  # 0 for no fraction
    digits = gl << np.uint64(32)
    digits |= gh & np.uint64(0xFFFFFFFF)
    digits &= _BYTE_MASKS[kept]
    point = kept > 0
    t0 = iw | ((point * np.uint64(_POINT)) << shift)
    start = shift + (point.astype(np.uint64) << np.uint64(3))  # bit where the digits begin
    t0 |= digits << start
    return t0, digits >> (np.uint64(64) - start), il + point + kept, il




def rounded_ints(values, decimals: int) -> np.ndarray:
    """Finite ``values`` rounded to ``decimals`` as integers in units of 10^-decimals:
    int64, or Python integers (dtype object) when some is not below 2^51."""
    k = np.rint(np.asarray(values, dtype=np.float64) * 10.0 ** decimals)
    if np.abs(k).max(initial=0) < 2.0 ** 51:
        return k.astype(np.int64)
    return np.array([int(v) for v in k.ravel()], dtype=object).reshape(k.shape)


def compact_text(ints, decimals: int, prefix, suffix) -> str:
    """One row of :func:`compact_rows`, number by number (Python integers of any size)."""
    out = []
    prev_point = False
    for k, p, s in zip(ints, prefix, suffix):
        k = int(k)
        mag = str(abs(k)).rjust(decimals + 1, "0")
        whole = mag[:len(mag) - decimals].lstrip("0")
        frac = mag[len(mag) - decimals:].rstrip("0")
        text = (whole + ("." + frac if frac else "")) or "0"
        if k < 0:
            text = "-" + text
        if p:
            out.append(chr(p))
        elif not (text.startswith("-") or (text.startswith(".") and prev_point)):
            out.append(" ")
        out.append(text)
        if s:
            out.append(chr(s))
        prev_point = "." in text
    return "".join(out)
