"""``regmorph morph`` for big jobs: frames computed and written block by block.

When frames x vertices is above :data:`morphcore.frames.STREAM_VALUES` (about
4 million vertices, 64 MiB of coordinates) or the in-memory limit
(:data:`morphcore.tolerances.MAX_FRAME_VERTICES`) the frames are never all in memory:

1. a first pass morphs every pair in blocks of consecutive frames
   (:func:`morphcore.frames.iter_morph`), keeping only the bounds for the
   viewBox, the certificates and the iterations; a frame that fails its
   certificate stops the job before anything is written;
2. a second pass recomputes the same blocks (deterministically: the same
   numbers) and writes them as they come: the ``values`` of the animation
   (:func:`io_svg.stream.write_animated_svg`), or one file per frame.

The output is the same file the one-shot path writes for the same frames.
Streaming covers the Newton solver and the plain regular morph written as an
animated SVG or an SVG frame sequence, without ping-pong or filmstrip; other
combinations keep the one-shot path and its memory limit.
"""

from __future__ import annotations

import codecs
import json
import time
from types import SimpleNamespace

import numpy as np

from morphcore.errors import RegmorphError

from .common import check_certified

__all__ = ["streamable", "stream_morph"]


def streamable(inputs, anim, *, solver: str, method: str, allow_flips: bool, filmstrip) -> bool:
    """Whether this job is big enough to stream and of a kind the streaming path writes."""
    from morphcore.frames import STREAM_VALUES
    from morphcore.tolerances import MAX_FRAME_VERTICES

    # Streamed above the block size, and above what may be held in memory.
    total = len(anim.times) * sum(len(p.P0) for p in inputs.pairs)
    return (total > min(STREAM_VALUES, MAX_FRAME_VERTICES) and solver == "newton" and method == "regmorph"
            and not allow_flips and not filmstrip and anim.kind in ("svg", "frames") and anim.loop != "pingpong")


def _blocks(setups, times):
    """Blocks of frames of every pair, in step: one FrameBlock per pair each time."""
    from morphcore.frames import STREAM_VALUES, iter_morph

    # The same frames per block for every pair (so that blocks line up), with
    # the vertices of one block over all pairs about STREAM_VALUES.
    step = max(1, STREAM_VALUES // max(1, sum(s.n for s in setups)))
    yield from zip(*[iter_morph(s, times, block_values=step * s.n) for s in setups])


def stream_morph(inputs, anim, output: str, *, shapes_for, clock: dict, report=None,
                 report_args: dict | None = None, progress=None) -> None:
    """Morph ``inputs`` at ``anim.times`` and write ``output``, block by block.

    ``shapes_for(results)`` builds the output shapes from per-pair results
    whose ``frames`` hold the first frame only (the style, ids and fills);
    ``report``/``report_args`` write the JSON report as the one-shot path does.
    """
    from io_svg.atomic import AtomicGroup, atomic_open, atomic_write
    from io_svg.stream import Bounds, bounds_box, write_animated_svg
    from morphcore.certificate import concat_certificates
    from morphcore.ideal import prepare

    times = anim.times
    setups = []
    for pair in inputs.pairs:
        name = inputs.target_name if pair.kind != "shrink" else inputs.source_name
        try:
            setups.append(prepare(pair.P0, pair.P1))
        except RegmorphError as exc:
            raise exc.with_source(f"{name} ({pair.label})" if len(inputs.pairs) > 1 else name)
    # Pass 1: bounds, certificates, iterations.
    bounds = Bounds()
    certs = [[] for _ in setups]
    iters = [[] for _ in setups]
    firsts = [None] * len(setups)
    n_blocks = 0
    for blocks in _blocks(setups, times):
        n_blocks += 1
        for k, blk in enumerate(blocks):
            bounds.add(blk.frames)
            certs[k].append(blk.certificates)
            iters[k].append(blk.iterations)
            if firsts[k] is None:
                firsts[k] = blk.frames[:1].copy()
    results = []
    for k, setup in enumerate(setups):
        cert = concat_certificates(certs[k])
        check_certified(cert, times, inputs.target_name)
        results.append(SimpleNamespace(frames=firsts[k], times=times, certificates=cert,
                                       iterations=np.concatenate(iters[k]), setup=setup,
                                       solver="newton", notes=[], fallback=()))
    clock["morph"] = time.perf_counter()
    shapes = shapes_for(results)
    box = shapes[0].box if shapes and shapes[0].box is not None else bounds_box(bounds)  # the source's frame
    bar = progress.stage("write", n_blocks) if progress is not None else None

    def blocks_of(shape_index):
        # The CLI's single output shape holds every pair as a subpath.
        for blocks in _blocks(setups, times):
            if bar is not None:
                bar.advance()
            yield [blk.frames for blk in blocks]

    with AtomicGroup():
        if anim.kind == "svg":
            from io_svg.easing import smil_timing

            key_times, splines = smil_timing(times, anim.easing)
            repeat = "1" if anim.loop == "once" else "indefinite"
            with atomic_open(output) as fh:
                write_animated_svg(codecs.getwriter("utf-8")(fh), shapes, key_times, blocks_of, box=box,
                                   duration=anim.duration, repeat=repeat, precision=anim.precision,
                                   key_splines=splines)
        else:
            _write_frames(output, shapes, blocks_of, box, anim, len(times))
        clock["write"] = time.perf_counter()
        if bar is not None:
            bar.close()
        if report is not None:
            from .report import build_report

            data = build_report(inputs, results, times, clock=clock, output=output, **(report_args or {}))
            atomic_write(report, json.dumps(data, indent=2) + "\n")


def _write_frames(pattern: str, shapes, blocks_of, box, anim, T: int) -> None:
    """One static SVG per frame, block by block (names checked first)."""
    from io_svg.atomic import AtomicGroup
    from io_svg.write import ShapeFrames, static_svg

    from .outputs import frame_names

    names = frame_names(pattern, T)
    shape = shapes[0]
    f0 = 0
    with AtomicGroup() as group:
        for block in blocks_of(0):
            B = block[0].shape[0]
            fills = shape.fill_values[f0:f0 + B] if shape.fill_values else None
            part = [ShapeFrames(block, shape.style, fills, shape.id)]
            for f in range(B):
                group.write(names[f0 + f], static_svg(part, f, box=box, precision=anim.precision))
            f0 += B
