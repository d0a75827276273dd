"""A progress bar on stderr for jobs that take more than about a second.

The bar stays invisible for the first :data:`DELAY_S` seconds, so quick runs
print nothing; it is off entirely with ``-q`` and when stderr is not a
terminal (pipelines and Makefile logs get no carriage returns). It redraws at
most every :data:`REDRAW_S` seconds and clears its line when done, so the
notes and errors printed after it start on a clean line.

:func:`morph_chunks` splits a morph into pieces so the bar can move during the
solve; the split depends only on the solver, n and the number of frames, never
on whether a bar is shown, so output stays byte-identical either way.
"""

from __future__ import annotations

import sys
import time

import numpy as np

__all__ = ["DELAY_S", "REDRAW_S", "Progress", "morph_chunks", "merge_morphs", "run_chunked"]

#: Seconds before the bar first appears.
DELAY_S = 1.0
#: Seconds between redraws.
REDRAW_S = 0.1
#: Width of the bar in characters.
BAR_WIDTH = 30
#: Newton: frames per chunk such that a chunk holds about this many lengths.
NEWTON_CHUNK_VALUES = 4_000_000


class Progress:
    """A progress bar over ``total`` units of work, shown on a terminal only.

    Parameters
    ----------
    enabled : bool
        False (``-q``) makes every method a no-op.
    stream : file, optional
        Default ``sys.stderr``; the bar is drawn only if ``stream.isatty()``.
    clock : callable, optional
        Seconds (default ``time.monotonic``); injectable for tests.
    """

    def __init__(self, enabled: bool = True, stream=None, clock=time.monotonic) -> None:
        self.stream = sys.stderr if stream is None else stream
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(enabled and isatty is not None and isatty())
        self.clock = clock
        self.start = clock()
        self.total = 1
        self.done = 0
        self.label = ""
        self._last_draw = None
        self._drawn = False

    def stage(self, label: str, total: int) -> "Progress":
        """Start a stage of ``total`` units; use as ``with progress.stage(...):``.

        The bar of a stage appears only once the stage has run for
        :data:`DELAY_S` seconds, and its line is cleared when the stage ends
        (also on an error, so the error message starts on a clean line).
        """
        self.close()
        self.label, self.total, self.done = label, max(1, int(total)), 0
        self.start = self.clock()
        self._last_draw = None
        return self

    def advance(self, units: int = 1) -> None:
        self.done = min(self.total, self.done + units)
        self._draw()

    def _draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = self.clock()
        if now - self.start < DELAY_S:
            return
        if not force and self._last_draw is not None and now - self._last_draw < REDRAW_S \
                and self.done < self.total:
            return
        self._last_draw = now
        frac = self.done / self.total
        filled = int(round(BAR_WIDTH * frac))
        bar = "#" * filled + "-" * (BAR_WIDTH - filled)
        self.stream.write(f"\r{self.label:<10} [{bar}] {100 * frac:3.0f}%  {now - self.start:5.1f} s")
        self.stream.flush()
        self._drawn = True

    def close(self) -> None:
        """Clear the bar's line (if it was ever drawn)."""
        if self._drawn:
            self.stream.write("\r" + " " * (BAR_WIDTH + 32) + "\r")
            self.stream.flush()
            self._drawn = False

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False


def morph_chunks(n: int, times: np.ndarray, solver: str) -> list[np.ndarray]:
    """Split ``times`` into consecutive chunks for a morph with ``n`` vertices.

    ECOS solves one frame at a time anyway: one frame per chunk. The Newton
    solver runs a whole batch at once; it is split only when the batch holds
    more than :data:`NEWTON_CHUNK_VALUES` lengths (a fraction of a second),
    so ordinary morphs are a single call.
    """
    T = len(times)
    if solver == "ecos":
        size = 1
    else:
        size = max(2, NEWTON_CHUNK_VALUES // max(1, n))
    if size >= T:
        return [times]
    return [times[i:i + size] for i in range(0, T, size)]


def merge_morphs(parts: list):
    """One ``morphcore.Morph`` from morphs of consecutive time chunks of one pair.

    Every field that has one entry per frame (arrays whose first axis is the
    chunk's frame count, the certificate's arrays) and every list (notes,
    fallbacks) is concatenated; everything else (setup, solver) is taken from
    the first chunk.
    """
    from dataclasses import fields, replace

    if len(parts) == 1:
        return parts[0]
    sizes = [len(p.times) for p in parts]

    def merged(objs):
        out = {}
        for fd in fields(objs[0]):
            values = [getattr(o, fd.name) for o in objs]
            if all(isinstance(v, np.ndarray) and v.ndim >= 1 and v.shape[0] == T
                   for v, T in zip(values, sizes)):
                out[fd.name] = np.concatenate(values)
            elif isinstance(values[0], (list, tuple)):
                out[fd.name] = type(values[0])(item for v in values for item in v)
        return out

    cert = replace(parts[0].certificates, **merged([p.certificates for p in parts]))
    return replace(parts[0], certificates=cert, **{k: v for k, v in merged(parts).items()
                                                   if k != "certificates"})


def run_chunked(solve, times: np.ndarray, *, n: int, solver: str, progress: "Progress | None" = None):
    """``solve(times_chunk) -> Morph`` over :func:`morph_chunks` of ``times``, merged.

    Advances ``progress`` by one unit per chunk.
    """
    parts = []
    for chunk in morph_chunks(n, times, solver):
        parts.append(solve(chunk))
        if progress is not None:
            progress.advance()
    return merge_morphs(parts)
