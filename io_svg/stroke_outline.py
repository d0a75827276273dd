"""The region a stroke paints, as closed outlines of a filled shape.

A stroked element is morphed as what it draws: its centreline is flattened
within a tolerance (rigorous chord bounds, :mod:`io_svg.chord_bounds`), cut
into dashes when it has a ``stroke-dasharray``, and buffered by half the
stroke width with its ``stroke-linecap`` (butt, round, square) and
``stroke-linejoin`` (miter up to ``stroke-miterlimit``, then bevel; round;
bevel) by GEOS through shapely. Stroking happens in the element's own
coordinates, before its transform, so the buffer is built there and then
mapped by the transform: exact for every affine transform, non-uniform
scales and skews included. A closed subpath is buffered as a ring (no caps).

The regions of one paint (several strokes, and fills of the same colour) are
united into one clean region with holes, simplified within the tolerance
and cleaned of zero-length edges and cusps, and returned as closed line
outlines oriented for the nonzero rule (outer boundaries positive, holes
negative), painted with the stroke's colour and opacity.

Error budget, for the tolerance ``eps`` (absolute, document units): a third
for the flattening (the buffer of a curve moves at most as far as the curve:
Minkowski sums are 1-Lipschitz in the Hausdorff distance), a third for the
polygons GEOS puts on round caps and joins, a third for the simplification.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from svgpathtools import Line, Path

from morphcore.errors import InputError, LimitError

from .outline import REVERSAL_TOL, Outline, outlines, raw_subpaths
from .transform import IDENTITY

__all__ = ["CAPS", "JOINS", "MAX_ROUNDS", "Stroke", "stroke_of", "flatten", "stroke_region", "fill_region",
           "region_outlines", "outlined_parts"]

#: SVG ``stroke-linecap`` -> shapely ``cap_style``.
CAPS = {"butt": "flat", "round": "round", "square": "square"}
#: SVG ``stroke-linejoin`` values read (SVG 2's miter-clip and arcs draw as miter, as in browsers).
JOINS = ("miter", "round", "bevel")
#: Halving rounds of the flattening at most (each piece's bound shrinks when it is split).
MAX_ROUNDS = 40
#: Largest angle between a chord of the flattening and the tangents it replaces.
MAX_CHORD_ANGLE = math.pi / 8
#: Shortest edge kept in an outline, as a fraction of the tolerance (shorter: merged).
MIN_EDGE = 1e-3
#: Most dashes one element's stroke is cut into (a tiny pattern on a long path: bounded work).
MAX_DASHES = 1_000
#: Most vertices the flattening of one subpath may have.
MAX_FLAT_VERTICES = 200_000
#: A region subpath whose area is below this fraction of eps^2 draws nothing.
MIN_AREA = 1e-2


@dataclass(frozen=True)
class Stroke:
    """How an element is stroked, in its own coordinates: half the width, the cap and join,
    the miter limit and the dash pattern (empty: solid) with its offset."""

    half_width: float
    cap: str = "butt"
    join: str = "miter"
    miter_limit: float = 4.0
    dashes: tuple[float, ...] = ()
    dash_offset: float = 0.0


def _number(text: str | None, default: float) -> float:
    try:
        v = float((text or "").strip())
    except ValueError:
        return default
    return v if math.isfinite(v) else default


def stroke_of(item) -> Stroke:
    """The :class:`Stroke` of a walked item (:class:`io_svg.drawing.Item`).

    The paint's stroke width is in document units (scaled by the transform's
    area factor when walked); here it is taken back to the element's units.
    Values a browser ignores (a negative width in a dash array, an unknown
    cap) are ignored here too.
    """
    from .units import length

    props = item.props
    scale = math.sqrt(abs(float(np.linalg.det(item.ctm[:2, :2]))))
    width = item.paint.stroke_width / scale if scale > 0 else 0.0
    cap = props.get("stroke-linecap", "butt").strip().lower()
    join = props.get("stroke-linejoin", "miter").strip().lower()
    join = "miter" if join in ("miter-clip", "arcs") else join
    limit = _number(props.get("stroke-miterlimit"), 4.0)
    vw, vh = item.viewport
    diag = math.hypot(vw, vh) / math.sqrt(2)
    dashes: tuple[float, ...] = ()
    text = props.get("stroke-dasharray", "none").strip()
    if text and text.lower() != "none":
        try:
            vals = [length(w, item.label, "stroke-dasharray", diag) for w in text.replace(",", " ").split()]
        except InputError:
            vals = []
        if vals and all(v >= 0 for v in vals) and sum(vals) > 0:
            dashes = tuple(vals * 2 if len(vals) % 2 else vals)
    try:
        offset = length(props.get("stroke-dashoffset", "0"), item.label, "stroke-dashoffset", diag)
    except InputError:
        offset = 0.0
    return Stroke(0.5 * width, cap if cap in CAPS else "butt", join if join in JOINS else "miter",
                  limit if limit >= 1 else 4.0, dashes, offset)


# ------------------------------------------------------------------ flattening


def flatten(segs, eps: float, half_width: float = 0.0) -> np.ndarray:
    """Points (n, 2) of a polyline within ``eps`` (Hausdorff) of the segments ``segs``.

    The ends of every segment are vertices. Besides the distance, the angle
    between a chord and the tangents under it is kept so small that a
    stroke of half width ``half_width`` built on the chords stays within
    ``eps`` of the curve's: at a joint (where a corner's miter, or a cap,
    takes its direction from the chord) within ``eps / half_width``; inside a
    segment so that the miters at the chords' own joints stick out less than
    ``eps``. Returns the points in order, the end of the last segment
    included (for a closed subpath it repeats the first).

    >>> from svgpathtools import Arc
    >>> P = flatten([Arc(1, 1 + 1j, 0, False, True, -1)], 1e-3)
    >>> float(np.abs(np.hypot(P[:, 0], P[:, 1]) - 1).max()) < 1e-12, len(P) > 10
    (True, True)
    """
    from .chord_bounds import chord_deviation, hausdorff_bound
    from .sample import Curve

    c = Curve(Path(*segs))
    m = c.m
    ga = np.arange(m, dtype=np.float64)
    gb = ga + 1.0
    at_joint = max(eps / half_width, 1e-9) if half_width > 0 else MAX_CHORD_ANGLE
    inside = math.acos(1.0 / (1.0 + eps / half_width)) if half_width > 0 else MAX_CHORD_ANGLE
    lim_joint, lim_inside = min(at_joint, MAX_CHORD_ANGLE), min(inside, MAX_CHORD_ANGLE)

    def point(g: np.ndarray) -> np.ndarray:
        seg = np.minimum(np.floor(g).astype(np.int64), m - 1)
        return c.eval(seg, np.clip(g - seg, 0.0, 1.0))

    for _ in range(MAX_ROUNDS):
        za, zb = point(ga), point(gb)
        chord = zb - za
        D = chord_deviation(c.segments, c.hodograph, ga, gb, chord)
        H = hausdorff_bound(c.segments, ga, gb, za, chord, D)
        joint = (ga == np.floor(ga)) | (gb == np.ceil(gb))
        bad = ~(H <= eps) | ~(D <= np.where(joint, lim_joint, lim_inside))
        bad &= (gb - ga) > 1e-9
        if not bad.any():
            break
        mid = 0.5 * (ga[bad] + gb[bad])
        if len(ga) + len(mid) > MAX_FLAT_VERTICES:
            raise LimitError(f"its stroke needs more than {MAX_FLAT_VERTICES} vertices to be outlined within "
                             f"the tolerance; simplify it, or use --strokes centerline")
        ga = np.sort(np.concatenate([ga, mid]))
        gb = np.append(ga[1:], float(m))
    z = np.append(point(ga), point(np.array([float(m)])))
    return np.column_stack([z.real, z.imag])


# ------------------------------------------------------------------ buffering


def _dashed(P: np.ndarray, stroke: Stroke) -> list[np.ndarray]:
    """The dashes of the polyline ``P`` (cut at arc lengths of the pattern, from its offset)."""
    d = np.hypot(*np.diff(P, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(d)])
    total = float(s[-1])
    period = sum(stroke.dashes)
    bounds = np.cumsum((0.0,) + stroke.dashes)  # on/off switch points inside one period
    start = -(stroke.dash_offset % period)
    out = []
    k = 0
    if (total - start) / period * len(stroke.dashes) / 2 > MAX_DASHES:
        raise LimitError(f"its stroke-dasharray cuts it into more than {MAX_DASHES} dashes; use a longer "
                         f"pattern, or --strokes centerline")
    while start + k * period <= total:
        base = start + k * period
        for i in range(0, len(stroke.dashes), 2):
            a, b = max(base + bounds[i], 0.0), min(base + bounds[i + 1], total)
            if b < a or b < 0 or a > total:
                continue
            if b == a and base + bounds[i + 1] > base + bounds[i]:
                continue  # a dash clipped to nothing at an end
            inner = (s > a) & (s < b)
            pts = np.vstack([_at(P, s, a), P[inner], _at(P, s, b)])
            out.append(pts)
        k += 1
    return out


def _at(P: np.ndarray, s: np.ndarray, x: float) -> np.ndarray:
    """The point at arc length ``x`` along the polyline ``P`` (cumulative lengths ``s``)."""
    return np.column_stack([np.interp(x, s, P[:, 0]), np.interp(x, s, P[:, 1])])


def _dot(P: np.ndarray, stroke: Stroke, quad_segs: int):
    """A zero-length dash (or subpath): a round cap draws a disc, a square cap a square."""
    import shapely

    centre = shapely.Point(P[0])
    if stroke.cap == "round":
        return centre.buffer(stroke.half_width, quad_segs=quad_segs)
    if stroke.cap == "square":
        return centre.buffer(stroke.half_width, cap_style="square")
    return None


def _miters(P: np.ndarray, closed: bool, hw: float, limit: float, eps: float) -> list:
    """The miter tips the bevelled buffer of ``P`` lacks: one quadrilateral per joint whose
    miter length is within ``limit`` (SVG bevels beyond it) and sticks out more than ``eps``."""
    import shapely

    Q = P[:-1] if closed else P
    d = np.diff(np.vstack([Q, Q[:1]]) if closed else Q, axis=0)
    n = np.hypot(d[:, 0], d[:, 1])
    keep = n > 0
    if closed:
        d, V = d[keep], Q[keep]
    else:
        d, V = d[keep], Q[:-1][keep]
    if len(d) < 2:
        return []
    u = d / np.hypot(d[:, 0], d[:, 1])[:, None]
    if closed:
        a, b, v = np.roll(u, 1, axis=0), u, V  # into vertex i along a, out along b
    else:
        a, b, v = u[:-1], u[1:], V[1:]
    cos = np.clip(np.sum(a * b, axis=1), -1.0, 1.0)
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    half = np.sqrt(np.maximum(0.5 * (1.0 + cos), 0.0))  # cos of half the turn
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = 1.0 / half  # SVG's miter length over stroke width
        stick = hw * (ratio - half)  # how far the tip lies beyond the bevel
    sel = (ratio <= limit) & (stick > eps) & (cross != 0)
    out = []
    for ai, bi, vi, ci, co in zip(a[sel], b[sel], v[sel], cross[sel], cos[sel]):
        s = -np.sign(ci)  # the outer side is to the right of a left turn
        na = s * hw * np.array([-ai[1], ai[0]])
        nb = s * hw * np.array([-bi[1], bi[0]])
        tip = vi + (na + nb) / (1.0 + co)
        out.append(shapely.Polygon([vi, vi + na, tip, vi + nb]))
    return out


def stroke_region(polylines: list[tuple[np.ndarray, bool]], stroke: Stroke, eps: float):
    """The region the stroke of ``polylines`` ((points, closed) each, own coordinates) paints.

    ``eps`` bounds the error of the round caps and joins (GEOS approximates a
    quarter circle by ``quad_segs`` chords). Returns a shapely geometry
    (possibly empty).

    >>> import numpy as np
    >>> seg = (np.array([[0.0, 0.0], [10.0, 0.0]]), False)
    >>> round(stroke_region([seg], Stroke(1.0, "square"), 1e-3).area, 9)
    24.0
    """
    import shapely

    hw = stroke.half_width
    if not hw > 0:
        return shapely.Polygon()
    step = 2.0 * math.acos(max(1.0 - eps / hw, -1.0))  # the angle one chord may span
    quad_segs = int(min(max(math.ceil((math.pi / 2) / max(step, 1e-6)), 1), 512))
    join = "bevel" if stroke.join == "miter" else stroke.join
    pieces = []
    for P, closed in polylines:
        runs = [(P, closed)] if not stroke.dashes else [(D, False) for D in _dashed(P, stroke)]
        for R, ring in runs:
            if len(R) < 2 or not np.any(np.hypot(*np.diff(R, axis=0).T) > 0):
                dot = _dot(R, stroke, quad_segs) if len(R) else None
                if dot is not None:
                    pieces.append(dot)
                continue
            line = shapely.LineString(R)
            cap = CAPS[stroke.cap]
            pieces.append(line.buffer(hw, quad_segs=quad_segs, cap_style=cap, join_style=join))
            if stroke.join == "miter":
                pieces.extend(_miters(R, ring, hw, stroke.miter_limit, eps / 100))
    return shapely.unary_union(pieces) if pieces else shapely.Polygon()


def fill_region(rings: list[np.ndarray], rule: str):
    """The region closed polygons ``rings`` fill under ``rule`` (nonzero or evenodd).

    The rings' edges cut the plane into faces (GEOS polygonize); a face is
    filled when the rings' total winding number around a point inside it is
    non-zero (odd for evenodd).

    >>> import numpy as np
    >>> outer = np.array([[0.0, 0], [4, 0], [4, 4], [0, 4]]); inner = 1 + outer / 2
    >>> fill_region([outer, inner], "evenodd").area, fill_region([outer, inner], "nonzero").area
    (12.0, 16.0)
    """
    import shapely

    from .layers import _total_windings

    rings = [R for R in rings if len(R) >= 3]
    if not rings:
        return shapely.Polygon()
    lines = shapely.unary_union([shapely.LinearRing(R) for R in rings])
    faces = list(shapely.get_parts(shapely.polygonize(shapely.get_parts(lines))))
    faces = [f for f in faces if f.area > 0]
    if not faces:
        return shapely.Polygon()
    pts = np.array([f.point_on_surface().coords[0] for f in faces])
    w = _total_windings(pts, rings)
    keep = (w % 2 == 1) if rule == "evenodd" else (w != 0)
    return shapely.unary_union([f for f, k in zip(faces, keep) if k])


# ------------------------------------------------------------------ region -> outlines


def _clean_ring(Z: np.ndarray, tiny: float) -> np.ndarray:
    """A closed ring (no repeated end point) without edges shorter than ``tiny`` and
    without vertices where it doubles back (a cusp), which the reader would refuse."""
    Z = np.asarray(Z, dtype=np.float64)
    for _ in range(len(Z) + 1):
        if len(Z) < 3:
            return Z
        nxt = np.roll(Z, -1, axis=0)
        short = np.hypot(*(nxt - Z).T) <= tiny
        a = Z - np.roll(Z, 1, axis=0)
        b = nxt - Z
        ang = np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], np.sum(a * b, axis=1))
        back = np.abs(ang) >= math.pi - 10 * REVERSAL_TOL
        drop = short | back
        if not drop.any():
            return Z
        first = int(np.flatnonzero(drop)[0])  # one at a time: neighbours change
        Z = np.delete(Z, first, axis=0)
    return Z


def region_outlines(region, eps: float, label: str) -> list[Outline]:
    """Closed line outlines (document coordinates) of a shapely region, simplified within
    ``eps``: every polygon's exterior positive (shoelace), its holes negative."""
    import shapely

    simple = shapely.make_valid(region.simplify(eps, preserve_topology=True))
    out: list[Outline] = []
    tiny = MIN_EDGE * eps
    for poly in shapely.get_parts(simple):
        if poly.geom_type == "MultiPolygon" or poly.geom_type == "GeometryCollection":
            polys = [p for p in shapely.get_parts(poly) if p.geom_type == "Polygon"]
        elif poly.geom_type == "Polygon":
            polys = [poly]
        else:
            continue  # lines or points left by make_valid: no area
        for p in polys:
            p = shapely.geometry.polygon.orient(p, 1.0)
            for ring in (p.exterior, *p.interiors):
                Z = _clean_ring(np.asarray(ring.coords)[:-1], tiny)
                if len(Z) < 3 or abs(_shoelace(Z)) < MIN_AREA * eps * eps:
                    continue
                z = Z[:, 0] + 1j * Z[:, 1]
                segs = [Line(a, b) for a, b in zip(z, np.roll(z, -1))]
                out.append(Outline(segs, True, list(range(1, len(segs) + 1)), label, IDENTITY.copy(), len(out)))
    return out


def _shoelace(Z: np.ndarray) -> float:
    x, y = Z[:, 0], Z[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


# ------------------------------------------------------------------ parts


def _to_document(geom, M: np.ndarray):
    import shapely.affinity

    return shapely.affinity.affine_transform(geom, [M[0, 0], M[0, 1], M[1, 0], M[1, 1], M[0, 2], M[1, 2]])


def _region_paint(paint):
    """A stroke's paint as the fill of its outline region."""
    return replace(paint, fill=paint.stroke, fill_opacity=paint.stroke_opacity, fill_current=paint.stroke_current,
                   stroke=None, stroke_current=False, fill_rule="nonzero")


def _fill_only(paint):
    return replace(paint, stroke=None, stroke_current=False)


def _stroke_piece(item, eps: float, raws=None):
    """The region (document coordinates) the stroke of ``item`` paints; ``raws``: its raw
    subpaths if they were parsed already."""
    from .pathdata import MAX_SEGMENTS

    local = replace(item, ctm=IDENTITY.copy())
    raws = raw_subpaths(local, [MAX_SEGMENTS]) if raws is None else raws
    subs = outlines(local, [MAX_SEGMENTS], raws=raws)
    stroke = stroke_of(item)
    sv = np.linalg.svd(item.ctm[:2, :2], compute_uv=False)
    eps_local = eps / max(float(sv[0]), 1e-300)  # local distances grow at most by the largest singular value
    try:
        polylines = [(flatten(o.path, eps_local / 3, stroke.half_width), o.closed) for o in subs]
        # A subpath of zero length ("M12 16 L12 16", feather's dots) has no outline, but its
        # round or square caps draw a dot (SVG 2, 'stroke-linecap'); a lone moveto draws nothing.
        polylines += [(np.array([[r.start.real, r.start.imag]] * 2), False)
                      for r in raws if r.segments and _zero_length(r)]
        region = stroke_region(polylines, stroke, eps_local / 3)
    except LimitError as exc:
        raise LimitError(f"{item.label}: {exc.message}") from None
    return _to_document(region, item.ctm)


def _zero_length(raw) -> bool:
    """True when every point of a raw subpath is its start (it has length 0)."""
    return all(z == raw.start for seg in raw.segments for z in seg[1:] if isinstance(z, complex))


def _fill_piece(part, eps: float):
    rings = [flatten(o.path, eps / 3)[:-1] for o in part.outlines]
    return fill_region(rings, part.item.paint.fill_rule)


def outlined_parts(items, parts, keys, eps: float, parsed: dict | None = None) -> tuple[list, set, set]:
    """Parts to morph, with the strokes of ``items`` whose paint key is in ``keys`` (None:
    every stroke) replaced by the regions they paint.

    ``parts`` are the closed parts the reader made of ``items``
    (:func:`io_svg.selection.parts_of`; open stroked items have none). An
    element both filled and stroked gives its fill (as it was) and its
    stroke region. All the regions of one paint, and the fills of that paint,
    are united into one part, placed where its first piece was in paint
    order. Returns (parts, ids of the items whose strokes were outlined, the paint keys of
    the outlined regions). ``parsed``: the items' raw subpaths by ``id(item)``, as
    :func:`io_svg.selection.parts_of` parsed them (others are parsed here).
    """
    from .selection import Part

    by_item = {id(p.item): p for p in parts}
    pieces: list[tuple[tuple, object, object]] = []  # (paint key, Part as it is, or (item, geometry))
    done = set()
    for it in items:
        part = by_item.get(id(it))
        paint = it.paint
        if paint.strokes and (keys is None or paint.key() in keys) and it.visible:
            done.add(id(it))
            if paint.fills and part is not None and it.tag != "line":
                fp = _fill_only(paint)
                pieces.append((fp.key(), Part(replace(it, paint=fp), part.outlines), None))
            rp = _region_paint(paint)
            pieces.append((rp.key(), None, (replace(it, paint=rp),
                           _stroke_piece(it, eps, (parsed or {}).get(id(it))))))
        elif part is not None:
            pieces.append((paint.key(), part, None))
    region_keys = {k for k, _, g in pieces if g is not None}
    import shapely

    out, seen = [], {}
    for k, part, made in pieces:
        if k not in region_keys:
            out.append(part)
            continue
        geom = made[1] if made is not None else _fill_piece(part, eps)
        item = made[0] if made is not None else part.item
        if k not in seen:
            seen[k] = (len(out), item, [])
            out.append(None)
        seen[k][2].append(geom)
    for at, item, geoms in seen.values():
        region = shapely.unary_union(geoms)
        label = f"{item.label} (stroke outline)"
        out[at] = Part(item, region_outlines(region, eps, label))
    return [p for p in out if p is not None and p.outlines], done, region_keys
