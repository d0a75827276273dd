"""make bench, section 8: tree matching of compound shapes with many parts (bench/bench.py --only pairing)."""

from __future__ import annotations

import time

import numpy as np

from helpers import Table, fmt_time


def squares_svg(k: int) -> bytes:
    """One path of k unit squares on a grid, 3 units apart."""
    g = int(np.ceil(np.sqrt(k)))
    d = " ".join(f"M{(i % g) * 3} {(i // g) * 3}h1v1h-1z" for i in range(k))
    return f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>'.encode()


def pairing_table(sizes=(1000, 3000), repeats=3) -> Table:
    """Matching a k-part shape against itself: describe (sampling + nesting) and the assignment."""
    from io_svg.pairing import describe, match_parts
    from io_svg.read import read_shape
    from morphcore.nesting import containment

    tab = Table(["parts k", "match_parts (median)", "of which describe x 2", "point-in-polygon tests"])
    for k in sizes:
        paths = read_shape(squares_svg(k)).subpaths
        runs, desc = [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            info = describe(paths)
            t1 = time.perf_counter()
            match_parts(paths, paths)
            t2 = time.perf_counter()
            desc.append(2 * (t1 - t0))
            runs.append(t2 - t1)
        tests = containment([s.polygon for s in info]).tests
        tab.row(str(k), fmt_time(float(np.median(runs))), fmt_time(float(np.median(desc))), str(tests))
    return tab
