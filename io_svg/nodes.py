"""Points of a path that the section-8 extensions need as arrays.

- :func:`path_nodes`: the nodes (segment start points) of a closed path, the
  control polygon of ``--bspline``;
- :func:`anchor_vertices`: the polygon vertex at which each anchor sits after
  sampling with the anchors correspondence (the endpoints of diagonals);
- :func:`parse_diagonals`: ``"a:b c:d"`` into name pairs.
"""

from __future__ import annotations

import re

import numpy as np
from svgpathtools import Path

from morphcore.errors import InputError

from .sample import Curve

__all__ = ["path_nodes", "anchor_vertices", "parse_diagonals", "ANCHOR_VERTEX_TOL"]

#: An anchor's snapped point must coincide with a sampled vertex to this fraction of the size.
ANCHOR_VERTEX_TOL = 1e-6


def path_nodes(path: Path) -> np.ndarray:
    """(n, 2) nodes of a closed path: the start point of every segment, in order.

    For a ``<polygon>`` these are its points; for a path with curves the
    control points of the curves are skipped (the nodes are what a user sees
    as the path's vertices).
    """
    z = np.array([seg.start for seg in path], dtype=np.complex128)
    if z.size > 1:
        # A closing segment of zero length (an explicit line back to the start
        # before Z) repeats a node: keep one copy.
        size = float(np.abs(z - z.mean()).max()) or 1.0
        keep = np.abs(z - np.roll(z, 1)) > 1e-12 * size
        z = z[keep] if keep.any() else z[:1]
    return np.column_stack([z.real, z.imag])


def parse_diagonals(text: str | None, where: str = "data-diagonals") -> list[tuple[str, str]]:
    """``"a:b c:d"`` (spaces or commas between pairs) -> [("a", "b"), ("c", "d")].

    >>> parse_diagonals("a:b, c:d")
    [('a', 'b'), ('c', 'd')]
    """
    if text is None:
        return []
    out = []
    for item in [t for t in re.split(r"[\s,]+", text.strip()) if t]:
        a, sep, b = item.partition(":")
        if not sep or not a or not b or ":" in b:
            raise InputError(f"{where} has {item!r}; a diagonal is written NAME:NAME, naming two anchors")
        out.append((a, b))
    return out


def anchor_vertices(path: Path, anchors, P: np.ndarray, *, which: str = "source") -> dict[str, int]:
    """Index of the vertex of ``P`` (sampled from ``path``) at which every anchor sits.

    ``anchors`` are ``(name, (x, y))`` pairs or :class:`io_svg.read.Anchor`
    objects; each is snapped to the nearest point of the path, as the anchors
    correspondence does, and that point is a vertex of ``P``.
    """
    curve = Curve(path)
    size = float(np.ptp(P, axis=0).max()) or 1.0
    out: dict[str, int] = {}
    for a in anchors:
        name, point = (a.name, a.point) if hasattr(a, "name") else a
        s = curve.nearest_s(np.asarray(point, dtype=np.float64))
        q = curve.points(np.array([s]))[0]
        dist = np.hypot(P[:, 0] - q[0], P[:, 1] - q[1])
        j = int(np.argmin(dist))
        if dist[j] > ANCHOR_VERTEX_TOL * size:
            raise InputError(f"anchor {name!r} of the {which} is not at a sampled vertex; use "
                             f"--correspondence anchors")
        out[name] = j
    return out
