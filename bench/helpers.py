"""Small helpers for bench/bench.py: timing and plain-text tables."""

from __future__ import annotations

import time

import numpy as np

__all__ = ["median_time", "fmt_time", "Table"]


def median_time(fn, repeats: int = 5, warmup: int = 1) -> float:
    """Median wall seconds of ``fn()`` over ``repeats`` runs after ``warmup`` runs."""
    for _ in range(warmup):
        fn()
    out = []
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return float(np.median(out))


def fmt_time(s: float) -> str:
    """Seconds with a unit that keeps three significant digits."""
    if s != s:  # nan
        return "-"
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    return f"{s * 1e6:.3g} us"


class Table:
    """Rows of cells printed as an aligned plain-text table."""

    def __init__(self, header: list[str]) -> None:
        self.header = [str(h) for h in header]
        self.rows: list[list[str]] = []

    def row(self, *cells) -> None:
        self.rows.append([str(c) for c in cells])

    def __str__(self) -> str:
        cols = list(zip(self.header, *self.rows))
        width = [max(len(c) for c in col) for col in cols]
        line = lambda cells: "  ".join(c.rjust(w) for c, w in zip(cells, width))  # noqa: E731
        rule = "  ".join("-" * w for w in width)
        return "\n".join([line(self.header), rule, *(line(r) for r in self.rows)]) + "\n"
