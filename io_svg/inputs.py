"""The one entry point the CLI calls: two SVG inputs -> polygon pairs ready to morph.

:func:`prepare_inputs` reads both shapes, pairs their subpaths, samples each
pair into corresponding polygons (correspondence, alignment, orientation fix)
and checks every polygon is regular, so that each pair can go straight to
``morphcore.morph(pair.P0, pair.P1, times)``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from morphcore.errors import InputError, RegmorphError
from morphcore.polygon import check_regular

from .pairing import UNPAIRED_MODES, matched_parts
from .read import Document, Shape, read_shape
from .sample import ALIGN_MODES, sample_pair

__all__ = [
    "CORRESPONDENCE_MODES",
    "SHRINK_SCALE",
    "Pair",
    "InputStyle",
    "MorphInputs",
    "prepare_inputs",
    "read_input_shape",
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


def read_input_shape(src, *, select=None, subpath=None, name: str | None = None) -> Shape:
    """The shape of one input: a path, bytes, ``(name, bytes)``, or a Shape already read."""
    return _read(src, name, select, subpath)


def _read(src, name: str | None, select, subpath) -> Shape:
    if isinstance(src, Shape):  # read once by the caller (e.g. to look for data-diagonals)
        return src
    if isinstance(src, tuple):  # (display name, bytes)
        name, src = src
    if isinstance(src, (bytes, bytearray)):
        return read_shape(bytes(src), select=select, subpath=subpath, name=name or "<stdin>")
    return read_shape(src, select=select, subpath=subpath, name=name or os.fspath(src))


def _assign_anchors(shape: Shape, k: int) -> list[tuple[str, np.ndarray]]:
    """Anchors of ``shape`` lying nearest to subpath ``k`` (all of them for one subpath)."""
    if len(shape.subpaths) == 1:
        return [(a.name, a.point) for a in shape.anchors]
    from .sample import Curve

    curves = [Curve(p) for p in shape.subpaths]
    out = []
    for a in shape.anchors:
        z = complex(a.point[0], a.point[1])
        dist = [float(np.min(np.abs(c.table_points - z))) for c in curves]
        if int(np.argmin(dist)) == k:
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
) -> MorphInputs:
    """Read, pair and sample two SVG shapes into polygon pairs ready to morph.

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
        Element id to read in both files.
    subpath : int, optional
        Morph only this (0-based) subpath of each shape.
    unpaired : {"refuse", "shrink"}
        Parts without partner: born and dying inside the part they belong to
        (default), or refused (InputError).

    Returns
    -------
    MorphInputs

    Raises
    ------
    InputError
        Any problem with either input; ``.source`` names the file.
    """
    if correspondence not in CORRESPONDENCE_MODES:
        raise InputError(f"{correspondence!r} is not a valid correspondence option, must be one of "
                         f"{', '.join(CORRESPONDENCE_MODES)}")
    if align not in ALIGN_MODES:
        raise InputError(f"{align!r} is not a valid align option, must be one of {', '.join(ALIGN_MODES)}")
    if unpaired not in UNPAIRED_MODES:
        raise InputError(f"{unpaired!r} is not a valid unpaired option, must be one of {', '.join(UNPAIRED_MODES)}")
    shape0 = _read(source, source_name, select, subpath)
    shape1 = _read(target, target_name, select, subpath)
    if correspondence == "anchors":
        for shape in (shape0, shape1):  # name the file that repeats an anchor
            names = [a.name for a in shape.anchors]
            dup = next((a for i, a in enumerate(names) if a in names[:i]), None)
            if dup is not None:
                raise InputError(f"two anchors are named {dup!r}; anchor names must be unique",
                                 source=shape.source)
    n0, n1 = shape0.source, shape1.source
    notes = [f"{n0}: {m}" for m in shape0.notes] + [f"{n1}: {m}" for m in shape1.notes]
    try:
        matching = matched_parts(shape0.subpaths, shape1.subpaths, unpaired=unpaired)
    except RegmorphError as exc:
        raise exc.with_source(n1)
    compound = len(matching.pairs) > 1
    pairs: list[Pair] = []
    for part in matching.pairs:
        i, j = part.source, part.target
        if i is not None and j is not None:
            label = f"subpath {i}" if i == j else f"source subpath {i} / target subpath {j}"
            tlabel = f"target subpath {j}" if compound else "target"
            a0 = _assign_anchors(shape0, i) if correspondence == "anchors" else None
            a1 = _assign_anchors(shape1, j) if correspondence == "anchors" else None
            try:
                smp = sample_pair(shape0.subpaths[i], shape1.subpaths[j], samples=samples,
                                  correspondence=correspondence, align=align, anchors0=a0, anchors1=a1,
                                  label=tlabel)
            except RegmorphError as exc:  # the source's own problems name the source
                raise exc.with_source(n0 if exc.message.startswith("source ") else n1)
            _check(smp.P0, f"source subpath {i}" if compound else "source", n0)
            _check(smp.P1, tlabel, n1)
            notes.extend(f"{n1}: {m}" for m in smp.notes)
            pairs.append(Pair(smp.P0, smp.P1, smp.s, "morph", label if compound else "shape", i, j,
                              smp.shift, smp.reversed, smp.k))
        else:
            pairs.append(_born_or_dying(part, shape0 if j is None else shape1, samples))
    _link_parents(pairs, matching)
    for side, name in ((0, n0), (1, n1)):  # one note per file: what dies there, what is born
        said = [text for s, text in matching.notes if s == side]
        if said:
            notes.append(f"{name}: {'; '.join(said)}")
    st0, st1 = shape0.style, shape1.style
    style = InputStyle(st0.fill, st1.fill, st0.stroke, st0.stroke_width, st0.fill_rule, st0.opacity)
    return MorphInputs(pairs, style, notes, shape0.document, shape1.document, n0, n1, shape0, shape1,
                       correspondence, align)


def _born_or_dying(part, shape: Shape, samples) -> Pair:
    """A part without partner as a pair: itself and its tiny copy about the seed."""
    dying = part.target is None
    idx = part.source if dying else part.target
    path = shape.subpaths[idx]
    smp = sample_pair(path, path, samples=samples, align="none")
    P = smp.P0
    _check(P, f"{'source' if dying else 'target'} subpath {idx}", shape.source)
    seed = np.asarray(part.seed, dtype=np.float64)
    tiny = seed + SHRINK_SCALE * (P - seed)
    if dying:
        return Pair(P, tiny, smp.s, "shrink", f"source subpath {idx} (shrinks)", idx, None, point=seed)
    return Pair(tiny, P, smp.s, "grow", f"target subpath {idx} (grows)", None, idx, point=seed)


def _link_parents(pairs: list[Pair], matching) -> None:
    """``Pair.parent``: the pair holding the contour of each hole, on either side."""
    of_source = {p.source_index: k for k, p in enumerate(pairs) if p.source_index is not None}
    of_target = {p.target_index: k for k, p in enumerate(pairs) if p.target_index is not None}
    for p in pairs:
        if p.source_index is not None and matching.source[p.source_index].parent >= 0:
            p.parent = of_source[matching.source[p.source_index].parent]
        elif p.target_index is not None and matching.target[p.target_index].parent >= 0:
            p.parent = of_target[matching.target[p.target_index].parent]


def _check(P: np.ndarray, what: str, source: str) -> None:
    try:
        check_regular(P, name=what)
    except RegmorphError as exc:
        raise exc.with_source(source)
