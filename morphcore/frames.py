"""The one frame-assembly step of a two-curve morph (Algorithm 1, steps 5-7).

Every morph of two polygons - plain, with flips, the control polygons of a
B-spline morph - goes through :func:`solve_frames`: close the ideal curve of
each frame (5.1), rebuild it from its edges (5.3), place it (5.4, 5.5) and
certify it against the turning number that frame must have (one array,
:func:`morphcore.ideal.expected_turning_numbers`).

Frames are closed by the one fallback ladder of :mod:`morphcore.ladder`.
The closing works on chunks of frames small enough for its working arrays to
stay in cache (:func:`morphcore.closing.interpolated_chunks`). Each chunk is
rebuilt, placed and certified while it is at hand, and only the finished
vertices are stored: no (T, n) or (T, n, 2) intermediate is ever allocated,
which at large T x n costs more (page faults) than the arithmetic.

:func:`iter_morph` goes one step further for big jobs: it yields the morph in
blocks of consecutive frames, so that a writer can stream them out with peak
memory bounded by one block whatever T x n is.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .certificate import Certificate, certify
from .closing import ClosedChunk, climb_chunk, interpolated_chunks
from .errors import InputError
from .ideal import MorphSetup, expected_turning_numbers
from .ladder import ECOS
from .placement import placed_frames
from .tolerances import MAX_NEWTON_ITER, STREAM_VALUES

__all__ = ["STREAM_VALUES", "FrameBlock", "solve_frames", "iter_morph", "SOLVERS"]

#: The closing solvers :func:`solve_frames` knows.
SOLVERS = ("newton", "ecos")
#: Frames per chunk of the ECOS path (it solves one frame at a time anyway).
_ECOS_CHUNK = 64


@dataclass(frozen=True)
class FrameBlock:
    """Consecutive frames ``start .. start + len(times) - 1`` of a morph.

    What :func:`solve_frames` returns, and each block :func:`iter_morph` yields.

    Attributes
    ----------
    start : int
    times : (T,) array
    frames : (T, n, 2) array
    certificates : :class:`~morphcore.certificate.Certificate`
    iterations : (T,) int array
        Newton iterations (zeros for ECOS).
    fallback : tuple of dict
        Frames Newton could not close, closed by ECOS instead:
        ``{"t": ..., "newton": "<why Newton failed>"}`` each, by time.
    rungs : (T,) int array
        The rung of the fallback ladder that closed each frame
        (:data:`morphcore.ladder.RUNGS`).
    """

    start: int
    times: np.ndarray
    frames: np.ndarray
    certificates: Certificate
    iterations: np.ndarray
    fallback: tuple = ()
    rungs: np.ndarray | None = None


def solve_frames(setup: MorphSetup, times, *, solver: str = "newton", warm_start: bool = True,
                 max_iter: int = MAX_NEWTON_ITER, out: np.ndarray | None = None) -> FrameBlock:
    """Closed, rebuilt, placed and certified frames of ``setup`` at ``times``.

    Every frame is closed by the fallback ladder (:mod:`morphcore.ladder`):
    batched Newton, warm-started, then from the ideal curve, then Newton on
    the dual and ECOS, each rung only for the frames the one before left
    unconverged. A frame no rung closes raises :class:`SolverError` naming
    its t: an unconverged frame is never returned. ``solver="ecos"`` closes
    every frame with the reference instead.

    Parameters
    ----------
    setup : MorphSetup
        From :func:`morphcore.ideal.prepare` or :func:`morphcore.flips.prepare_with_flips`.
    times : (T,) array_like
    solver : {"newton", "ecos"}
    warm_start : bool
        Start each chunk of frames from the previous ones (Newton only).
    max_iter : int
        Newton iterations before a frame climbs to the next rung.
    out : (T, n, 2) array, optional
        Receives the frames.

    Returns
    -------
    FrameBlock
    """
    if solver not in SOLVERS:
        raise InputError(f"{solver!r} is not a valid solver, must be one of 'newton', 'ecos'")
    times = np.asarray(times, dtype=np.float64)
    T, n = times.shape[0], setup.n
    frames = np.empty((T, n, 2)) if out is None else out
    iters = np.zeros(T, dtype=np.int64)
    rungs = np.zeros(T, dtype=np.int8)
    closure, min_edge, max_turn = np.zeros(T), np.zeros(T), np.zeros(T)
    tau = np.zeros(T, dtype=np.int64)
    expected = expected_turning_numbers(setup, times)
    fallback = []
    chunks = (interpolated_chunks(setup.L0, setup.L1, setup.phi0, setup.phi1, times, warm_start=warm_start,
                                  max_iter=max_iter)
              if solver == "newton" else _ecos_chunks(setup, times))
    buf = None
    for ch in chunks:
        idx = ch.index
        m = idx.size
        if buf is None:
            buf = np.empty((m, n, 2))
        fallback += climb_chunk(ch, times[idx])
        # (5.3) rebuilt from the edges L_j (cos phi_j, sin phi_j), then (5.5) and (5.4):
        # the interpolated diameter and centre of mass.
        t = times[idx]
        diam = (1 - t) * setup.diam0 + t * setup.diam1
        centre = (1 - t)[:, None] * setup.centre0 + t[:, None] * setup.centre1
        F, x, y, gap = placed_frames(ch.lengths, ch.lengths * ch.cos, ch.lengths * ch.sin, diam, centre,
                                     out=buf[:m])
        frames[idx] = F
        # Certified on the rebuilt vertices (placing only scales and moves them);
        # unit perimeter: the gap is relative.
        cert = certify(None, expected[idx], closure_ratio=gap, planes=(x, y))
        closure[idx] = cert.closure
        min_edge[idx] = cert.min_edge
        max_turn[idx] = cert.max_turn
        tau[idx] = cert.turning_number
        iters[idx] = ch.iterations
        rungs[idx] = ch.rungs
    fallback.sort(key=lambda rec: rec["t"])
    return FrameBlock(0, times, frames, Certificate(closure, min_edge, max_turn, tau, expected), iters,
                      tuple(fallback), rungs)


def _ecos_chunks(setup: MorphSetup, times: np.ndarray):
    """Chunks of frames closed by the ECOS reference (``solver="ecos"``)."""
    from .reference import ecos_close  # cvxpy is imported only here

    T = len(times)
    for lo in range(0, T, _ECOS_CHUNK):
        idx = np.arange(lo, min(T, lo + _ECOS_CHUNK))
        t = times[idx][:, None]
        a = (1 - t) * setup.L0 + t * setup.L1
        a /= a.sum(axis=1, keepdims=True)
        phi = (1 - t) * setup.phi0 + t * setup.phi1
        L = np.stack([ecos_close(a[f], phi[f]) for f in range(len(idx))])
        zeros = np.zeros(len(idx))
        yield ClosedChunk(idx, L, np.cos(phi), np.sin(phi), zeros.astype(np.int64), zeros,
                          np.zeros((len(idx), 3)), a, np.full(len(idx), ECOS, dtype=np.int8))


def iter_morph(setup: MorphSetup, times, *, block_values: int | None = None, warm_start: bool = True):
    """Yield the morph of ``setup`` at ``times`` as :class:`FrameBlock` s of
    consecutive frames, each of about ``block_values`` vertices (at least one
    frame; default :data:`STREAM_VALUES`). Peak memory is that of one block,
    whatever the number of frames.
    """
    times = np.asarray(times, dtype=np.float64)
    T = times.shape[0]
    block_values = STREAM_VALUES if block_values is None else block_values
    step = max(1, int(block_values) // max(1, setup.n))
    for lo in range(0, T, step):
        yield replace(solve_frames(setup, times[lo:lo + step], warm_start=warm_start), start=lo)
