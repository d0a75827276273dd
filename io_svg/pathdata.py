"""Parse SVG path data (the ``d`` attribute) into raw segments.

regmorph parses ``d`` itself rather than through ``svgpathtools.parse_path``,
which raises IndexError on input such as ``"M 10"`` and accepts some malformed
data silently. Every command of SVG 1.1 is supported, absolute and relative,
with implicit repeats (``M x y x y`` continues as lineto), the smooth
reflections of S and T, compact arc flags (``a1 1 0 01.5.5``) and
degenerate arcs (a zero radius is a straight line, equal end points draw
nothing).

The result is a list of :class:`RawSubpath` in the element's own coordinates;
``io_svg.read`` applies transforms and builds svgpathtools segments.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from morphcore.errors import InputError, LimitError

__all__ = ["MAX_SEGMENTS", "RawSubpath", "parse_path_data"]

#: Most segments regmorph reads from one document.
MAX_SEGMENTS = 100_000

_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_SPACE = " \t\r\n\f"
_ARGC = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "A": 7, "Z": 0}


@dataclass
class RawSubpath:
    """Segments of one subpath as tuples of complex points (element coordinates).

    Kinds: ``("L", p0, p1)``, ``("Q", p0, c, p1)``, ``("C", p0, c1, c2, p1)``,
    ``("A", p0, rx, ry, rotation_deg, large, sweep, p1)``.
    """

    start: complex
    segments: list[tuple] = field(default_factory=list)
    closed: bool = False

    @property
    def end(self) -> complex:
        return self.segments[-1][-1] if self.segments else self.start


class _Scanner:
    def __init__(self, text: str, where: str) -> None:
        self.text = text
        self.pos = 0
        self.where = where

    def skip(self, comma: bool = True) -> None:
        t, n = self.text, len(self.text)
        while self.pos < n and t[self.pos] in _SPACE:
            self.pos += 1
        if comma and self.pos < n and t[self.pos] == ",":
            self.pos += 1
            while self.pos < n and t[self.pos] in _SPACE:
                self.pos += 1

    def at_number(self) -> bool:
        self.skip(comma=False)
        return bool(_NUMBER.match(self.text, self.pos))

    def error(self, what: str) -> InputError:
        near = self.text[max(0, self.pos - 10): self.pos + 20]
        return InputError(f"{self.where} has path data that cannot be parsed: {what} near {near!r}")

    def number(self) -> float:
        self.skip(comma=False)
        m = _NUMBER.match(self.text, self.pos)
        if m is None:
            raise self.error("expected a number")
        self.pos = m.end()
        value = float(m.group())
        if not math.isfinite(value):
            raise InputError(f"{self.where} has a NaN or infinite coordinate {m.group()!r} in its path data")
        self.skip()
        return value

    def flag(self) -> bool:
        self.skip(comma=False)
        if self.pos < len(self.text) and self.text[self.pos] in "01":
            value = self.text[self.pos] == "1"
            self.pos += 1
            self.skip()
            return value
        raise self.error("expected an arc flag 0 or 1")


def parse_path_data(d: str | None, where: str = "path", budget: list[int] | None = None) -> list[RawSubpath]:
    """Parse a ``d`` attribute into subpaths.

    Parameters
    ----------
    d : str
        Path data.
    where : str
        The element, for error messages.
    budget : list of one int, optional
        Segments still allowed in the document; decremented in place.

    Raises
    ------
    InputError
        Data that does not start with a moveto, an unknown command, a missing or
        malformed number, an arc flag other than 0/1, a NaN/inf coordinate.
    LimitError
        More than :data:`MAX_SEGMENTS` segments.

    Examples
    --------
    >>> [len(s.segments) for s in parse_path_data("M0 0 h1 v1 z")]
    [3]
    """
    if budget is None:
        budget = [MAX_SEGMENTS]
    text = d or ""
    sc = _Scanner(text, where)
    subpaths: list[RawSubpath] = []
    cur: RawSubpath | None = None
    pt = 0j
    start = 0j
    last_cmd = ""
    last_ctrl = 0j  # second control point of the previous C/S or control of Q/T
    sc.skip(comma=False)
    if sc.pos >= len(text):
        return []
    cmd = ""

    def add(seg: tuple) -> None:
        nonlocal cur
        if cur is None:  # drawing after Z without a moveto starts at the subpath start
            cur = RawSubpath(start=start)
            subpaths.append(cur)
        budget[0] -= 1
        if budget[0] < 0:
            raise LimitError(
                f"{where}: the document has more than the limit of {MAX_SEGMENTS} path segments; simplify it"
            )
        cur.segments.append(seg)

    while True:
        sc.skip(comma=False)
        if sc.pos >= len(text):
            break
        ch = text[sc.pos]
        if ch.isalpha():
            if ch.upper() not in _ARGC:
                raise sc.error(f"unknown command {ch!r}")
            cmd = ch
            sc.pos += 1
            sc.skip(comma=False)
        elif not cmd:
            raise sc.error("numbers after Z" if last_cmd == "Z" else "path data must start with a moveto (M or m)")
        # else: implicit repeat of the previous command
        if not subpaths and cur is None and cmd.upper() != "M":
            raise sc.error("path data must start with a moveto (M or m)")
        up = cmd.upper()
        rel = cmd != up
        base = pt if rel else 0j
        if up == "Z":
            if cur is not None:
                if cur.segments or pt != cur.start:
                    if pt != cur.start:
                        add(("L", pt, cur.start))
                cur.closed = True
            pt = start
            cur = None
            last_cmd = "Z"
            cmd = ""  # numbers may not follow Z
            continue
        if not sc.at_number():
            raise sc.error(f"command {cmd!r} expects {_ARGC[up]} numbers")
        if up == "M":
            x = sc.number()
            y = sc.number()
            pt = base + complex(x, y)
            start = pt
            cur = RawSubpath(start=pt)
            subpaths.append(cur)
            cmd = "l" if rel else "L"  # following pairs are implicit linetos
            last_cmd = "M"
            continue
        if up == "L":
            p1 = base + complex(sc.number(), sc.number())
            add(("L", pt, p1))
        elif up == "H":
            x = sc.number()
            p1 = complex(pt.real + x if rel else x, pt.imag)
            add(("L", pt, p1))
        elif up == "V":
            y = sc.number()
            p1 = complex(pt.real, pt.imag + y if rel else y)
            add(("L", pt, p1))
        elif up == "C":
            c1 = base + complex(sc.number(), sc.number())
            c2 = base + complex(sc.number(), sc.number())
            p1 = base + complex(sc.number(), sc.number())
            add(("C", pt, c1, c2, p1))
            last_ctrl = c2
        elif up == "S":
            c1 = 2 * pt - last_ctrl if last_cmd in "CS" and last_cmd else pt
            c2 = base + complex(sc.number(), sc.number())
            p1 = base + complex(sc.number(), sc.number())
            add(("C", pt, c1, c2, p1))
            last_ctrl = c2
        elif up == "Q":
            c = base + complex(sc.number(), sc.number())
            p1 = base + complex(sc.number(), sc.number())
            add(("Q", pt, c, p1))
            last_ctrl = c
        elif up == "T":
            c = 2 * pt - last_ctrl if last_cmd in "QT" and last_cmd else pt
            p1 = base + complex(sc.number(), sc.number())
            add(("Q", pt, c, p1))
            last_ctrl = c
        elif up == "A":
            rx = abs(sc.number())
            ry = abs(sc.number())
            rot = sc.number()
            large = sc.flag()
            sweep = sc.flag()
            p1 = base + complex(sc.number(), sc.number())
            add(("A", pt, rx, ry, rot, large, sweep, p1))
        pt = p1
        last_cmd = up
    return subpaths
