"""Real cusps cut off (``--cusps cut``): the tip of each, made a short straight edge.

A real cusp is a point where the outline turns back while its two sides part (a line
meeting a circle tangentially, the waist of a B: about 2.6 % of MDI's icons, 0.8 % of
tabler's filled ones). No regular curve has one, so the morph refuses it (SPEC 3). Asked
to, :func:`cut_cusps` cuts it instead: the outline is cut :data:`CUT_DEPTH` of the
drawing's size before the cusp (measured along the curve) and as far after it, and the
two cut points are joined by a straight line. Near a cusp its two sides are at most a
few hundredths of that depth apart, so what goes is a sliver that thin: its removal does
not show at any size an icon is drawn at. Each cut is said in a note.

A cusp whose two sides do not part by :data:`MIN_OPENING` of the depth (a spike) is left
for the refusal: cutting it would leave a needle, not an outline.
"""

from __future__ import annotations

import numpy as np
from svgpathtools import CubicBezier, Line

from .outline import Outline, _reverses, file_point
from .retrace import _cusp_parameter

__all__ = ["CUT_DEPTH", "MIN_OPENING", "CUSP_MODES", "cut_cusps"]

#: ``--cusps``: refuse a real cusp (the default, SPEC 3), or cut its tip off.
CUSP_MODES = ("refuse", "cut")
#: How far along the outline, either side of a cusp, it is cut (of the drawing's size).
CUT_DEPTH = 5e-3
#: The cut's straight edge must be at least this fraction of the depth long.
MIN_OPENING = 1e-4
#: Points of the polyline that measures lengths along a segment.
_DENSE = np.linspace(0.0, 1.0, 257)


def _cumulative(seg) -> np.ndarray:
    z = np.asarray(seg.point(_DENSE), dtype=complex).reshape(-1)
    return np.concatenate([[0.0], np.cumsum(np.abs(np.diff(z)))])


def _at_length(seg, s: float, from_end: bool) -> float:
    """The parameter at arc length ``s`` from ``seg``'s start (or end)."""
    c = _cumulative(seg)
    target = c[-1] - s if from_end else s
    return float(np.interp(target, c, _DENSE))


def _cut(a, b, depth: float):
    """``[a', edge, b']``: ``a`` and ``b`` (meeting at a cusp, ``a`` arriving) cut ``depth``
    either side of it and joined by a straight edge; None when that is no clean cut."""
    la, lb = _cumulative(a)[-1], _cumulative(b)[-1]
    d = min(depth, la / 3, lb / 3)
    ta, tb = _at_length(a, d, True), _at_length(b, d, False)
    if not (0.0 < ta < 1.0 and 0.0 < tb < 1.0):
        return None
    a2, b2 = a.cropped(0.0, ta), b.cropped(tb, 1.0)
    if abs(b2.start - a2.end) < MIN_OPENING * d:
        return None
    edge = Line(a2.end, b2.start)
    if _reverses(a2, edge) or _reverses(edge, b2):
        return None
    return [a2, edge, b2], d


def cut_cusps(outline: Outline, drawing_size: float) -> tuple[Outline, list[str]]:
    """``outline`` with the tip of every real cusp cut off, and one note per cut.

    A cusp at a joint (the segment before arrives in the opposite direction) and one
    inside a cubic (its speed vanishes and its direction reverses there) are both cut.
    A cusp too narrow to cut (see the module notes) stays.
    """
    depth = CUT_DEPTH * drawing_size
    segs, origin = list(outline.path), list(outline.origin)
    notes: list[str] = []

    def said(i: int, z: complex, d: float) -> None:
        x, y = file_point(outline, z)
        num = origin[i]
        which = f"segment {num}" if num else "its closing segment"
        notes.append(f"{outline.label}: cut the tip off the cusp of {which} at ({x:.4g}, {y:.4g}), "
                     f"{d:.2g} units deep (--cusps cut)")

    # Inside a cubic: cut there, between its two halves.
    i = 0
    while i < len(segs):
        seg = segs[i]
        found = _cusp_parameter(seg) if isinstance(seg, CubicBezier) else None
        if found is not None and found[1]:
            t0 = found[0]
            cut = _cut(seg.cropped(0.0, t0), seg.cropped(t0, 1.0), depth)
            if cut is not None:
                pieces, d = cut
                said(i, seg.point(t0), d)
                segs[i:i + 1] = pieces
                origin[i:i + 1] = [origin[i]] * 3
                i += 3
                continue
        i += 1
    # At joints (cyclic: joint k is at the start of segment k).
    k = 0
    while k < len(segs) and len(segs) > 1:
        a, b = segs[k - 1], segs[k]
        if not _reverses(a, b):
            k += 1
            continue
        cut = _cut(a, b, depth)
        if cut is None:
            k += 1
            continue
        (a2, edge, b2), d = cut
        said(k, b.start, d)
        segs[k - 1] = a2
        segs[k:k + 1] = [edge, b2]
        origin[k:k + 1] = [origin[k], origin[k]]
        k += 2
    return Outline(segs, outline.closed, origin, outline.label, outline.ctm, outline.index, outline.notes), notes
