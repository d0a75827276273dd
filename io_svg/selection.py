"""What is morphed: the visible shapes of a drawing (or the part ``--select`` picks),
as closed outlines, with the repairs a renderer makes said in notes.

A selector is ``None`` (the whole drawing: every visible shape), ``"#id"``
or ``"id"`` (an element, or a group / use / symbol and everything drawn
through it), or ``"N"`` (the N-th visible shape, 1-based, in paint order).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from morphcore.errors import InputError, LimitError

from .drawing import Item, Walk
from .outline import Outline, check_size, close, has_area, outlines, _probe, raw_subpaths, remove_spikes, subpath_room

__all__ = ["Part", "select_items", "parts_of"]


@dataclass
class Part:
    """One shape element that is morphed: its closed outlines and its paint."""

    item: Item
    outlines: list[Outline] = field(default_factory=list)


def _offer(walk: Walk, visible: list[Item]) -> str:
    ids = walk.ids
    shown = ", ".join(ids[:12]) + (f" and {len(ids) - 12} more" if len(ids) > 12 else "")
    n = len(visible)
    shapes = f"{n} visible shape{'s' if n != 1 else ''}" + (f" (1..{n})" if n > 1 else "")
    return f"the file has ids {shown} and {shapes}" if ids else f"the file has no ids and {shapes}"


def select_items(walk: Walk, sel: str | None) -> tuple[list[Item], str | None]:
    """The shape items ``sel`` picks (visible ones, in paint order) and a label for them.

    Raises InputError naming what the file offers when nothing matches.
    """
    visible = [it for it in walk.shapes if it.visible]
    if sel is None:
        return visible, None
    text = sel.strip()
    if text.isdigit():
        n = int(text)
        if not 1 <= n <= len(visible):
            raise InputError(f"no visible shape number {n}; {_offer(walk, visible)}")
        return [visible[n - 1]], visible[n - 1].label
    key = text[1:] if text.startswith("#") else text
    for it in walk.unmorphable:
        if it.elem.get("id") == key:
            raise InputError(f"{it.label} is a <{it.tag}> element, which regmorph cannot read; "
                             f"convert it to a path first (e.g. Inkscape: Object to Path)")
    chosen = [it for it in visible if key in it.ids]
    if not chosen:  # an invisible element asked for by name is taken as it is
        chosen = [it for it in walk.shapes if key in it.ids]
    if not chosen:
        raise InputError(f"no element with id {key!r} draws a shape; {_offer(walk, visible)}")
    own = [it for it in chosen if it.elem.get("id") == key]
    label = own[0].label if len(own) == 1 and len(chosen) == 1 else f'<{_tag_of(walk, key)} id="{key}">'
    return chosen, label


def _tag_of(walk: Walk, key: str) -> str:
    for it in walk.shapes:
        if it.elem.get("id") == key:
            return it.tag
    return "g"


def _plural(n: int, word: str) -> str:
    return f"{word}{'s' if n != 1 else ''}"


def parts_of(items: list[Item], budget: list[int], notes: list[str], *, lenient: bool = True,
             room: list[int] | None = None, parsed: dict | None = None
             ) -> tuple[list[Part], list[tuple[Item, str]]]:
    """Closed outlines of ``items`` and the items left out, with why.

    Open subpaths of a filled element are closed as a renderer fills them;
    an element only stroked with an open subpath is left out (``"an open
    stroked path"``); subpaths without area are dropped; rounding-sized
    spikes are removed and real cusps refused (:func:`io_svg.outline.remove_spikes`).
    ``notes`` receives one line per repair. With ``lenient=False`` (a
    single element the user picked) an open stroked element is an error.
    ``room`` (one int, decremented in place, default io_svg.outline.MAX_SUBPATHS) is
    how many more subpaths the items may have (a LimitError past it).
    ``parsed``, when given, receives the raw subpaths of every stroked item by
    ``id(item)``, for outlining its stroke without parsing it again.
    """
    room = subpath_room() if room is None else room
    raw: list[tuple[Item, list[Outline]]] = []
    skipped: list[tuple[Item, str]] = []
    unreadable: list[InputError] = []
    for it in items:
        try:
            raws = raw_subpaths(it, budget)
            if parsed is not None and it.paint.strokes:
                parsed[id(it)] = raws
            outs = outlines(it, budget, room[0], raws=raws)
        except LimitError:
            raise
        except InputError as exc:
            if not lenient or len(items) == 1:
                raise
            # A renderer leaves out an element it cannot read (a circle without r,
            # path data that does not parse); so does the drawing, with a note.
            text = exc.message[len(it.label) + 1:] if exc.message.startswith(it.label + " ") else exc.message
            notes.append(f"skipped {it.label}, which cannot be drawn: it {text}")
            unreadable.append(exc)
            continue
        if not outs:
            skipped.append((it, "empty"))
            continue
        room[0] -= len(outs)
        open_ = [o for o in outs if not o.closed]
        if open_ and (not it.paint.fills or it.tag == "line"):
            if not lenient:
                k = open_[0].index
                raise InputError(
                    f"{it.label} is an open path that is only stroked (subpath {k} has no Z and no fill): "
                    f"regmorph morphs closed outlines; closing it silently would change the shape: "
                    f"add Z to close it, or convert the stroke to a path (Inkscape: Stroke to Path)")
            skipped.append((it, "an open stroked path"))
            continue
        if open_:
            ks = [str(o.index) for o in open_]
            notes.append(f"{it.label}: closed {_plural(len(ks), 'subpath')} {', '.join(ks)} (no Z) "
                         f"as a renderer fills {'it' if len(ks) == 1 else 'them'}")
            outs = [close(o) if not o.closed else o for o in outs]
        raw.append((it, outs))
    pts = [seg.point(t) for _, outs in raw for o in outs for seg in o.path for t in (0.0, 0.5)]
    size = float(np.ptp(np.array([[z.real, z.imag] for z in pts]), axis=0).max()) if pts else 0.0
    parts: list[Part] = []
    for it, outs in raw:
        kept = []
        flat = []
        for o in outs:
            points = _probe(o.path)
            if not has_area(o, points):
                flat.append(str(o.index))
                continue
            if math.isfinite(size) and size > 0:
                o, spike_notes = remove_spikes(o, size)
                notes.extend(spike_notes)
                if spike_notes:  # pieces removed: other points
                    points = None
                    if not o.path or not has_area(o):  # nothing but spikes and hairs
                        flat.append(str(o.index))
                        continue
            check_size(o, it.label if len(outs) == 1 else f"{it.label} subpath {o.index}", points)
            kept.append(o)
        if flat and kept:
            notes.append(f"{it.label}: dropped {_plural(len(flat), 'subpath')} {', '.join(flat)}, "
                         f"which {'encloses' if len(flat) == 1 else 'enclose'} no area")
        if not kept:
            skipped.append((it, "zero area"))
            continue
        parts.append(Part(it, kept))
    if not parts and unreadable:
        raise unreadable[0]
    return parts, skipped
