"""Shape elements -> outlines: svgpathtools segments in document coordinates.

Every shape element (path, rect, circle, ellipse, polygon, polyline, line)
becomes raw subpaths in its own coordinates (path data by
:mod:`io_svg.pathdata`), then segments under the element's transform. Each
:class:`Outline` remembers which segment of the file each of its segments
came from, so that problems are named by the file's own coordinates and
segment numbers (``path #2, segment 14 at (9.95, 3.99)``).

The repairs a renderer makes silently are made here too, and said:
:func:`close` (a filled subpath without Z), :func:`has_area` (a subpath that
encloses nothing draws nothing), :func:`remove_spikes` (a rounding-sized
piece that doubles back); :func:`find_cusp` locates a real cusp.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from svgpathtools import Arc, CubicBezier, Line, Path, QuadraticBezier

from morphcore.errors import InputError, LimitError

from .arcs import flat_arc
from .pathdata import MAX_SEGMENTS, RawSubpath, parse_path_data
from .transform import apply_complex
from .units import NUMBER, length

__all__ = ["CLOSE_TOL", "SNAP_TOL", "SPIKE_TOL", "REVERSAL_TOL", "ZERO_AREA_TOL", "MAX_SUBPATHS", "Outline", "subpath_room",
           "raw_subpaths", "outlines", "close", "has_area", "remove_spikes", "find_cusp", "locate", "check_size"]

#: A subpath without Z whose end is this close to its start (relative to its size) is closed.
CLOSE_TOL = 1e-9
#: A closing gap (Z) up to this fraction of the subpath's size is closed by moving the
#: last point onto the first, not by a tiny extra segment (which would double back).
SNAP_TOL = 1e-4
#: A piece that doubles back and is shorter than this fraction of the drawing's size is
#: rounding (coordinates written with two or three decimals), removed with a note.
SPIKE_TOL = 1e-3
#: A joint whose tangent turns within this many radians of pi reverses direction.
REVERSAL_TOL = 1e-6
#: A subpath whose points lie on a line to this relative precision encloses no area.
ZERO_AREA_TOL = 1e-9
#: Most subpaths (closed outlines) in what one file gives to morph (after --select).
#: Every subpath is sampled, paired and morphed on its own, at a few milliseconds of
#: per-part work each, so this bounds the time of every command (bench/limits.py:
#: morph and check at the limit, and compare and blend, which count a subpath once
#: per method or input, cli/common.check_part_limit). Real icons have far fewer
#: (the largest in /work/icons outside sprite sheets and fonts: under 150).
MAX_SUBPATHS = 1000


@dataclass
class Outline:
    """One subpath of an element, in document coordinates.

    ``origin[i]`` is the 1-based number of segment ``i`` in the element's
    path data (0 for a closing line regmorph added); ``ctm`` maps the
    element's coordinates to the document's.
    """

    path: list
    closed: bool
    origin: list[int]
    label: str
    ctm: np.ndarray
    index: int = 0
    notes: list[str] = field(default_factory=list)

    def as_path(self) -> Path:
        return Path(*self.path)


# ----------------------------------------------------------------- element geometry


def _check_budget(budget: list[int], where: str) -> None:
    if budget[0] < 0:
        raise LimitError(f"{where}: the document has more than the limit of {MAX_SEGMENTS} path segments; simplify it")


def raw_subpaths(item, budget: list[int]) -> list[RawSubpath]:
    """The element's outline as raw subpaths in its own coordinates."""
    e, tag, where = item.elem, item.tag, item.label
    vw, vh = item.viewport
    diag = math.hypot(vw, vh) / math.sqrt(2)
    if tag == "path":
        return parse_path_data(e.get("d"), where, budget)
    if tag in ("polygon", "polyline"):
        text = e.get("points") or ""
        nums = NUMBER.findall(text)
        leftover = NUMBER.sub(" ", text).replace(",", " ").strip()
        if leftover:
            raise InputError(f"{where} has points={text[:40]!r} with text that is not a number")
        if len(nums) % 2:
            raise InputError(f"{where} has an odd number of coordinates ({len(nums)}); expected x,y pairs")
        vals = [float(v) for v in nums]
        if not all(math.isfinite(v) for v in vals):
            raise InputError(f"{where} has a NaN or infinite coordinate")
        pts = [complex(vals[i], vals[i + 1]) for i in range(0, len(vals), 2)]
        if not pts:
            return []
        budget[0] -= len(pts)
        _check_budget(budget, where)
        sub = RawSubpath(start=pts[0])
        for a, b in zip(pts[:-1], pts[1:]):
            sub.segments.append(("L", a, b))
        if tag == "polygon":
            sub.closed = True
        return [sub]
    if tag == "line":
        a = complex(length(e.get("x1"), where, "x1", vw), length(e.get("y1"), where, "y1", vh))
        b = complex(length(e.get("x2"), where, "x2", vw), length(e.get("y2"), where, "y2", vh))
        return [RawSubpath(start=a, segments=[("L", a, b)])]
    if tag == "rect":
        x = length(e.get("x"), where, "x", vw)
        y = length(e.get("y"), where, "y", vh)
        w = length(e.get("width"), where, "width", vw, None)
        h = length(e.get("height"), where, "height", vh, None)
        if w is None or h is None or w <= 0 or h <= 0:
            raise InputError(
                f"{where} has width={e.get('width')!r} and height={e.get('height')!r}; "
                f"expected both positive"
            )
        rx = length(e.get("rx"), where, "rx", vw, None)
        ry = length(e.get("ry"), where, "ry", vh, None)
        if rx is not None and rx < 0:
            rx = None
        if ry is not None and ry < 0:
            ry = None
        if rx is None:
            rx = ry if ry is not None else 0.0
        if ry is None:
            ry = rx
        rx, ry = min(rx, w / 2), min(ry, h / 2)
        return [_rounded_rect(x, y, w, h, rx, ry)]
    if tag in ("circle", "ellipse"):
        cx = length(e.get("cx"), where, "cx", vw)
        cy = length(e.get("cy"), where, "cy", vh)
        if tag == "circle":
            rx = ry = length(e.get("r"), where, "r", diag, None)
        else:
            rx = length(e.get("rx"), where, "rx", vw, None) if e.get("rx") != "auto" else None
            ry = length(e.get("ry"), where, "ry", vh, None) if e.get("ry") != "auto" else None
            if rx is None:
                rx = ry
            if ry is None:
                ry = rx
        if rx is None or ry is None or rx <= 0 or ry <= 0:
            if tag == "circle":
                what = "no r" if e.get("r") is None else f"r={e.get('r')!r}"
            else:
                what = "no rx or ry" if e.get("rx") is None and e.get("ry") is None else \
                    f"rx={e.get('rx')!r} and ry={e.get('ry')!r}"
            raise InputError(f"{where} has {what}; expected a positive radius")
        return [_ellipse(cx, cy, rx, ry)]
    raise InputError(f"{where} is not a shape element")  # pragma: no cover


def _rounded_rect(x: float, y: float, w: float, h: float, rx: float, ry: float) -> RawSubpath:
    p = [complex(x + rx, y), complex(x + w - rx, y), complex(x + w, y + ry), complex(x + w, y + h - ry),
         complex(x + w - rx, y + h), complex(x + rx, y + h), complex(x, y + h - ry), complex(x, y + ry)]
    sub = RawSubpath(start=p[0], closed=True)
    round_ = rx > 0 and ry > 0
    for i in range(0, 8, 2):
        a, b, c = p[i], p[i + 1], p[(i + 2) % 8]
        if a != b:
            sub.segments.append(("L", a, b))
        if round_:
            sub.segments.append(("A", b, rx, ry, 0.0, False, True, c))
        elif b != c:
            sub.segments.append(("L", b, c))
    return sub


def _ellipse(cx: float, cy: float, rx: float, ry: float) -> RawSubpath:
    pts = [complex(cx + rx, cy), complex(cx, cy + ry), complex(cx - rx, cy), complex(cx, cy - ry)]
    sub = RawSubpath(start=pts[0], closed=True)
    for i in range(4):
        sub.segments.append(("A", pts[i], rx, ry, 0.0, False, True, pts[(i + 1) % 4]))
    return sub


def _arc(*args) -> Arc:
    """svgpathtools' Arc, without the numpy warnings it prints for extreme radii.

    Its constructor divides and multiplies radii freely; for absurd values that
    overflows and only warns. The shape is validated afterwards (non-finite
    coordinates are an InputError), so the warnings would only add noise to
    the one-line error on stderr.
    """
    with np.errstate(all="ignore"):
        return Arc(*args)


def _affine_arc(M: np.ndarray, p0: complex, rx: float, ry: float, rot: float, large: bool, sweep: bool,
                p1: complex):
    """The image of an elliptical arc under an affine map, as an svgpathtools segment."""
    q0, q1 = apply_complex(M, p0), apply_complex(M, p1)
    if q0 == q1:
        return None
    if rx == 0 or ry == 0:
        return Line(q0, q1)
    a = math.radians(rot)
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    E = M[:2, :2] @ R @ np.diag([rx, ry])
    flat = flat_arc(M[:2, :2] @ R @ np.diag([abs(rx), abs(ry)]), q0, q1, bool(large), bool(sweep))
    if flat is not None:  # radii huge against the chord: built without the centre (io_svg/arcs.py)
        return flat
    U, S, _ = np.linalg.svd(E)
    if not S[1] > 0:
        return Line(q0, q1)
    new_rot = math.degrees(math.atan2(U[1, 0], U[0, 0]))
    det = np.linalg.det(M[:2, :2])
    new_sweep = sweep if det > 0 else not sweep
    return _arc(q0, complex(S[0], S[1]), new_rot, bool(large), bool(new_sweep), q1)


def _segments(raw: RawSubpath, M: np.ndarray, where: str, first: int) -> tuple[list, list[int]]:
    """svgpathtools segments of a raw subpath under ``M`` and their 1-based numbers in the
    file (counting from ``first``); zero-length pieces dropped."""
    out, origin = [], []
    for k, seg in enumerate(raw.segments):
        kind = seg[0]
        try:
            if kind == "A":
                s = _affine_arc(M, *seg[1:])
            else:
                pts = [apply_complex(M, z) for z in seg[1:]]
                if all(p == pts[0] for p in pts):
                    s = None
                elif kind == "L":
                    s = Line(*pts)
                elif kind == "Q":
                    s = QuadraticBezier(*pts)
                else:
                    s = CubicBezier(*pts)
        except InputError:  # already worded (InputError is a ValueError too)
            raise
        except (ValueError, ZeroDivisionError, ArithmeticError) as exc:
            raise InputError(f"{where} has a segment that cannot be built ({exc})") from None
        if s is not None:
            out.append(s)
            origin.append(first + k)
    for s in out:
        for z in _points_of(s):
            if not (math.isfinite(z.real) and math.isfinite(z.imag)):
                raise InputError(f"{where} has a NaN or infinite coordinate after its transforms")
    return out, origin


def _move_end(seg, end: complex):
    """``seg`` with its end point moved to ``end`` (a Bezier's last control point moves along)."""
    delta = end - seg.end
    if isinstance(seg, Line):
        return Line(seg.start, end) if seg.start != end else None
    if isinstance(seg, QuadraticBezier):
        return QuadraticBezier(seg.start, seg.control, end)
    if isinstance(seg, CubicBezier):
        return CubicBezier(seg.start, seg.control1, seg.control2 + delta, end)
    if seg.start == end:
        return None
    return _arc(seg.start, seg.radius, seg.rotation, seg.large_arc, seg.sweep, end)


def _points_of(seg) -> list[complex]:
    if isinstance(seg, Arc):
        return [seg.start, seg.end, seg.center]
    return list(seg.bpoints())


def _extent(segs) -> float:
    pts = np.array([[z.real, z.imag] for s in segs for z in _points_of(s)])
    return float(np.ptp(pts, axis=0).max()) if len(pts) else 0.0


def subpath_room() -> list[int]:
    """A fresh subpath budget for :func:`outlines` (one int, :data:`MAX_SUBPATHS`)."""
    return [MAX_SUBPATHS]


def outlines(item, budget: list[int], room: int | None = None, *, raws: list[RawSubpath] | None = None
             ) -> list[Outline]:
    """Every non-empty subpath of a shape element, in document coordinates.

    A subpath with Z (or ending where it starts) is closed; one ending a
    rounding-sized gap from its start is snapped shut. Open subpaths stay
    open (:func:`close` closes them). More than ``room`` subpaths with
    segments is a LimitError (:data:`MAX_SUBPATHS`), raised before any is built.
    ``raws``: the element's subpaths as :func:`raw_subpaths` parsed them already
    (they do not depend on its transform).
    """
    raws = raw_subpaths(item, budget) if raws is None else raws
    if sum(1 for raw in raws if raw.segments) > (MAX_SUBPATHS if room is None else room):
        raise LimitError(f"the drawing has more than the limit of {MAX_SUBPATHS} subpaths (closed outlines); "
                         f"--select a part of it or simplify it")
    result = []
    first = 1
    for k, raw in enumerate(raws):
        segs, origin = _segments(raw, item.ctm, item.label, first)
        first += len(raw.segments)
        if not segs:
            continue  # a lone moveto or a zero-length subpath draws nothing
        size = _extent(segs)
        gap = abs(segs[-1].end - segs[0].start)
        closed = raw.closed or gap <= CLOSE_TOL * size
        if closed and len(segs) > 1 and isinstance(segs[-1], Line) and gap == 0:
            tail = abs(segs[-1].end - segs[-1].start)
            if tail <= SNAP_TOL * size:  # the tiny line Z added: take it out, snap below
                segs.pop()
                origin.pop()
                gap = abs(segs[-1].end - segs[0].start)
        if closed and 0 < gap <= SNAP_TOL * size:
            # A Z that closes a rounding-sized gap (minified icons: "...4.225-13.94z"
            # ending 0.001 from the start) would add a tiny segment that usually
            # doubles back: a cusp. Move the last point onto the first instead.
            snapped = _move_end(segs[-1], segs[0].start)
            if snapped is None:
                segs.pop()
                origin.pop()
            else:
                segs[-1] = snapped
        elif closed and gap > 0:
            segs.append(Line(segs[-1].end, segs[0].start))
            origin.append(0)
        if not segs:
            continue
        result.append(Outline(segs, closed, origin, item.label, item.ctm, k))
    return result


def close(outline: Outline) -> Outline:
    """The open ``outline`` closed by a straight line back to its start, as a renderer fills it."""
    segs = list(outline.path)
    origin = list(outline.origin)
    size = _extent(segs)
    gap = abs(segs[-1].end - segs[0].start)
    if gap <= SNAP_TOL * size:
        snapped = _move_end(segs[-1], segs[0].start) if gap > 0 else segs[-1]
        if snapped is None:
            segs.pop()
            origin.pop()
        else:
            segs[-1] = snapped
    else:
        segs.append(Line(segs[-1].end, segs[0].start))
        origin.append(0)
    return Outline(segs, True, origin, outline.label, outline.ctm, outline.index)


def _probe(segs, per: int = 8) -> np.ndarray:
    """``per`` points on every segment (its start included, its end left to the next one)."""
    t = np.linspace(0.0, 1.0, per + 1)[:-1]
    z = np.concatenate([np.asarray(seg.point(t), dtype=complex).reshape(-1) for seg in segs])
    return np.column_stack([z.real, z.imag])


def has_area(outline: Outline, points: np.ndarray | None = None) -> bool:
    """False when the subpath's points all lie on one line (or one point): it draws nothing.
    ``points``: ``_probe(outline.path)``, if computed already."""
    P = _probe(outline.path) if points is None else points
    size = float(np.ptp(P, axis=0).max())
    if not size > 0:
        return False
    sv = np.linalg.svd(P - P.mean(axis=0), compute_uv=False)
    return bool(sv[1] > ZERO_AREA_TOL * sv[0])


def check_size(outline: Outline, where: str, points: np.ndarray | None = None) -> None:
    """LimitError for sizes and coordinates regmorph cannot morph accurately (``points``: as
    for :func:`has_area`)."""
    from morphcore.polygon import COORDINATE_LIMIT

    P = _probe(outline.path) if points is None else points
    size = float(np.ptp(P, axis=0).max())
    big = float(np.max(np.abs(P)))
    if not big <= COORDINATE_LIMIT or size < 1 / COORDINATE_LIMIT:
        raise LimitError(f"{where} spans {size:.3g} units with coordinates up to {big:.3g}; "
                         f"regmorph needs sizes and coordinates between {1 / COORDINATE_LIMIT:g} "
                         f"and {COORDINATE_LIMIT:g}: rescale the drawing")


def _tangent(seg, end: bool) -> complex:
    """Direction leaving ``seg``'s start (or arriving at its end), robust to repeated controls."""
    if isinstance(seg, Arc):
        d = seg.derivative(1.0 if end else 0.0)
        return d
    pts = list(seg.bpoints())
    if end:
        pts = pts[::-1]
    for p in pts[1:]:
        if p != pts[0]:
            return (pts[0] - p) if end else (p - pts[0])
    return 0j


_T17 = np.linspace(0.0, 1.0, 17)


def _seg_length(seg) -> float:
    if isinstance(seg, Line):
        return abs(seg.end - seg.start)
    return float(np.abs(np.diff(np.asarray(seg.point(_T17), dtype=complex))).sum())


def _reverses(a, b) -> bool:
    ta, tb = _tangent(a, True), _tangent(b, False)
    if ta == 0 or tb == 0:
        return False
    turn = math.atan2((ta.conjugate() * tb).imag, (ta.conjugate() * tb).real)
    return abs(turn) >= math.pi - REVERSAL_TOL


def file_point(outline: Outline, z: complex) -> tuple[float, float]:
    """A document point in the element's own (file) coordinates."""
    q = np.linalg.solve(outline.ctm, np.array([z.real, z.imag, 1.0]))
    return float(q[0]), float(q[1])


def where_is(outline: Outline, i: int, z: complex) -> str:
    """``path #2, segment 14 at (9.95, 3.99)`` for segment ``i`` of ``outline`` near ``z``."""
    x, y = file_point(outline, z)
    number = outline.origin[i]
    seg = f"segment {number}" if number else "the closing segment (Z)"
    return f"{outline.label}, {seg} at ({x:.4g}, {y:.4g})"


def remove_spikes(outline: Outline, drawing_size: float) -> tuple[Outline, list[str]]:
    """Remove rounding-sized pieces of a closed outline that double back.

    Returns the outline and one note per removed piece: a piece shorter than
    :data:`SPIKE_TOL` of ``drawing_size`` at a joint where the outline
    reverses direction goes, and its neighbour is stretched over it. A
    reversal between two longer pieces is a real cusp: it stays (see
    :func:`find_cusp`).
    """
    from .retrace import inner_spike, retrace_cut, slow_cubics

    segs = list(outline.path)
    origin = list(outline.origin)
    notes: list[str] = []
    tol = SPIKE_TOL * drawing_size
    kept, kept_origin = [], []
    slow = set(slow_cubics(segs))
    for i, (seg, num) in enumerate(zip(segs, origin)):  # a cubic whose tangent vanishes inside it
        cut = inner_spike(seg, tol) if i in slow else None
        if cut is not None and cut[1] != "line":
            x, y = file_point(outline, seg.start)
            which = f"segment {num}" if num else "its closing segment"
            notes.append(f"{outline.label}: removed a spike inside {which} near ({x:.4g}, {y:.4g}), " + (
                f"where it doubles back by less than {tol:.2g} units (rounding)" if cut[1] == "rounding" else
                "a hair that runs back along the outline (it encloses no area)"))
        pieces = [seg] if cut is None else cut[0]
        if not pieces and seg.start != seg.end:  # the hair leaves a gap: the segment before spans it
            moved = _move_end(kept[-1], seg.end) if kept else None
            if moved is None:
                pieces = [seg]
            else:
                kept[-1] = moved
        kept += pieces
        kept_origin += [num] * len(pieces)
    if kept:  # (a subpath of nothing but a hair keeps it: it has no area and is dropped as such)
        segs, origin = kept, kept_origin
    k = 0
    guard = 4 * len(segs) + 4
    while k < len(segs) and len(segs) > 1 and guard > 0:
        guard -= 1
        a, b = segs[k - 1], segs[k]  # the joint at the start of segment k (cyclic)
        if not _reverses(a, b):
            k += 1
            continue
        la, lb = _seg_length(a), _seg_length(b)
        if min(la, lb) > tol:
            rest = retrace_cut(a, b, tol)
            if rest is None:  # the two sides part: a real cusp
                k += 1
                continue
            # A hair: the shorter piece runs back along the longer one (it paints nothing).
            gone = (k - 1) % len(segs) if la <= lb else k
            stays = k if la <= lb else (k - 1) % len(segs)
            x, y = file_point(outline, a.end)
            num = origin[gone]
            which = f"segment {num}" if num else "its closing segment"
            notes.append(f"{outline.label}: removed {which} at ({x:.4g}, {y:.4g}), a {min(la, lb):.2g}-unit "
                         f"hair that runs back along the outline (it encloses no area)")
            if rest:
                segs[stays] = rest[0]
                del segs[gone]
                del origin[gone]
            else:  # out and back the same length: both go, and the outline meets itself again
                for j in sorted((gone, stays), reverse=True):
                    del segs[j]
                    del origin[j]
                if len(segs) > 1:
                    j = min(gone, stays) % len(segs)
                    moved = _move_end(segs[j - 1], segs[j].start)
                    if moved is not None:
                        segs[j - 1] = moved
            k = max(0, min(k, len(segs)) - 1)
            continue
        drop = (k - 1) % len(segs) if la <= lb else k  # the tiny one goes; its neighbour stretches over it
        dropped = segs[drop]
        x, y = file_point(outline, dropped.start)
        num = origin[drop]
        which = f"segment {num}" if num else "its closing segment"
        notes.append(f"{outline.label}: removed {which} at ({x:.4g}, {y:.4g}), a "
                     f"{_seg_length(dropped):.2g}-unit spike that doubles back (rounding)")
        prev = (drop - 1) % len(segs)
        nxt = (drop + 1) % len(segs)
        moved = _move_end(segs[prev], segs[nxt].start)
        segs[prev] = moved
        del segs[drop]
        del origin[drop]
        if moved is None:
            p = prev if prev < drop else prev - 1
            del segs[p]
            del origin[p]
        k = max(0, min(k, len(segs)) - 1)
    return Outline(segs, outline.closed, origin, outline.label, outline.ctm, outline.index), notes


def find_cusp(outline: Outline) -> str | None:
    """Where the closed outline reverses direction at a joint (a cusp), named as in the
    file (``path #2, segment 14 at (9.95, 3.99)``); None when it never does."""
    segs = outline.path
    if len(segs) < 2:
        return None
    for k in range(len(segs)):
        if _reverses(segs[k - 1], segs[k]):
            return where_is(outline, k, segs[k].start)
    return None


def locate(outline: Outline, point) -> str:
    """Where a document point lies on ``outline``, named as in the file."""
    z = complex(float(point[0]), float(point[1]))
    best, best_i = math.inf, 0
    for i, seg in enumerate(outline.path):
        d = float(np.min(np.abs(np.asarray(seg.point(_T17), dtype=complex) - z)))
        if d < best:
            best, best_i = d, i
    return where_is(outline, best_i, z)
