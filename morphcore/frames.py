"""Frames of a two-curve morph, computed chunk by chunk (Algorithm 1, steps 5-7).

The closing solver works on chunks of frames small enough for its working
arrays to stay in cache (:func:`morphcore.closing.interpolated_chunks`). Each
chunk is rebuilt (5.3), placed (5.4, 5.5) and certified while it is at hand, and
only the finished vertices are stored: no (T, n) or (T, n, 2) intermediate is
ever allocated, which at large T x n costs more (page faults) than the
arithmetic.

:func:`iter_morph` goes one step further for big jobs: it yields the morph in
blocks of consecutive frames, so that a writer can stream them out with peak
memory bounded by one block whatever T x n is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .certificate import Certificate, certify
from .closing import interpolated_chunks
from .placement import place, rebuild
from .polygon import edge_lengths

__all__ = ["STREAM_VALUES", "FrameBlock", "solve_frames", "iter_morph", "concat_certificates"]

#: Above this many vertices (frames x n) per job, :func:`iter_morph` splits the
#: frames into blocks of about this many vertices (64 MiB of float64 x, y).
STREAM_VALUES = 1 << 22


@dataclass(frozen=True)
class FrameBlock:
    """Consecutive frames ``start .. start + len(times) - 1`` of a morph."""

    start: int
    times: np.ndarray
    frames: np.ndarray
    certificates: Certificate
    iterations: np.ndarray


def solve_frames(setup, times: np.ndarray, *, warm_start: bool = True,
                 out: np.ndarray | None = None) -> tuple[np.ndarray, Certificate, np.ndarray]:
    """Closed, rebuilt, placed and certified frames of ``setup`` at ``times``.

    ``setup`` is a :class:`morphcore.morph.MorphSetup`. Returns ``(frames (T, n, 2),
    certificates, iterations (T,))``; ``out`` optionally receives the frames.
    """
    times = np.asarray(times, dtype=np.float64)
    T, n = times.shape[0], setup.n
    frames = np.empty((T, n, 2)) if out is None else out
    iters = np.zeros(T, dtype=np.int64)
    closure = np.zeros(T)
    min_edge = np.zeros(T)
    max_turn = np.zeros(T)
    tau = np.zeros(T, dtype=np.int64)
    expected = setup.tau1 if setup.flips else setup.tau
    buf = ebuf = None
    for ch in interpolated_chunks(setup.L0, setup.L1, setup.phi0, setup.phi1, times,
                                  warm_start=warm_start):
        idx = ch.index
        m = idx.size
        if buf is None:
            buf, ebuf = np.empty((m, n, 2)), np.empty((m, n, 2))
        E = ebuf[:m]  # edge vectors L_j (cos phi_j, sin phi_j)
        np.multiply(ch.lengths, ch.cos, out=E[:, :, 0])
        np.multiply(ch.lengths, ch.sin, out=E[:, :, 1])
        F, gap = rebuild(E, out=buf[:m])  # (5.3); unit perimeter: the gap is relative
        # (5.5) and (5.4): interpolated diameter and centre of mass.
        t = times[idx]
        diam = (1 - t) * setup.diam0 + t * setup.diam1
        centre = (1 - t)[:, None] * setup.centre0 + t[:, None] * setup.centre1
        place(F, diam, centre, inplace=True)
        frames[idx] = F
        cert = certify(F, expected, closure=gap * edge_lengths(F).sum(axis=-1))
        closure[idx] = cert.closure
        min_edge[idx] = cert.min_edge
        max_turn[idx] = cert.max_turn
        tau[idx] = cert.turning_number
        iters[idx] = ch.iterations
    return frames, Certificate(closure, min_edge, max_turn, tau, int(expected)), iters


def iter_morph(setup, times, *, block_values: int = STREAM_VALUES, warm_start: bool = True):
    """Yield the morph of ``setup`` at ``times`` as :class:`FrameBlock` s of
    consecutive frames, each of about ``block_values`` vertices (at least one
    frame). Peak memory is that of one block, whatever the number of frames.
    """
    times = np.asarray(times, dtype=np.float64)
    T = times.shape[0]
    step = max(1, int(block_values) // max(1, setup.n))
    for lo in range(0, T, step):
        t = times[lo:lo + step]
        frames, cert, iters = solve_frames(setup, t, warm_start=warm_start)
        yield FrameBlock(lo, t, frames, cert, iters)


def concat_certificates(certs: list[Certificate]) -> Certificate:
    """One certificate for consecutive blocks (all with the same expected turning number)."""
    return Certificate(
        closure=np.concatenate([c.closure for c in certs]),
        min_edge=np.concatenate([c.min_edge for c in certs]),
        max_turn=np.concatenate([c.max_turn for c in certs]),
        turning_number=np.concatenate([c.turning_number for c in certs]),
        expected_turning_number=certs[0].expected_turning_number,
    )
