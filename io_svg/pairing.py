"""Pair the subpaths of two compound shapes (letters with counters, icons with holes).

Subpaths are paired by nesting depth first (outer <-> outer, hole <-> hole,
island in a hole <-> island in a hole), then, within a depth, by an optimal
assignment (scipy's Hungarian method) on position and size, each measured in
the shape's own bounding box so that a 16-unit icon pairs with a 2048-unit
glyph. Subpaths left without a partner are reported; they can shrink to a
point (source side) or grow from one (target side) when the caller asks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment
from svgpathtools import Path

from morphcore.errors import InputError

from .sample import Curve, uniform_polygon

__all__ = ["UNPAIRED_MODES", "SubpathInfo", "describe", "pair_subpaths"]

UNPAIRED_MODES = ("refuse", "shrink")
#: Points per subpath used to measure nesting, position and size.
_PROBE = 128


@dataclass
class SubpathInfo:
    """Where a subpath sits in its shape: nesting ``depth`` (0 outermost),
    ``centre`` and ``size`` (square root of |area|) in units of the shape's
    bounding box, signed ``area`` in document units."""

    index: int
    depth: int
    centre: np.ndarray
    size: float
    area: float
    polygon: np.ndarray


def _inside(p: np.ndarray, poly: np.ndarray) -> bool:
    """Even-odd point-in-polygon test."""
    x, y = p
    xs, ys = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(xs, -1), np.roll(ys, -1)
    crosses = (ys > y) != (yn > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xint = xs + (y - ys) * (xn - xs) / (yn - ys)
    return bool(np.count_nonzero(crosses & (x < xint)) % 2)


def describe(paths: list[Path]) -> list[SubpathInfo]:
    """Nesting depth, position and size of every subpath of one shape."""
    polys = [uniform_polygon(Curve(p), _PROBE) for p in paths]
    allpts = np.concatenate(polys)
    lo = allpts.min(axis=0)
    scale = float(np.ptp(allpts, axis=0).max()) or 1.0
    out = []
    for i, P in enumerate(polys):
        x, y = P[:, 0], P[:, 1]
        area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
        probe = P[0]
        depth = sum(_inside(probe, Q) for k, Q in enumerate(polys) if k != i)
        centre = (P.mean(axis=0) - lo) / scale
        out.append(SubpathInfo(i, depth, centre, abs(area) ** 0.5 / scale, area, P))
    return out


def pair_subpaths(
    paths0: list[Path],
    paths1: list[Path],
    *,
    unpaired: str = "refuse",
) -> list[tuple[int | None, int | None]]:
    """Pairs (source index, target index); None marks a subpath without partner.

    Parameters
    ----------
    paths0, paths1 : list of svgpathtools.Path
        Closed subpaths of source and target.
    unpaired : {"refuse", "shrink"}
        What to do with subpaths left over when the counts differ.

    Returns
    -------
    list of (int or None, int or None)
        Sorted by source index; target-only subpaths (``(None, j)``) last.

    Raises
    ------
    InputError
        Subpaths left without a partner and ``unpaired="refuse"``; the message
        names them and suggests ``--unpaired shrink``.
    """
    if unpaired not in UNPAIRED_MODES:
        raise InputError(f"{unpaired!r} is not a valid unpaired option, must be one of {', '.join(UNPAIRED_MODES)}")
    if len(paths0) == 1 and len(paths1) == 1:
        return [(0, 0)]
    info0, info1 = describe(paths0), describe(paths1)
    pairs: list[tuple[int | None, int | None]] = []
    depths = sorted({i.depth for i in info0} | {i.depth for i in info1})
    for d in depths:
        a = [i for i in info0 if i.depth == d]
        b = [i for i in info1 if i.depth == d]
        if a and b:
            cost = np.array([[float(np.sum((x.centre - y.centre) ** 2)) + (x.size - y.size) ** 2 for y in b] for x in a])
            rows, cols = linear_sum_assignment(cost)
            pairs.extend((a[r].index, b[c].index) for r, c in zip(rows, cols))
            used_a = {a[r].index for r in rows}
            used_b = {b[c].index for c in cols}
        else:
            used_a, used_b = set(), set()
        pairs.extend((x.index, None) for x in a if x.index not in used_a)
        pairs.extend((None, y.index) for y in b if y.index not in used_b)
    lonely = [p for p in pairs if p[0] is None or p[1] is None]
    if lonely and unpaired == "refuse":
        parts = []
        src = [str(i) for i, j in lonely if j is None]
        tgt = [str(j) for i, j in lonely if i is None]
        if src:
            parts.append(f"source subpath{'s' if len(src) > 1 else ''} {', '.join(src)}")
        if tgt:
            parts.append(f"target subpath{'s' if len(tgt) > 1 else ''} {', '.join(tgt)}")
        raise InputError(
            f"the source has {len(paths0)} subpaths and the target {len(paths1)}; "
            f"{' and '.join(parts)} {'has' if len(lonely) == 1 else 'have'} no partner "
            f"(paired by nesting, position and size). "
            f"Use --unpaired shrink to shrink unpaired source subpaths to a point and grow unpaired "
            f"target subpaths from one, "
            f"or --subpath K to morph one subpath"
        )
    pairs.sort(key=lambda p: (p[0] is None, p[0] if p[0] is not None else p[1]))
    return pairs
