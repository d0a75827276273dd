"""What ``morph`` checks over a whole compound morph, beyond each frame's certificate.

- **Nesting** (:mod:`morphcore.nesting_repair`): no hole crosses or leaves its
  contour and no two holes of one contour cross, in any frame. A frame that
  breaks it is repaired by shrinking the part about a point of its contour's
  region; a frame that still breaks it is reported (``nesting_ok`` false, the
  frames listed) and ``morph`` prints one warning line.
- **New self-crossings** (:func:`morphcore.intersections.self_intersections`):
  frames in which some part crosses itself more often than in both inputs,
  counted as ``compare`` counts them. regmorph promises regular frames, not
  simple ones; a non-zero count is one warning line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from morphcore.intersections import self_intersections
from morphcore.nesting_repair import keep_nested

__all__ = ["PartsCheck", "settle_parts", "parts_warnings"]


@dataclass
class PartsCheck:
    """``nesting_ok`` and the failing / adjusted frame indices; ``crossing_frames``:
    frames with new self-crossings (None when not counted)."""

    nesting_ok: bool
    nesting_failed_frames: list[int]
    nesting_adjusted_frames: list[int]
    crossing_frames: list[int] | None
    frames: int
    #: What breaks the nesting first: ``(file, words)``, e.g. ``("a.svg", "source subpath 1
    #: leaves its contour (source subpath 0)")``; None when it holds (or is not known).
    first_fault: tuple[str, str] | None = None

    def as_report(self, times) -> dict:
        return {
            "nesting_ok": self.nesting_ok,
            "nesting_failed_frames": self.nesting_failed_frames,
            "nesting_failed_times": [float(times[f]) for f in self.nesting_failed_frames],
            "nesting_adjusted_frames": len(self.nesting_adjusted_frames),
            "frames_with_new_self_crossings": (None if self.crossing_frames is None
                                               else len(self.crossing_frames)),
            "new_self_crossing_frames": self.crossing_frames,
        }


def settle_parts(inputs, results, *, repair: bool = True, crossings: bool = True) -> PartsCheck:
    """Repair (in place, when ``repair``) and check the nesting of every frame,
    and count the frames with new self-crossings (when ``crossings``)."""
    frames = [m.frames for m in results]
    T = len(frames[0]) if frames else 0
    parents = [-1 if p.parent is None else p.parent for p in inputs.pairs]
    if repair:
        res = keep_nested(frames, parents)
        failed, adjusted, faults = np.flatnonzero(~res.ok), np.flatnonzero(res.adjusted), res.faults
    else:
        from morphcore.nesting import frame_faults

        faults = frame_faults(frames, parents) if len(frames) > 1 else {}
        failed, adjusted = sorted(faults), []
    crossing = None
    if crossings:
        new = np.zeros(T, dtype=bool)
        for m in results:
            new |= _new_crossings(m, adjusted, T)
        crossing = [int(f) for f in np.flatnonzero(new)]
    first = _fault_words(inputs, faults[int(failed[0])][0]) if len(failed) else None
    return PartsCheck(len(failed) == 0, [int(f) for f in failed], [int(f) for f in adjusted], crossing, T, first)


_WHY = {"crosses its parent": "crosses its contour ({})", "leaves its parent": "leaves its contour ({})",
        "crosses a sibling": "crosses {}", "lies inside a sibling": "lies inside {}"}


def _fault_words(inputs, fault) -> tuple[str, str]:
    """``(file, words)`` for one ``(part, other, why)`` of :func:`morphcore.nesting.nesting_faults`:
    the part named as the notes name it, by the file whose subpaths both parts are (the
    source's when both files have them)."""
    part, other, why = fault
    a, b = inputs.pairs[part], inputs.pairs[other]
    if a.source_index is not None and b.source_index is not None:
        side, name, i, j = "source", inputs.source_name, a.source_index, b.source_index
    elif a.target_index is not None and b.target_index is not None:
        side, name, i, j = "target", inputs.target_name, a.target_index, b.target_index
    else:  # a part born in one file against one dying in the other
        return inputs.target_name, f"{a.label} " + _WHY[why].format(b.label)
    return name, f"{side} subpath {i} " + _WHY[why].format(f"{side} subpath {j}")


def _new_crossings(m, adjusted, T: int) -> np.ndarray:
    """(T,) bool: frames of ``m`` with more self-crossings than either input has. The
    crossing-free mode counted them already (``m.crossings``): only the frames the
    nesting repair moved since are counted again."""
    rep = getattr(m, "crossings", None)
    ends = None
    new = np.zeros(T, dtype=bool)
    if rep is None:
        redo = np.arange(T)
    else:
        redo = np.asarray(adjusted, dtype=np.int64)
        new[list(rep.frames)] = True
        ends = rep.end_crossings
    if len(redo):
        frames = m.frames if rep is None else m.frames[redo]  # (every frame: no copy)
        if ends is None and m.setup.P0.shape == m.setup.P1.shape == frames.shape[1:]:
            # The inputs counted with the frames, in one call: each frame's count is its own.
            counts = self_intersections(np.concatenate([np.stack([m.setup.P0, m.setup.P1]), frames]))
            ends, counts = int(counts[:2].max()), counts[2:]
        else:
            if ends is None:
                ends = int(self_intersections(np.stack([m.setup.P0, m.setup.P1])).max())
            counts = self_intersections(frames)
        new[redo] = counts > ends  # more crossings than either input has
    return new


def parts_warnings(check: PartsCheck, times, name: str, reasons=()) -> list[str]:
    """The warning lines ``morph`` prints (none when all is well); ``reasons``
    (from the crossing-free mode) end the self-crossing line."""
    out = []
    if not check.nesting_ok:
        f = check.nesting_failed_frames
        what = "a hole crosses its contour or another hole"
        if check.first_fault is not None:  # the file whose part breaks out, and which part
            name, what = check.first_fault
        out.append(f"{name}: {len(f)} of {check.frames} frames break the nesting ({what}; first at "
                   f"t = {times[f[0]]:.4g}); see nesting_failed_frames in --report")
    if check.crossing_frames:
        f = check.crossing_frames
        out.append(f"{name}: {len(f)} of {check.frames} frames have new self-crossings (first at "
                   f"t = {times[f[0]]:.4g}); every frame is regular, but not every frame is simple"
                   + "".join(f"; {r}" for r in reasons))
    return out
