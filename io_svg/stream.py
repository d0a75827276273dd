"""Streaming SVG output for big jobs: frames go to the file block by block.

:func:`io_svg.write.animated_svg` builds every frame's ``d`` string in memory,
which for T frames of n vertices is about 20 T n bytes of text on top of the
frames themselves. :func:`write_animated_svg` writes the same bytes, but takes
the frames as an iterator of blocks and writes each block's ``d`` strings as
soon as they are formatted, so memory stays at one block. The viewBox must be
known first: :func:`bounds_box` turns the frames' running bounds (a first pass)
into the box :func:`io_svg.write.view_box` would compute from all frames.
"""

from __future__ import annotations

import numpy as np

from .write import DEFAULT_PRECISION, ShapeFrames, animated_svg, path_d, path_ds, units, view_box

__all__ = ["Bounds", "bounds_box", "write_animated_svg"]


class Bounds:
    """Running min and max of the vertices seen so far (for the viewBox)."""

    def __init__(self) -> None:
        self.lo = np.array([np.inf, np.inf])
        self.hi = -self.lo

    def add(self, frames: np.ndarray) -> None:
        F = np.asarray(frames).reshape(-1, 2)
        if F.size:
            self.lo = np.minimum(self.lo, F.min(axis=0))
            self.hi = np.maximum(self.hi, F.max(axis=0))


def bounds_box(bounds: Bounds, margin: float = 0.02):
    """The viewBox :func:`io_svg.write.view_box` gives for frames with these bounds."""
    corners = np.stack([bounds.lo, bounds.hi])[None]
    return view_box([ShapeFrames([corners])], margin=margin)


def write_animated_svg(fh, shapes: list[ShapeFrames], times, blocks, *, box, duration: float = 2.0,
                       repeat: str = "indefinite", precision: int | None = DEFAULT_PRECISION,
                       key_splines: str | None = None) -> None:
    """Write to text file ``fh`` exactly what :func:`io_svg.write.animated_svg` returns.

    ``shapes`` carry style, id and fill values; their ``subpaths`` need only the
    first frame (``(1, n_i, 2)`` or more). ``blocks(k)`` returns an iterator over
    shape k's frames in order, as lists of ``(B, n_i, 2)`` arrays (one per
    subpath, B frames per block). ``box`` is the viewBox (see :func:`bounds_box`).
    """
    scale, dec = units(box, precision)  # as animated_svg writes them
    firsts = [ShapeFrames([np.asarray(F)[:1] for F in s.subpaths], s.style, s.fill_values, s.id)
              for s in shapes]
    doc = animated_svg(firsts, times, duration=duration, repeat=repeat, precision=precision,
                       key_splines=key_splines, box=box)
    pos = 0
    for k, shape in enumerate(firsts):
        # With one frame, the animation's values are that frame's d: write the
        # document up to them, then every frame's d, then carry on.
        d0 = path_d([np.asarray(F[0]) * scale for F in shape.subpaths], dec)
        marker = f'values="{d0}"'
        at = doc.index(marker, pos) + len('values="')
        fh.write(doc[pos:at])
        first = True
        for block in blocks(k):
            ds = path_ds([np.asarray(F) * scale for F in block], dec)  # the block's frames at once
            if ds:
                if not first:
                    fh.write(";")
                fh.write(";".join(ds))
                first = False
        pos = at + len(d0)
    fh.write(doc[pos:])
