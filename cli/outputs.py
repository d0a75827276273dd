"""What the commands write: animated SVG, frame sequences, GIF, filmstrips.

The output kind follows from ``-o``:

- ``out.svg`` or ``-``: an animated SVG (SMIL);
- a printf pattern (``frames/f_%04d.svg`` or ``.png``): one file per frame;
- ``out.gif``: an animated GIF.

How ``--frames``, ``--duration`` and ``--fps`` interact: ``--frames`` (default
60) is the number of morph frames, source and target included; ``--duration``
(default 2 s) is the time from source to target. ``--fps`` is derived from
those two, or, when given, replaces one of them: with ``--fps`` alone (or with
``--duration``), frames = round(duration x fps) + 1; with ``--fps`` and
``--frames``, duration = (frames - 1) / fps. Giving all three is a usage error.
In an animated SVG the browser interpolates between frames, so fps only sets
how many keyframes there are; in GIFs and frame sequences each frame is shown
for duration / (frames - 1).

``--easing ease-in-out`` eases the animated SVG's clock with SMIL keySplines
(the frames stay at uniform morph times) and evaluates frame sequences and
GIFs at eased morph times (:mod:`io_svg.easing`). ``--loop``: ``once`` plays
once and stays on the target, ``repeat`` loops, ``pingpong`` goes back and
forth (an SVG or GIF lasts 2 x duration; a frame sequence gets the return
trip as extra files, without repeating the two end frames).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, replace

import click
import numpy as np

from io_svg.easing import EASINGS
from morphcore.errors import InputError

from .common import FiniteFloatRange, UsageProblem, check_frame_pattern, given_options, require_raster_usage

__all__ = [
    "DEFAULT_FRAMES",
    "DEFAULT_DURATION",
    "Animation",
    "animation_options",
    "filmstrip_options",
    "output_kind",
    "resolve_animation",
    "write_output",
    "write_filmstrip",
    "frames_at",
    "Rendering",
    "write_rendering",
    "build_shapes",
    "check_filmstrip_path",
]

DEFAULT_FRAMES = 60
DEFAULT_DURATION = 2.0
LOOPS = ("once", "repeat", "pingpong")


def animation_options(f):
    """The animation options of ``morph`` (and any command that writes animations)."""
    options = [
        click.option("--fps", type=FiniteFloatRange(0, 1000, min_open=True), default=None,
                     help="Frames per second; replaces --frames or --duration "
                          "(frames = duration x fps + 1)."),
        click.option("--easing", type=click.Choice(EASINGS), default="linear", show_default=True,
                     help="Timing: constant speed, or slow at both ends."),
        click.option("--loop", type=click.Choice(LOOPS), default="repeat", show_default=True,
                     help="Play once, repeat, or go back and forth."),
        click.option("--precision", type=click.IntRange(2, 15), default=None,
                     help="Significant digits of the drawing's size in every coordinate [default: the "
                          "fewest decimals that keep every point within the sampling tolerance]."),
        click.option("--width", "raster_width", type=click.IntRange(16, 8192), default=None,
                     metavar="PX", help="Width in pixels of GIF/PNG output [default: 480]."),
    ]
    for option in reversed(options):
        f = option(f)
    return filmstrip_options(f)


def filmstrip_options(f):
    """``--filmstrip FILE`` and ``--filmstrip-frames K`` (morph, compare, blend)."""
    from io_svg.filmstrip import DEFAULT_COLUMNS

    f = click.option("--filmstrip-frames", type=click.IntRange(2, 100), default=DEFAULT_COLUMNS,
                     show_default=True, metavar="K",
                     help="Frames in the filmstrip, source and target included.")(f)
    f = click.option("--filmstrip", metavar="FILE", default=None,
                     help="Also draw the frames side by side, coloured by correspondence "
                          "(.svg, or .png with the raster extra).")(f)
    return f


@dataclass(frozen=True)
class Animation:
    """The animation options as resolved; ``times`` are the frames' morph times."""

    kind: str
    frames: int
    duration: float
    fps: float
    easing: str
    loop: str
    precision: int | None  # None: decimals from the sampling tolerance (io_svg.write.decimals_for)
    width: int
    times: np.ndarray

    def as_report(self) -> dict:
        return {
            "kind": self.kind,
            "frames": self.frames,
            "duration_s": self.duration,
            "fps": self.fps,
            "easing": self.easing,
            "loop": self.loop,
            "precision": self.precision,
            "raster_width": self.width if self.kind in ("gif", "png") else None,
        }


def output_kind(output: str) -> str:
    """``"svg"`` (animated), ``"frames"`` (static SVG per frame), ``"png"`` (PNG per frame) or ``"gif"``."""
    lower = output.lower()
    if "%" in output:
        if lower.endswith(".svg"):
            return "frames"
        if lower.endswith(".png"):
            return "png"
        raise UsageProblem("a frame pattern should end in .svg or .png, such as 'frames/f_%04d.svg'",
                           source=output)
    if output == "-" or lower.endswith(".svg"):
        return "svg"
    if lower.endswith(".gif"):
        return "gif"
    raise UsageProblem("the output should be an .svg or .gif file, a frame pattern such as "
                       "'frames/f_%04d.svg' or 'frames/f_%04d.png', or -", source=output)


def resolve_animation(ctx: click.Context, output: str, frames: int, duration: float, options: dict,
                      *, max_frames: int) -> Animation:
    """Frames, duration and fps from the options (see the module docstring), and the times.

    ``ctx`` tells which of ``--frames``/``--duration`` were given on the command
    line; ``options`` holds the values of :func:`animation_options` (fps,
    easing, loop, precision, raster_width; filmstrip keys are ignored).
    """
    given = given_options(ctx)
    fps, easing, loop = options.get("fps"), options.get("easing", "linear"), options.get("loop", "repeat")
    precision, raster_width = options.get("precision"), options.get("raster_width")
    frames_given, duration_given = "frames" in given, "duration" in given
    from io_svg.easing import sequence_times
    from io_svg.raster import DEFAULT_WIDTH
    from io_svg.write import DEFAULT_PRECISION

    kind = output_kind(output)
    if kind in ("gif", "png"):
        require_raster_usage(output)  # fail before any work
    if kind in ("frames", "png"):
        check_frame_pattern(output)
    if frames > max_frames:  # before anything the size of --frames is allocated
        raise UsageProblem(f"{frames} frames is above the limit of {max_frames}", source="--frames")
    if fps is not None:
        if frames_given and duration_given:
            raise click.UsageError("give at most two of --frames, --duration and --fps "
                                   "(the third follows: frames = duration x fps + 1)")
        if frames_given:
            duration = (frames - 1) / fps
        else:
            count = duration * fps  # finite numbers, but 1e308 x 1000 overflows to inf
            if not count + 1 <= max_frames:
                shown = f"{int(round(count)) + 1}" if count < 1e18 else f"{count:.3g}" if count < math.inf \
                    else "more than 1e+308"
                raise UsageProblem(f"--duration {duration:g} at --fps {fps:g} is {shown} frames, "
                                   f"above the limit of {max_frames}", source="--fps")
            frames = max(2, int(round(count)) + 1)
    else:
        fps = (frames - 1) / duration
    if kind == "svg":
        times = np.linspace(0.0, 1.0, frames)  # the SVG eases its clock instead
    else:
        times = sequence_times(frames, easing)
    return Animation(kind, int(frames), float(duration), float(fps), easing, loop,
                     DEFAULT_PRECISION if precision is None else int(precision),
                     DEFAULT_WIDTH if raster_width is None else int(raster_width), times)


def _pingpong_shapes(shapes):
    """Shapes whose frames go forward then back (end frames not repeated)."""
    out = []
    for s in shapes:
        subpaths = [np.concatenate([F, F[-2::-1]]) for F in s.subpaths]
        fills = None if not s.fill_values else list(s.fill_values) + list(s.fill_values[-2::-1])
        values = {k: list(v) + list(v[-2::-1]) for k, v in (s.values or {}).items()} or None
        out.append(replace(s, subpaths=subpaths, fill_values=fills, values=values))
    return out


def _mirror_splines(splines: str) -> str:
    """keySplines of the return trip: each spline reflected, in reverse order."""
    out = []
    for spline in reversed(splines.split(";")):
        x1, y1, x2, y2 = spline.split()
        out.append(" ".join(_flip(v) for v in (x2, y2, x1, y1)))
    return ";".join(out)


def _flip(v: str) -> str:
    s = f"{1.0 - float(v):.6f}".rstrip("0").rstrip(".")
    return s if s not in ("", "-0") else "0"


def animated_document(shapes, anim: Animation) -> str:
    """The animated SVG text for ``shapes`` with the options of ``anim``."""
    from io_svg.easing import smil_timing
    from io_svg.write import animated_svg

    key_times, splines = smil_timing(anim.times, anim.easing)
    duration = anim.duration
    if anim.loop == "pingpong":
        shapes = _pingpong_shapes(shapes)
        key_times = np.concatenate([key_times / 2, 0.5 + (1.0 - key_times[-2::-1]) / 2])
        if splines:
            splines = splines + ";" + _mirror_splines(splines)
        duration = 2 * duration
    repeat = "1" if anim.loop == "once" else "indefinite"
    return animated_svg(shapes, key_times, duration=duration, repeat=repeat,
                        precision=anim.precision, key_splines=splines)


def frame_names(pattern: str, count: int) -> list[str]:
    """The file names a printf frame pattern gives ``count`` frames, checked distinct."""
    check_frame_pattern(pattern)
    try:
        names = [pattern % i for i in range(count)]
    except (TypeError, ValueError):
        raise UsageProblem("a frame pattern needs exactly one integer field such as %04d",
                           source=pattern) from None
    if len(set(names)) != len(names):
        raise UsageProblem("the frame pattern gives every frame the same name; use %04d", source=pattern)
    return names


def write_output(output: str, shapes, anim: Animation, *, progress=None) -> None:
    """Write ``shapes`` (frames at ``anim.times``) as the kind of output ``-o`` names."""
    from io_svg.atomic import AtomicGroup, atomic_write
    from io_svg.write import static_svg, view_box

    if anim.kind == "svg":
        atomic_write(output, animated_document(shapes, anim))
        return
    T = len(anim.times)
    order = list(range(T))
    if anim.loop == "pingpong" and anim.kind != "gif":
        order += list(range(T - 2, 0, -1))
    box = view_box(shapes)
    if anim.kind == "gif":
        from io_svg.atomic import atomic_open
        from io_svg.raster import write_gif

        # Streamed: one frame's SVG, raster and palette at a time (io_svg.raster.write_gif).
        svgs = (static_svg(shapes, f, box=box, precision=anim.precision) for f in order)
        bar = progress.stage("raster", len(order)) if progress is not None else None
        try:
            with atomic_open(output) as fh:
                write_gif(fh, svgs, count=len(order), frame_ms=1000.0 * anim.duration / (T - 1),
                          loop=anim.loop, width=anim.width, source=output,
                          progress=(lambda i: bar.advance()) if bar else None)
        finally:
            if bar:
                bar.close()
        return
    names = frame_names(output, len(order))
    if anim.kind == "png":  # every frame rendered: count the pixels before the first
        from io_svg.raster import check_raster_job

        check_raster_job(static_svg(shapes, 0, box=box, precision=anim.precision), anim.width, len(order),
                         "a PNG sequence", output)
    bar = progress.stage("write", len(order)) if progress is not None else None
    try:
        with AtomicGroup() as group:
            for name, f in zip(names, order):
                svg = static_svg(shapes, f, box=box, precision=anim.precision)
                if anim.kind == "png":
                    from io_svg.raster import png_bytes

                    group.write(name, png_bytes(svg, width=anim.width, source=output))
                else:
                    group.write(name, svg)
                if bar:
                    bar.advance()
    finally:
        if bar:
            bar.close()


def frames_at(times, want, frames: list, recompute) -> list:
    """``frames`` (one (T, ...) array per subpath, at ``times``) at the times ``want``.

    Picks the morph's own frames when ``times`` holds every wanted time (e.g.
    61 frames and a 7-column filmstrip), else returns ``recompute(want)``.
    """
    times = np.asarray(times)
    idx = np.searchsorted(times, want)
    if np.all(idx < len(times)) and np.all(np.abs(times[np.minimum(idx, len(times) - 1)] - want) <= 1e-12):
        return [F[idx] for F in frames]
    return recompute(want)


def write_filmstrip(path: str, rows, s, times, *, precision=None, width=None, flags=None) -> None:
    """Write a filmstrip (:func:`io_svg.filmstrip.filmstrip_svg`) as .svg or .png.

    ``rows``, ``s``, ``times``, ``flags`` as for ``filmstrip_svg`` (every frame
    given is drawn). A PNG is ``width`` pixels wide (default: twice the
    filmstrip's natural size, for sharp text).
    """
    from io_svg.atomic import atomic_write
    from io_svg.filmstrip import filmstrip_svg
    from io_svg.write import DEFAULT_PRECISION

    lower = path.lower()
    if not (lower.endswith(".svg") or lower.endswith(".png")):
        raise InputError("the filmstrip should be an .svg or .png file", source=path)
    if lower.endswith(".png"):
        from io_svg.raster import require_raster

        require_raster(source=path)
    svg = filmstrip_svg(rows, s, times, columns=None, flags=flags,
                        precision=DEFAULT_PRECISION if precision is None else precision)
    if lower.endswith(".png"):
        from io_svg.raster import fitted_width, png_bytes

        import re

        natural = float(re.search(r'width="([0-9.]+)"', svg).group(1))
        width = width or fitted_width(svg, int(round(2 * natural)))  # cairo draws at most 32767 a side
        atomic_write(path, png_bytes(svg, width=width, source=path))
    else:
        atomic_write(path, svg)


@dataclass
class Rendering:
    """A finished morph in the form the one output path writes, whatever the mode.

    Every mode of ``morph`` (plain, flips, baselines, networks, B-splines)
    builds one, and :func:`write_rendering` writes it, so every output option
    applies to every mode.

    Attributes
    ----------
    shapes : list of io_svg.write.ShapeFrames
        The drawing, one frame per morph time of the animation.
    strip : callable
        ``strip(times)``: polygons per subpath, (K, n_i, 2) each, at the
        filmstrip's times.
    strip_s : list of (n_i,) arrays
        The correspondence parameter that colours each subpath's vertices.
    report : callable
        ``report(clock)``: the JSON report, given the clock's readings.
    """

    shapes: list
    strip: Callable[[np.ndarray], list]
    strip_s: list
    report: Callable[[dict], dict]


def write_rendering(output: str, rendering: Rendering, anim: Animation, *, clock: dict, filmstrip=None,
                    filmstrip_frames: int = 7, report=None, progress=None) -> None:
    """The one output path: ``-o``, the filmstrip and the report, landing together or not at all."""
    import json
    import time

    from io_svg.atomic import AtomicGroup, atomic_write

    with AtomicGroup():
        write_output(output, rendering.shapes, anim, progress=progress)
        clock["write"] = time.perf_counter()
        if filmstrip:
            want = np.linspace(0.0, 1.0, filmstrip_frames)
            write_filmstrip(filmstrip, [("", rendering.strip(want))], rendering.strip_s, want,
                            precision=anim.precision)
            clock["filmstrip"] = time.perf_counter()
        if report is not None:
            atomic_write(report, json.dumps(rendering.report(clock), indent=2) + "\n")


def build_shapes(inputs, results, times):
    """One output path per layer, in the source's box, its paint animated when the files differ."""
    from io_svg.styles import paint_frames
    from io_svg.write import ShapeFrames

    out = []
    for layer in inputs.layers:
        style, values = paint_frames(layer.paint0, layer.paint1, times)
        fills = values.pop("fill", None)
        out.append(ShapeFrames([results[k].frames for k in layer.pairs], style, fills,
                               values=values or None, box=inputs.box))
    return out


def check_filmstrip_path(path: str | None) -> None:
    """Fail early (before any work) on a filmstrip name that cannot be written."""
    if path is None:
        return
    lower = path.lower()
    if not (lower.endswith(".svg") or lower.endswith(".png")):
        raise UsageProblem("the filmstrip should be an .svg or .png file", source=path)
    if lower.endswith(".png"):
        require_raster_usage(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise InputError(f"the output folder {folder} does not exist; create it first", source=path)
