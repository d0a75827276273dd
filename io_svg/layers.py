"""Layers: the parts of a drawing that share one paint, each morphed as one compound shape.

:func:`layers_of` groups parts by paint (fill, fill-opacity, opacity, stroke,
stroke-width, fill-rule) in paint order, and orients every subpath so that
the layer draws the same under the nonzero rule as its parts did under their
own rules (filled regions wind +1, holes 0): parts of one paint can then
share one ``<path>``. :func:`pair_layers` pairs the layers of two drawings:
equal paints first, then by position and order; a layer left over has no
partner (it grows from or shrinks into its centre).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from morphcore.polygon import winding_numbers

from .outline import Outline, _probe
from .styles import Paint

__all__ = ["Layer", "layers_of", "orientation", "pair_layers", "probe_polygon", "reversed_outline"]

#: Points per subpath used to measure orientation and nesting.
_PROBE = 64


@dataclass
class Layer:
    """Every part drawn with ``paint``.

    ``outlines`` are the parts' subpaths as the file draws them; ``oriented``
    the ones that are morphed: a layer of one subpath keeps it as it is, a
    compound layer has its subpaths oriented for the nonzero rule (see
    :func:`_orient`), so that its parts can share one ``<path>``.
    """

    paint: Paint
    outlines: list[Outline] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    oriented: list[Outline] = field(default_factory=list)
    #: How its strokes are read: "none" (a fill), "centerline" or "outline" (io_svg/read.py).
    strokes: str = "none"

    @property
    def subpaths(self) -> list:
        return [o.as_path() for o in self.oriented]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        P = np.concatenate([probe_polygon(o) for o in self.oriented])
        return P.min(axis=0), P.max(axis=0)


def probe_polygon(outline: Outline, n: int = _PROBE) -> np.ndarray:
    """About ``n`` points along the outline (every segment gets some)."""
    return _probe(outline.path, max(2, n // max(len(outline.path), 1)))


def _area(P: np.ndarray) -> float:
    x, y = P[:, 0], P[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _total_windings(pts: np.ndarray, polys: list[np.ndarray]) -> np.ndarray:
    """Winding numbers of all ``polys`` together around each point: only the
    polygons whose box holds a point are asked (a sort-and-sweep over boxes),
    so a part of a thousand tiny squares costs O(k log k), not k^2."""
    from morphcore.nesting import box_pairs

    k = len(polys)
    lo = np.array([P.min(axis=0) for P in polys])
    hi = np.array([P.max(axis=0) for P in polys])
    pairs, _ = box_pairs(np.concatenate([lo, pts]), np.concatenate([hi, pts]))
    a, b = pairs[:, 0], pairs[:, 1]
    sel = (a < k) & (b >= k)
    poly_of, point_of = a[sel], b[sel] - k
    order = np.argsort(poly_of, kind="stable")
    poly_of, point_of = poly_of[order], point_of[order]
    w = np.zeros(len(pts), dtype=np.int64)
    cuts = np.flatnonzero(np.diff(poly_of)) + 1
    for grp in np.split(np.arange(len(poly_of)), cuts):
        if len(grp):
            q = point_of[grp]
            np.add.at(w, q, winding_numbers(polys[poly_of[grp[0]]], pts[q]))
    return w


#: Boundary points per subpath at which the filled side is looked for.
_SIDES = 16
#: Offset of those points from the boundary, as a fraction of the part's size.
_SIDE_EPS = 1e-3


def orientation(o: Outline) -> int:
    """+1 when the outline encloses positive (shoelace) area, else -1."""
    return 1 if _area(probe_polygon(o)) >= 0 else -1


def reversed_outline(o: Outline) -> Outline:
    """The outline traversed the other way (same segments, same file numbers)."""
    return _reversed(o)


def _reversed(o: Outline) -> Outline:
    segs = [s.reversed() for s in reversed(o.path)]
    origin = list(reversed(o.origin))
    return Outline(segs, o.closed, origin, o.label, o.ctm, o.index, o.notes)


def _orient(outs: list[Outline], rule: str) -> list[Outline]:
    """The outlines of one part, oriented so that the nonzero rule draws what ``rule`` drew.

    Each subpath is turned so that the filled side (under the part's own rule)
    is on its left, the side a positively oriented outline encloses: outer
    boundaries wind +1, holes -1, and the part's filled regions wind 1 (more
    where pieces overlap), its holes 0. The side is judged at a few points
    just left and right of the subpath; a subpath with fill on both sides or
    neither (a contour nested inside a same-direction one, under nonzero)
    draws no edge and is left out.
    """
    polys = [probe_polygon(o) for o in outs]
    if len(outs) == 1:
        return [_reversed(outs[0]) if _area(polys[0]) < 0 else outs[0]]
    allpts = np.concatenate(polys)
    eps = _SIDE_EPS * max(float(np.ptp(allpts, axis=0).max()), 1e-300)
    sides = []  # (left, right) probe points of every outline
    for P in polys:
        step = max(1, len(P) // _SIDES)
        A = P[::step]
        T = np.roll(P, -1, axis=0)[::step] - A
        T /= np.maximum(np.linalg.norm(T, axis=1), 1e-300)[:, None]
        mid = A + 0.5 * T * np.linalg.norm(np.roll(P, -1, axis=0)[::step] - A, axis=1)[:, None]
        normal = eps * np.column_stack([-T[:, 1], T[:, 0]])
        sides.append((mid + normal, mid - normal))
    pts = np.concatenate([np.concatenate(lr) for lr in sides])
    w = _total_windings(pts, polys)
    out, at = [], 0
    for o, (left, _right) in zip(outs, sides):
        m = len(left)
        wl, wr = w[at:at + m], w[at + m:at + 2 * m]
        at += 2 * m
        fl, fr = (wl % 2 == 1, wr % 2 == 1) if rule == "evenodd" else (wl != 0, wr != 0)
        votes_left = int(np.count_nonzero(fl & ~fr))
        votes_right = int(np.count_nonzero(fr & ~fl))
        if votes_left == 0 and votes_right == 0:
            continue  # fill on both sides (or none): this contour draws no edge
        out.append(o if votes_left >= votes_right else _reversed(o))
    return out or [_reversed(o) if _area(P) < 0 else o for o, P in zip(outs, polys)]


def layers_of(parts) -> list[Layer]:
    """Group parts (:class:`io_svg.selection.Part`) by paint, in paint order."""
    layers: dict[tuple, Layer] = {}
    members: dict[tuple, list] = {}
    for part in parts:
        paint = part.item.paint
        key = paint.key()
        if key not in layers:
            layers[key] = Layer(paint)
            members[key] = []
        layers[key].outlines.extend(part.outlines)
        layers[key].labels.append(part.item.label)
        members[key].append(part)
    for key, layer in layers.items():
        if len(layer.outlines) == 1:  # one subpath: drawn the same by either rule, in either direction
            layer.oriented = list(layer.outlines)
        else:
            layer.paint = _nonzero(layer.paint)
            layer.oriented = [o for part in members[key] for o in _orient(part.outlines, part.item.paint.fill_rule)]
    return list(layers.values())


def _nonzero(paint: Paint) -> Paint:
    from dataclasses import replace

    return replace(paint, fill_rule="nonzero")


def pair_layers(layers0: list[Layer], layers1: list[Layer]) -> list[tuple[int | None, int | None]]:
    """(source layer, target layer) pairs; None marks a layer without partner.

    Equal paints pair first (in order); the rest by an optimal assignment on
    centre and size (each in its drawing's box) plus order, filled layers with
    filled ones before stroked ones.
    """
    pairs: list[tuple[int | None, int | None]] = []
    free0, free1 = list(range(len(layers0))), list(range(len(layers1)))
    for i in list(free0):
        key = layers0[i].paint.key()
        j = next((j for j in free1 if layers1[j].paint.key() == key), None)
        if j is not None:
            pairs.append((i, j))
            free0.remove(i)
            free1.remove(j)
    if free0 and free1:
        f0, f1 = _features(layers0), _features(layers1)
        cost = np.array([[float(np.sum((f0[i] - f1[j]) ** 2)) + 0.01 * abs(i / len(layers0) - j / len(layers1))
                          + _KIND_COST * (layers0[i].paint.fills != layers1[j].paint.fills)
                          for j in free1] for i in free0])
        from scipy.optimize import linear_sum_assignment  # ~0.5 s to import: only when needed

        rows, cols = linear_sum_assignment(cost)
        matched = [(free0[r], free1[c]) for r, c in zip(rows, cols)]
        pairs.extend(matched)
        free0 = [i for i in free0 if i not in {m[0] for m in matched}]
        free1 = [j for j in free1 if j not in {m[1] for m in matched}]
    pairs.extend((i, None) for i in free0)
    pairs.extend((None, j) for j in free1)
    pairs.sort(key=lambda p: (p[0] is None, p[0] if p[0] is not None else p[1]))
    return pairs


#: Cost of pairing a filled layer with one only stroked (outlines and areas morph badly into each other).
_KIND_COST = 10.0


def _features(layers: list[Layer]) -> list[np.ndarray]:
    """(centre x, centre y, size) of each layer in units of the whole drawing's box."""
    bounds = [layer.bounds() for layer in layers]
    lo = np.min([b[0] for b in bounds], axis=0)
    hi = np.max([b[1] for b in bounds], axis=0)
    scale = float(np.max(hi - lo)) or 1.0
    return [np.array([*(((a + b) / 2 - lo) / scale), float(np.max(b - a)) / scale]) for a, b in bounds]
