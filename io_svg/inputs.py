"""The one entry point the CLI calls: two SVG inputs -> polygon pairs ready to morph.

:func:`prepare_inputs` reads both shapes, pairs their subpaths, samples each
pair into corresponding polygons (correspondence, alignment, orientation fix)
and checks every polygon is regular, so that each pair can go straight to
``morphcore.morph(pair.P0, pair.P1, times)``.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field, replace

import numpy as np

from morphcore.errors import InputError, NotRegularError, RegmorphError
from morphcore.polygon import check_regular

from .flip_vertices import with_flip_vertices
from .cusp_cut import CUSP_MODES
from .pairing import UNPAIRED_MODES, matched_parts
from .part_notes import summarised
from .read import Document, Shape, read_shape
from .sample import ALIGN_MODES, sample_pairs

__all__ = [
    "CORRESPONDENCE_MODES",
    "SHRINK_SCALE",
    "Pair",
    "LayerPair",
    "InputStyle",
    "MorphInputs",
    "prepare_inputs",
    "read_input_shape",
    "choose_strokes",
]

CORRESPONDENCE_MODES = ("arclength", "nodes", "anchors")
#: A part without partner shrinks to (or grows from) this fraction of its size,
#: about the seed point chosen by :mod:`io_svg.pairing` (inside the part it belongs to).
SHRINK_SCALE = 1e-3


@dataclass
class Pair:
    """One source/target polygon pair, ready for ``morphcore.morph``.

    Attributes
    ----------
    P0, P1 : (n, 2) float64 arrays
        Corresponding vertices (same n), both regular.
    s : (n,) array
        Common correspondence parameter in [0, 1) of every vertex (for colouring).
    kind : {"morph", "shrink", "grow"}
        "shrink": a source subpath without partner; P1 is P0 scaled by
        :data:`SHRINK_SCALE` about ``point``. "grow": the reverse (P0 is P1 scaled).
    label : str
        E.g. ``"subpath 0"`` or ``"source subpath 2 (shrinks)"``.
    source_index, target_index : int or None
        Subpath indices in the files (None for the missing side).
    shift : float
        Normalised arc length of the target's start point.
    reversed : bool
        True when the target subpath was reversed to match the source orientation.
    k : int
        2 pi multiple found by ``--align angle`` (informational; morph recomputes k*).
    point : (2,) array or None
        Where a shrinking/growing subpath vanishes (its seed, see :mod:`io_svg.pairing`).
    parent : int or None
        Index in ``MorphInputs.pairs`` of the pair holding this part (the contour
        of a hole), or None for an outer part: the nesting every frame must keep.
    """

    P0: np.ndarray
    P1: np.ndarray
    s: np.ndarray
    kind: str
    label: str
    source_index: int | None
    target_index: int | None
    shift: float = 0.0
    reversed: bool = False
    k: int = 0
    point: np.ndarray | None = None
    parent: int | None = None
    layer: int = 0


@dataclass
class LayerPair:
    """A source layer and its partner: their paints, indices (None: no partner),
    ``kind`` ("morph", "shrink" or "grow"), the indices of its pairs and how its
    strokes were read."""

    paint0: object
    paint1: object
    source_layer: int | None
    target_layer: int | None
    kind: str
    pairs: list[int]
    #: How its strokes were read (``--strokes``): "outline", "centerline" or "none" (fills only).
    strokes: str = "none"


@dataclass(frozen=True)
class InputStyle:
    """Style for the output: the source's stroke and fill-rule, both fills."""

    fill0: str
    fill1: str
    stroke: str
    stroke_width: float
    fill_rule: str
    opacity: float = 1.0


@dataclass
class MorphInputs:
    """Everything the CLI needs from the two SVG inputs."""

    pairs: list[Pair]
    style: InputStyle
    notes: list[str]
    source_document: Document
    target_document: Document
    source_name: str
    target_name: str
    source_shape: Shape = field(repr=False)
    target_shape: Shape = field(repr=False)
    correspondence: str = "arclength"
    align: str = "angle"
    layers: list[LayerPair] = field(default_factory=list)
    fit: object = None
    box: object = None


def read_input_shape(src, *, select=None, subpath=None, name: str | None = None, strokes: str = "auto") -> Shape:
    """The shape of one input: a path, bytes, ``(name, bytes)``, or a Shape already read."""
    if isinstance(src, Shape):  # read once by the caller (e.g. to look for data-diagonals)
        return src
    if isinstance(src, tuple):  # (display name, bytes)
        name, src = src
    if isinstance(src, (bytes, bytearray)):
        from .filecache import cached_shape  # a batch worker keeps the shapes of earlier jobs

        data, name = bytes(src), name or "<stdin>"
        return cached_shape(data, name, (select, subpath, strokes),
                            lambda: read_shape(data, select=select, subpath=subpath, name=name, strokes=strokes))
    return read_shape(src, select=select, subpath=subpath, name=name or os.fspath(src), strokes=strokes)


def _open_stroke_keys(shape: Shape) -> set:
    """Paint keys of the stroked elements the centreline reading of ``shape`` skipped (open, or
    without area: a stroked line drawn as a filled path, whose fill is nothing)."""
    from .read import skipped_strokes

    return {it.paint.key() for it in skipped_strokes(shape.reading)} if shape.reading is not None else set()


def _draws_joins(shape: Shape, layer) -> bool:
    """True when the output's stroke (miter joins) draws the layer's strokes as the file does:
    its stroked elements join with miters, or its subpaths have no corner for a join to show."""
    r = shape.reading
    key = layer.paint.key()
    joins = {it.props.get("stroke-linejoin", "miter").strip().lower() for it in (r.items if r else [])
             if it.paint.strokes and it.paint.key() == key}
    if joins <= {"miter", "miter-clip", "arcs"}:
        return True
    from .sample import Curve

    try:
        return all(len(Curve(o.as_path()).corners()) == 0 for o in layer.oriented)
    except RegmorphError:  # a centreline with a cusp (feather book-open's spine): its outline has none
        return False


def choose_strokes(shape0: Shape, shape1: Shape, strokes: str) -> tuple[Shape, Shape]:
    """The two drawings with their strokes read as ``--strokes`` says.

    ``centerline``: as centrelines (open stroked paths skipped); ``outline``: every
    stroke as the region it paints; ``auto``: per layer pair with a stroke, the
    centrelines when every stroked subpath of both is closed and their parts pair one to
    one (no part born or dying) and the output's miter joins draw their corners as the
    files do, else the outlines of both layers; open stroked paths are always outlined.
    A layer without partner keeps its closed centrelines (it fades as it shrinks).
    """
    from .read import STROKE_MODES, outline_strokes

    if strokes not in STROKE_MODES:
        raise InputError(f"{strokes!r} is not a valid strokes option, must be one of {', '.join(STROKE_MODES)}")
    if strokes == "outline":
        return outline_strokes(shape0, None), outline_strokes(shape1, None)
    if strokes == "centerline":
        return outline_strokes(shape0, set()), outline_strokes(shape1, set())
    try:
        c0, c1 = outline_strokes(shape0, set()), outline_strokes(shape1, set())  # the centreline readings
    except InputError:  # a drawing of open strokes only: nothing but its outline to morph
        return outline_strokes(shape0, None), outline_strokes(shape1, None)
    from .layers import pair_layers

    keys0, keys1 = _open_stroke_keys(c0), _open_stroke_keys(c1)
    if not (any(layer.paint.strokes for layer in c0.layers) or any(layer.paint.strokes for layer in c1.layers)
            or keys0 or keys1):
        return c0, c1
    pairs = [(0, 0)] if len(c0.layers) == 1 and len(c1.layers) == 1 else pair_layers(c0.layers, c1.layers)
    for a, b in pairs:
        la = c0.layers[a] if a is not None else None
        lb = c1.layers[b] if b is not None else None
        if not ((la is not None and la.paint.strokes) or (lb is not None and lb.paint.strokes)):
            continue
        if la is None or lb is None:
            continue  # a layer without partner fades out as it shrinks (or in as it grows): no dot is left
        ka, kb = la.paint.key(), lb.paint.key()
        keep = ka not in keys0 and kb not in keys1 and _draws_joins(c0, la) and _draws_joins(c1, lb)
        if keep:
            m = matched_parts([o.as_path() for o in la.oriented], [o.as_path() for o in lb.oriented])
            keep = all(p.source is not None and p.target is not None for p in m.pairs)
        if not keep:
            keys0.add(ka)
            keys1.add(kb)
    return (outline_strokes(c0, keys0) if keys0 else c0), (outline_strokes(c1, keys1) if keys1 else c1)


def _assign_anchors(shape: Shape, path) -> list[tuple[str, np.ndarray]]:
    """Anchors of ``shape`` lying nearest to ``path`` among its subpaths (all of them for one subpath)."""
    if len(shape.subpaths) == 1:
        return [(a.name, a.point) for a in shape.anchors]
    from .sample import Curve

    mine = Curve(path)
    curves = [Curve(p) for p in shape.subpaths]
    out = []
    for a in shape.anchors:
        z = complex(a.point[0], a.point[1])
        dist = [float(np.min(np.abs(c.table_points - z))) for c in curves]
        if float(np.min(np.abs(mine.table_points - z))) <= min(dist):
            out.append((a.name, a.point))
    return out


def prepare_inputs(
    source,
    target,
    *,
    samples: int | None = None,
    correspondence: str = "arclength",
    align: str = "angle",
    select: str | None = None,
    subpath: int | None = None,
    unpaired: str = "shrink",
    source_name: str | None = None,
    target_name: str | None = None,
    source_select: str | None = None,
    target_select: str | None = None,
    fit: str = "viewbox",
    strokes: str = "auto",
    cusps: str = "refuse",
) -> MorphInputs:
    """Read, pair and sample two SVG drawings into polygon pairs ready to morph.

    Parameters
    ----------
    source, target : str, os.PathLike, bytes, (name, bytes) or Shape
        File paths, or document bytes (e.g. stdin for ``-``) with an optional
        display name as a ``(name, bytes)`` tuple or ``source_name``/``target_name``.
    samples : int, optional
        Uniform samples per subpath (default ``io_svg.sample.DEFAULT_SAMPLES``).
    correspondence : {"arclength", "nodes", "anchors"}
    align : {"angle", "position", "none"}
        Start-point choice for ``arclength``.
    select : str, optional
        What to read in both files (see :func:`io_svg.read.read_shape`);
        ``source_select``/``target_select`` override it for one file.
    subpath : int, optional
        Morph only this (0-based) subpath of each shape.
    unpaired : {"refuse", "shrink"}
        Parts without partner within a layer: born and dying inside the part
        they belong to (default), or refused (InputError).
    fit : {"viewbox", "bbox", "none"}
        How the target is placed in the source's coordinates (:mod:`io_svg.fit`).
    strokes : {"auto", "outline", "centerline"}
        Stroked elements as the regions their strokes paint, as centrelines drawn
        with the stroke, or chosen per layer pair (:func:`choose_strokes`).
    cusps : {"refuse", "cut"}
        A real cusp is refused (NotRegularError naming it), or its tip is cut off
        (:func:`io_svg.cusp_cut.cut_cusps`, with a note).

    Returns
    -------
    MorphInputs
        ``pairs`` in layer order; ``layers`` say which pairs draw each layer.

    Raises
    ------
    InputError
        Any problem with either input; ``.source`` names the file.
    """
    from .fit import fit_target, output_box
    from .layers import pair_layers

    if correspondence not in CORRESPONDENCE_MODES:
        raise InputError(f"{correspondence!r} is not a valid correspondence option, must be one of "
                         f"{', '.join(CORRESPONDENCE_MODES)}")
    if align not in ALIGN_MODES:
        raise InputError(f"{align!r} is not a valid align option, must be one of {', '.join(ALIGN_MODES)}")
    if unpaired not in UNPAIRED_MODES:
        raise InputError(f"{unpaired!r} is not a valid unpaired option, must be one of {', '.join(UNPAIRED_MODES)}")
    if cusps not in CUSP_MODES:
        raise InputError(f"{cusps!r} is not a valid cusps option, must be one of {', '.join(CUSP_MODES)}")
    shape0 = read_input_shape(source, name=source_name, subpath=subpath, strokes=strokes,
                              select=source_select if source_select is not None else select)
    shape1 = read_input_shape(target, name=target_name, subpath=subpath, strokes=strokes,
                              select=target_select if target_select is not None else select)
    shape0, shape1 = choose_strokes(shape0, shape1, strokes)
    if correspondence == "anchors":
        for shape in (shape0, shape1):  # name the file that repeats an anchor
            names = [a.name for a in shape.anchors]
            dup = next((a for i, a in enumerate(names) if a in names[:i]), None)
            if dup is not None:
                raise InputError(f"two anchors are named {dup!r}; anchor names must be unique",
                                 source=shape.source)
    try:
        shape1, fitted = fit_target(shape0, shape1, fit)
    except RegmorphError as exc:
        raise exc.with_source(shape1.source)
    n0, n1 = shape0.source, shape1.source
    notes = [f"{n0}: {m}" for m in shape0.notes] + [f"{n1}: {m}" for m in shape1.notes]
    groups0, groups1 = _layer_groups(shape0), _layer_groups(shape1)
    if cusps == "cut":
        groups0, groups1 = _cusps_cut(shape0, groups0, notes), _cusps_cut(shape1, groups1, notes)
    if len(groups0) == 1 and len(groups1) == 1:
        layer_pairs = [(0, 0)]
    else:
        layer_pairs = pair_layers(shape0.layers, shape1.layers)
    compound = len(shape0.subpaths) > 1 or len(shape1.subpaths) > 1 or len(layer_pairs) > 1
    pairs: list[Pair] = []
    layers: list[LayerPair] = []
    for a, b in layer_pairs:
        first = len(pairs)
        if a is not None and b is not None:
            pairs.extend(_morph_layer(shape0, shape1, groups0[a], groups1[b], samples, correspondence,
                                      align, unpaired, compound, notes, len(layers), first))
            kind = "morph"
        else:
            side = 0 if b is None else 1
            shape = shape0 if side == 0 else shape1
            idx = groups0[a] if side == 0 else groups1[b]  # type: ignore[index]
            pairs.extend(_vanishing_layer(shape, idx, side, samples, len(layers)))
            lab = _layer_label(shape, a if side == 0 else b)
            notes.append(f"{shape.source}: {lab} has no partner in the {'target' if side == 0 else 'source'}; "
                         f"it {'shrinks into its centre, fading out' if side == 0 else 'grows from its centre, fading in'}")
            kind = "shrink" if side == 0 else "grow"
        p0 = shape0.layers[a].paint if a is not None and shape0.layers else None
        p1 = shape1.layers[b].paint if b is not None and shape1.layers else None
        # A layer without partner fades as it shrinks (or appears as it grows): a
        # stroke would otherwise stay as a dot at its centre.
        p0 = p0 if p0 is not None else (replace(p1, opacity=0.0) if p1 is not None else None)
        p1 = p1 if p1 is not None else (replace(p0, opacity=0.0) if p0 is not None else None)
        modes = [shape.layers[k].strokes for shape, k in ((shape0, a), (shape1, b)) if k is not None and shape.layers]
        mode = "outline" if "outline" in modes else "centerline" if "centerline" in modes else "none"
        layers.append(LayerPair(p0, p1, a, b, kind, list(range(first, len(pairs))), mode))
    st0, st1 = shape0.style, shape1.style
    style = InputStyle(st0.fill, st1.fill, st0.stroke, st0.stroke_width, st0.fill_rule, st0.opacity)
    return MorphInputs(pairs, style, notes, shape0.document, shape1.document, n0, n1, shape0, shape1,
                       correspondence, align, layers, fitted, output_box(shape0))


@dataclass
class _Sub:
    """A subpath to morph: its number in messages, its Path and where it is in the file."""

    index: int
    path: object
    outline: object = None


def _layer_groups(shape: Shape) -> list[list[_Sub]]:
    """The subpaths each layer of ``shape`` morphs (one group when it has no layers),
    numbered through the layers."""
    if not shape.layers:
        return [[_Sub(k, p) for k, p in enumerate(shape.subpaths)]]
    out, k = [], 0
    for layer in shape.layers:
        out.append([_Sub(k + i, o.as_path(), o) for i, o in enumerate(layer.oriented)])
        k += len(layer.oriented)
    return out


def _cusps_cut(shape: Shape, groups: list[list[_Sub]], notes: list[str]) -> list[list[_Sub]]:
    """``groups`` with the tip of every real cusp cut off (``--cusps cut``), said in ``notes``."""
    from .cusp_cut import cut_cusps
    from .outline import _extent

    size = _extent([seg for g in groups for sub in g if sub.outline is not None for seg in sub.outline.path])
    if not size > 0:
        return groups
    out = []
    for g in groups:
        kept = []
        for sub in g:
            if sub.outline is not None:
                o, said = cut_cusps(sub.outline, size)
                if said:
                    notes.extend(f"{shape.source}: {m}" for m in said)
                    sub = _Sub(sub.index, o.as_path(), o)
            kept.append(sub)
        out.append(kept)
    return out


def _layer_label(shape: Shape, k: int | None) -> str:
    layer = shape.layers[k] if k is not None and shape.layers else None
    if layer is None:
        return "the drawing"
    from .styles import hex_colour

    labels = ", ".join(layer.labels[:3]) + (" ..." if len(layer.labels) > 3 else "")
    return f"the layer painted {hex_colour(layer.paint.fill)} ({labels})"


def _morph_layer(shape0, shape1, g0, g1, samples, correspondence, align, unpaired, compound, notes,
                 layer: int, first: int) -> list[Pair]:
    """The pairs of one source layer and its partner (subpaths matched as trees by
    :func:`io_svg.pairing.matched_parts`); ``first`` is the index its first pair gets."""
    n0, n1 = shape0.source, shape1.source
    if len(g0) == 1 and len(g1) > 1 and g0[0].outline is not None and all(x.outline is not None for x in g1):
        from .layers import orientation, reversed_outline

        # A compound target is oriented for the nonzero rule with outer contours
        # positive; against a single negative source subpath, turn it all round
        # (nonzero draws it the same) so that no subpath is reversed alone.
        if orientation(g0[0].outline) < 0:
            g1 = [_Sub(x.index, reversed_outline(x.outline).as_path(), reversed_outline(x.outline)) for x in g1]
    for shape, group in ((shape0, g0), (shape1, g1)):
        _refuse_cusps(shape, group)
    try:
        matching = matched_parts([x.path for x in g0], [x.path for x in g1], unpaired=unpaired)
    except NotRegularError:  # a cusp inside a segment: name the file and the place that have it
        _refuse_irregular(shape0, g0)
        _refuse_irregular(shape1, g1)
        raise
    except RegmorphError as exc:
        raise exc.with_source(n1)
    out: list[Pair] = []
    at0: dict[int, int] = {}  # local source / target index -> position in out
    at1: dict[int, int] = {}
    # Every pair of the layer is sampled in one batch (io_svg.sample.sample_pairs); the
    # results are taken in order, so the first problem is the one reported, as one by one.
    jobs, late = [], None
    for part in matching.pairs:
        a = g0[part.source] if part.source is not None else None
        b = g1[part.target] if part.target is not None else None
        if a is None or b is None:
            sub = a if b is None else b
            jobs.append(dict(path0=sub.path, path1=sub.path, samples=samples, align="none"))
            continue
        try:
            a0 = _assign_anchors(shape0, a.path) if correspondence == "anchors" else None
            a1 = _assign_anchors(shape1, b.path) if correspondence == "anchors" else None
        except RegmorphError as exc:
            late = exc  # after the problems of the pairs before it
            break
        jobs.append(dict(path0=a.path, path1=b.path, samples=samples, correspondence=correspondence, align=align,
                         anchors0=a0, anchors1=a1, label=f"target subpath {b.index}" if compound else "target"))
    for part, job, smp in zip(matching.pairs, jobs, sample_pairs(jobs)):
        li, lj = part.source, part.target
        a = g0[li] if li is not None else None
        b = g1[lj] if lj is not None else None
        if li is not None:
            at0[li] = first + len(out)
        if lj is not None:
            at1[lj] = first + len(out)
        if a is not None and b is not None:
            i, j = a.index, b.index
            label = f"subpath {i}" if i == j else f"source subpath {i} / target subpath {j}"
            tlabel = job["label"]
            if isinstance(smp, NotRegularError):
                _refuse_irregular(shape0, [a])
                _refuse_irregular(shape1, [b])
            if isinstance(smp, RegmorphError):  # the source's own problems name the source
                raise smp.with_source(shape0.source if smp.message.startswith("source ") else shape1.source)
            _check(smp.P0, f"source subpath {i}" if compound else "source", n0, a.outline)
            _check(smp.P1, tlabel, n1, b.outline)
            notes.extend(f"{n1}: {m}" for m in smp.notes)
            # Turning numbers that differ (--allow-flips): a vertex where each flip goes, placed
            # by the curves, so that the flips land at the same places at every sampling.
            P0, P1, s = with_flip_vertices(a.path, b.path, smp, correspondence)
            out.append(Pair(P0, P1, s, "morph", label if compound else "shape", i, j,
                            smp.shift, smp.reversed, smp.k, layer=layer))
        else:
            out.append(_born_or_dying(part, a if b is None else b, shape0 if b is None else shape1, smp, layer))
    if late is not None:
        raise late
    # Pair.parent: the pair holding the contour of each hole. A subpath inside one
    # drawn the same way round is no hole of it: pieces of one paint that overlap
    # (a bar across a frame, drawn as two elements) fill where either does.
    by_pos0 = {at: x for x, at in at0.items()}
    by_pos1 = {at: x for x, at in at1.items()}
    for k, p in enumerate(out):
        li, lj = by_pos0.get(first + k), by_pos1.get(first + k)
        if li is not None and _holds(matching.source, li):
            p.parent = at0[matching.source[li].parent]
        elif lj is not None and _holds(matching.target, lj):
            p.parent = at1[matching.target[lj].parent]
    for side, name in ((0, n0), (1, n1)):  # one note per file: what dies there, what is born
        said = summarised([text for s, text in matching.notes if s == side])
        if said:
            notes.append(f"{name}: {'; '.join(said)}")
    return out


def _holds(info, k: int) -> bool:
    """True when subpath ``k`` is a hole (or an island) of its container: wound the other way."""
    parent = info[k].parent
    return parent >= 0 and (info[k].area > 0) != (info[parent].area > 0)


def _born_or_dying(part, sub: _Sub, shape: Shape, smp, layer: int) -> Pair:
    """A part without partner as a pair: itself (``smp``, sampled with itself) and its
    tiny copy about the seed."""
    dying = part.target is None
    idx = sub.index
    if isinstance(smp, RegmorphError):
        _refuse_irregular(shape, [sub])
        raise smp
    P = smp.P0
    _check(P, f"{'source' if dying else 'target'} subpath {idx}", shape.source, sub.outline)
    seed = np.asarray(part.seed, dtype=np.float64)
    tiny = seed + SHRINK_SCALE * (P - seed)
    if dying:
        return Pair(P, tiny, smp.s, "shrink", f"source subpath {idx} (shrinks)", idx, None, point=seed,
                    layer=layer)
    return Pair(tiny, P, smp.s, "grow", f"target subpath {idx} (grows)", None, idx, point=seed, layer=layer)


def _refuse_cusps(shape: Shape, group: list[_Sub]) -> None:
    """NotRegularError at the first joint where a subpath turns back on itself."""
    from .outline import find_cusp

    for sub in group:
        where = find_cusp(sub.outline) if sub.outline is not None else None
        if where is not None:
            raise _cusp_error(where, shape.source)


def _cusp_error(where: str, source: str) -> NotRegularError:
    """The refusal of a real cusp at a joint, ``where`` as :func:`io_svg.outline.where_is` names it."""
    return NotRegularError(f"{where} is a cusp: the outline turns back on itself there; regmorph morphs outlines "
                           f"without cusps: round the point or remove the back-and-forth, or pass --cusps cut to "
                           f"cut its tip off", source=source)


def _refuse_irregular(shape: Shape, group: list[_Sub]) -> None:
    """NotRegularError, named as in ``shape``'s file, for the first subpath of ``group`` whose
    curve is not regular (a cusp inside a segment, found by its exact turning number).

    Only for a morph that has already failed so: the matching and the sampler meet the cusp
    on paths of either file, and this says which file, element and segment (numbered as in
    the file's path data, whichever way round the subpath is morphed)."""
    from .curve_turning import curve_turning
    from .outline import where_is

    for sub in group:
        try:
            curve_turning(sub.path)
        except NotRegularError as exc:
            seg, z = getattr(exc, "segment", None), getattr(exc, "point", None)
            if sub.outline is None or seg is None:
                raise NotRegularError(f"subpath {sub.index} is not regular: {exc.message}",
                                      source=shape.source) from None
            where = where_is(sub.outline, seg, z)
            if getattr(exc, "inside", False):
                raise NotRegularError(f"{where} has a cusp inside the segment: its direction reverses there; "
                                      f"regmorph morphs outlines without cusps: smooth it or split it there, "
                                      f"or pass --cusps cut to cut its tip off", source=shape.source) from None
            raise _cusp_error(where, shape.source) from None


def _vanishing_layer(shape: Shape, group: list[_Sub], side: int, samples, layer: int) -> list[Pair]:
    """A layer without partner: every subpath shrinks into (or grows from) the layer's centre."""
    _refuse_cusps(shape, group)
    polys = []
    jobs = [dict(path0=sub.path, path1=sub.path, samples=samples, align="none") for sub in group]
    for sub, smp in zip(group, sample_pairs(jobs)):
        if isinstance(smp, RegmorphError):
            _refuse_irregular(shape, [sub])
            raise smp
        _check(smp.P0, f"{'source' if side == 0 else 'target'} subpath {sub.index}", shape.source, sub.outline)
        polys.append((sub.index, smp))
    allpts = np.concatenate([smp.P0 for _, smp in polys])
    centre = (allpts.min(axis=0) + allpts.max(axis=0)) / 2
    out = []
    for k, smp in polys:
        P = smp.P0
        tiny = centre + SHRINK_SCALE * (P - centre)
        if side == 0:
            out.append(Pair(P, tiny, smp.s, "shrink", f"source subpath {k} (shrinks)", k, None,
                            point=centre, layer=layer))
        else:
            out.append(Pair(tiny, P, smp.s, "grow", f"target subpath {k} (grows)", None, k,
                            point=centre, layer=layer))
    return out


def _check(P: np.ndarray, what: str, source: str, outline=None) -> None:
    """check_regular, with a failure located in the file (element, segment, coordinates)."""
    try:
        check_regular(P, name=what)
    except NotRegularError as exc:
        m = re.search(r"vertex (\d+)", str(exc))
        if outline is None or m is None:
            raise exc.with_source(source)
        from .outline import locate

        where = locate(outline, P[int(m.group(1))])
        reason = "a cusp, where the outline turns back on itself" if "cusp" in str(exc) else \
            "two points closer than the sampling can separate"
        raise NotRegularError(f"{where} is not regular: {reason}; regmorph morphs outlines without cusps: "
                              f"round the point or remove the back-and-forth", source=source) from None
    except RegmorphError as exc:
        raise exc.with_source(source)
