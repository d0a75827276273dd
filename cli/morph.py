"""``regmorph morph SOURCE TARGET -o OUT``: the regular homotopy as an animated SVG."""

from __future__ import annotations

import time

import click

from morphcore.crossing_free import CROSSING_MODES
from morphcore.errors import RegmorphError

from .common import (SAMPLES, SAMPLES_HELP, FiniteFloatRange, LimitedInt, UsageProblem, check_certified, check_vertex_limit,
                     given_options, quiet_option, read_input)
from .methods import allow_flips_option, cusps_option, extra_notes, method_option, strokes_option
from .outputs import animation_options, build_shapes, check_filmstrip_path, resolve_animation
from .report import build_report

__all__ = ["morph"]

#: Most frames a morph may have (memory and file size stay sensible).
MAX_FRAMES = 100_000


@click.command("morph")
@click.argument("source", type=click.Path(allow_dash=True))
@click.argument("target", type=click.Path(allow_dash=True))
@click.option("-o", "--output", "output", required=True, metavar="OUT",
              help="Output: an .svg file (animated), a frame pattern like "
                   "'frames/frame_%04d.svg', or - for standard output.")
@click.option("--frames", type=LimitedInt(2, MAX_FRAMES, "frames"), default=60, show_default=True,
              help=f"Number of frames, source and target included (at most {MAX_FRAMES}).")
@click.option("--samples", type=SAMPLES, default=None,
              help=SAMPLES_HELP)
@click.option("--duration", type=FiniteFloatRange(0, None, min_open=True), default=2.0,
              show_default=True, help="Animation length in seconds.")
@click.option("--solver", type=click.Choice(["newton", "ecos"]), default="newton",
              show_default=True, help="Closing solver: the dedicated Newton method or cvxpy + ECOS.")
@click.option("--correspondence", type=click.Choice(["arclength", "nodes", "anchors"]),
              default="arclength", show_default=True,
              help="Which points correspond: equal arc length, segment by segment, or "
                   "arc length between data-anchor points.")
@click.option("--align", type=click.Choice(["angle", "position", "none"]), default="angle",
              show_default=True, help="How to choose the target's start point.")
@click.option("--select", metavar="SEL", default=None,
              help="What to morph in both files: an element or group id (#id or id), or N for the "
                   "N-th visible shape (1-based). Default: every visible shape.")
@click.option("--source-select", metavar="SEL", default=None, help="Like --select, for the source only.")
@click.option("--target-select", metavar="SEL", default=None, help="Like --select, for the target only.")
@click.option("--fit", type=click.Choice(["viewbox", "bbox", "none"]), default="viewbox", show_default=True,
              help="Place the target in the source's box: its viewBox onto the source's (xMidYMid meet), "
                   "its drawing's bounding box onto the source drawing's, or document units as they are.")
@click.option("--subpath", type=click.IntRange(0, None), default=None, metavar="K",
              help="Morph only subpath K (0-based) of each shape.")
@click.option("--unpaired", type=click.Choice(["refuse", "shrink"]), default="shrink",
              show_default=True,
              help="Parts without a partner: shrink away / grow inside the part they belong to, "
                   "or refuse (stop with a message saying how the two shapes differ).")
@strokes_option
@cusps_option
@click.option("--report", "report", metavar="FILE", default=None,
              help="Write a JSON report (inputs, turning numbers, per-frame certificates, timings); - for stdout.")
@quiet_option
@click.option("--diagonal", "diagonal", multiple=True, metavar="A:B",
              help="Join anchors A and B by a diagonal (repeatable); the faces morph as a network (8.1).")
@click.option("--show-diagonals", is_flag=True, help="Draw the diagonals in the output.")
@click.option("--bspline", type=click.IntRange(2, 3), default=None, metavar="D",
              help="Read the nodes as control polygons of closed uniform B-splines of degree D (2 or 3).")
@click.option("--crossings", type=click.Choice(CROSSING_MODES), default="avoid", show_default=True,
              help="avoid: when frames would cross themselves (and the ends do not), look for a start "
                   "shift or automatic diagonals that keep every frame from crossing (docs/crossings.md); "
                   "allow: the paper's morph as it is.")
@click.option("--clean", is_flag=True,
              help="With a frame pattern: remove the pattern's frames numbered past the last one "
                   "(left by an earlier, longer run).")
@method_option
@allow_flips_option
@animation_options
def morph(source, target, output, frames, samples, duration, solver, correspondence, align,
          select, source_select, target_select, fit, subpath, unpaired, strokes, cusps, report, quiet, diagonal,
          show_diagonals, bspline, crossings, method, allow_flips, clean, **animation):
    """Morph the drawing of SOURCE into that of TARGET; every frame is regular.

    Every visible shape is read, grouped by paint into layers; each layer
    morphs into its partner in TARGET, drawn in SOURCE's viewBox and size.

    \b
    Examples:
      regmorph morph a.svg b.svg -o out.svg
      regmorph morph a.svg b.svg --frames 30 -o 'frames/f_%04d.svg'
      cat a.svg | regmorph morph - b.svg -o - > out.svg
    """
    if source == "-" and target == "-":
        raise click.UsageError("only one of SOURCE and TARGET can be - (standard input)")
    if output == "-" and report == "-":
        raise click.UsageError("the output and the report cannot both go to standard output")
    # Animation options (cli/outputs.py): --fps may replace --frames or --duration.
    anim = resolve_animation(click.get_current_context(), output, frames, duration, animation,
                             max_frames=MAX_FRAMES)
    frames, duration = anim.frames, anim.duration
    check_filmstrip_path(animation["filmstrip"])
    # Options a network or B-spline morph cannot honour: usage errors before any file is read.
    from .network_opts import refuse_options, section_8_mode

    options = dict(method=method, allow_flips=allow_flips, correspondence=correspondence, samples=samples,
                   unpaired=unpaired, crossings=crossings, diagonal=diagonal, show_diagonals=show_diagonals)
    given = given_options(click.get_current_context())
    mode = section_8_mode(diagonal, show_diagonals, bspline)
    if mode is not None:
        refuse_options(mode, options, given)
    frame_files = _frame_files(output, anim)
    from .collisions import check_collisions

    check_collisions([source, target], [("-o", None if frame_files else output), ("--report", report),
                                        ("--filmstrip", animation["filmstrip"])], frame_files)
    clock = {"start": time.perf_counter()}
    src = read_input(source)  # small files are checked for XML safety here, before the heavy imports
    tgt = read_input(target)
    from io_svg.inputs import prepare_inputs
    from io_svg.sample import MAX_SAMPLES

    if samples is not None and samples > MAX_SAMPLES:  # pragma: no cover - the option's type refuses it
        raise UsageProblem(f"{samples} samples is above the limit of {MAX_SAMPLES}", source="--samples")
    from io_svg.inputs import read_input_shape

    from .network_opts import extended_morph  # --diagonal, data-diagonals, --bspline (section 8)
    from .outputs import Rendering, frames_at, write_rendering
    from .progress import Progress

    bar = Progress(enabled=not quiet)
    write = dict(clock=clock, filmstrip=animation["filmstrip"], filmstrip_frames=animation["filmstrip_frames"],
                 report=report, progress=bar)
    # Read the source once: extended_morph looks at it for data-diagonals, and
    # the ordinary morph below samples the same Shape.
    sel0 = source_select if source_select is not None else select
    sel1 = target_select if target_select is not None else select
    shape0 = read_input_shape(src, select=sel0, subpath=subpath, strokes=strokes)
    extended = extended_morph(shape0, tgt, anim.times, output=output, samples=samples, solver=solver,
                              correspondence=correspondence, align=align, select=sel1, subpath=subpath,
                              quiet=quiet, diagonals=diagonal, show_diagonals=show_diagonals, bspline=bspline,
                              fit=fit, strokes=strokes, options=options, given=given)
    if extended is not None:
        rendering, notes = extended
        clock["read_sample"] = clock["morph"] = time.perf_counter()
        if not quiet:
            for note in notes:
                click.echo(f"Note: {note}", err=True)
        write_rendering(output, rendering, anim, **write)
        return _after_frames(output, len(frame_files), clean, quiet)
    inputs = prepare_inputs(shape0, tgt, samples=samples, correspondence=correspondence, align=align,
                            target_select=sel1, subpath=subpath, unpaired=unpaired, fit=fit,
                            strokes=strokes, cusps=cusps)
    clock["read_sample"] = time.perf_counter()
    if not quiet:
        for note in inputs.notes:
            click.echo(f"Note: {note}", err=True)
    times = anim.times
    from .stream import stream_morph, streamable

    check_job_limit(inputs, frames)
    if animation["filmstrip"]:  # its frames are held in memory too: count them before morphing
        from morphcore.tolerances import MAX_FRAME_VERTICES

        _check_vertices(inputs, animation["filmstrip_frames"], MAX_FRAME_VERTICES, " for the filmstrip")
    if len(inputs.layers) <= 1 and streamable(inputs, anim, solver=solver, method=method, allow_flips=allow_flips,
                  filmstrip=animation["filmstrip"]):
        # A big job: frames computed and written block by block (cli/stream.py).
        if crossings == "avoid" and not quiet:
            click.echo(f"Note: a streamed job ({frames} frames of {sum(len(p.P0) for p in inputs.pairs)} "
                       f"vertices, written block by block) is not searched or checked for self-crossings: "
                       f"its frames are never all in memory (fewer --frames or --samples keep them)", err=True)

        stream_morph(inputs, anim, output, shapes_for=lambda rs: build_shapes(inputs, rs, times),
                     clock=clock, report=report, progress=bar,
                     report_args=dict(solver=solver, options=anim.as_report(), sources=(src, tgt),
                                      samples_used=samples))
        return _after_frames(output, len(frame_files), clean, quiet)
    check_frame_limit(inputs, frames)
    results = run_pairs(inputs, times, solver=solver, progress=bar, method=method, allow_flips=allow_flips,
                        crossings=crossings)
    from .parts import parts_warnings, settle_parts

    parts = settle_parts(inputs, results, repair=method == "regmorph")  # nesting kept, crossings counted
    clock["morph"] = time.perf_counter()
    if not quiet:  # named like the warnings: the target file (and the pair, for compound shapes)
        compound = len(results) > 1 and len(results) == len(inputs.pairs)
        for k, m in enumerate(results):
            where = f"{inputs.target_name}: {inputs.pairs[k].label}" if compound else inputs.target_name
            for note in [*m.notes, *extra_notes(m)]:  # extra: flips, a baseline's bad frames
                click.echo(f"Note: {where}: {note}", err=True)
    # warnings, even with -q; with --crossings avoid, why the frames that still cross do
    for line in parts_warnings(parts, times, inputs.target_name, reasons=crossing_reasons(inputs, results)):
        click.echo(f"Warning: {line}", err=True)
    for line in thin_warnings(inputs, results):
        click.echo(f"Warning: {inputs.target_name}: {line}", err=True)

    def recompute(ts):  # the filmstrip's frames when the animation does not hold them
        again = run_pairs(inputs, ts, solver=solver, method=method, allow_flips=allow_flips, plans=results)
        return [m.frames for m in _settled(inputs, again, method)]

    rendering = Rendering(
        shapes=build_shapes(inputs, results, times),
        strip=lambda want: frames_at(times, want, [m.frames for m in results], recompute),
        strip_s=[p.s for p in inputs.pairs],
        report=lambda clock: build_report(inputs, results, times, solver=solver, clock=clock, output=output,
                                          options=anim.as_report(), sources=(src, tgt),
                                          samples_used=samples,
                                          parts=parts),
    )
    write_rendering(output, rendering, anim, **write)  # every file of the run lands together, or none does
    _after_frames(output, len(frame_files), clean, quiet)


def _frame_files(output: str, anim) -> list[str]:
    """The files a frame pattern ``-o`` will write (ping-pong adds the way back), else []."""
    if anim.kind not in ("frames", "png"):
        return []
    from .outputs import frame_names

    T = len(anim.times)
    return frame_names(output, T + (T - 2 if anim.loop == "pingpong" else 0))


def _after_frames(output: str, count: int, clean: bool, quiet: bool) -> None:
    """Frames of ``output``'s pattern past the ``count`` just written: removed (--clean) or noted."""
    if "%" not in output or not count:
        return
    from .collisions import stale_frames

    stale = stale_frames(output, count)
    if not stale:
        return
    if clean:
        import contextlib
        import os

        for name in stale:
            with contextlib.suppress(OSError):
                os.unlink(name)
        if not quiet:
            click.echo(f"Note: removed {len(stale)} frames of an earlier run ({stale[0]} to {stale[-1]})",
                       err=True)
    elif not quiet:
        click.echo(f"Note: {len(stale)} frames of an earlier run ({stale[0]} to {stale[-1]}) are still in "
                   f"the folder; --clean removes them", err=True)


def _settled(inputs, results, method):
    """``results`` with the nesting of their frames kept (the filmstrip's frames too)."""
    from .parts import settle_parts

    settle_parts(inputs, results, repair=method == "regmorph", crossings=False)
    return results


#: Most frames x vertices of one job, streamed or not. A streamed job computes
#: every frame twice (bounds first, then the writing) at about 200 000 frame
#: vertices a second on the project's shared 2-core machine under load
#: (bench/limits.py: 10 000 000 took 52 s), so the largest job allowed stays
#: within 30 s; its animation is about 90 MB.
MAX_JOB_VERTICES = 5_000_000


def check_job_limit(inputs, frames):
    """Refuse jobs whose output would be absurdly large (LimitError, with the limit)."""
    _check_vertices(inputs, frames, MAX_JOB_VERTICES, " for one job")


def check_frame_limit(inputs, frames):
    """Refuse jobs whose frames would not fit in memory (LimitError, with the limit)."""
    from morphcore.tolerances import MAX_FRAME_VERTICES

    _check_vertices(inputs, frames, MAX_FRAME_VERTICES, "")


def _check_vertices(inputs, frames, limit, what):
    vertices = sum(len(pair.P0) for pair in inputs.pairs)
    check_vertex_limit(frames, vertices, limit, inputs.source_name, what)


def run_pairs(inputs, times, *, solver="newton", progress=None, method="regmorph", allow_flips=False,
              crossings="allow", plans=None):
    """Morph every pair of ``inputs``; returns a list of ``morphcore.Morph``.

    With a ``regmorph_cli.progress.Progress`` the work is split into chunks (the same
    split with or without a visible bar) and the bar advances per chunk.
    ``crossings="avoid"`` runs the crossing-free mode on each pair
    (:func:`morphcore.crossing_free.avoid_crossings`; regmorph only, not a baseline);
    ``plans``, earlier results of this run, makes every pair the homotopy
    chosen then, evaluated at ``times`` (a filmstrip).
    """
    from .methods import morph_with

    from .progress import morph_chunks, run_chunked

    if progress is not None:
        progress.stage("morph", sum(len(morph_chunks(len(p.P0), times, solver)) for p in inputs.pairs))
    results = []
    for k, pair in enumerate(inputs.pairs):
        name = inputs.target_name if pair.kind != "shrink" else inputs.source_name
        plan = plans[k].crossings if plans is not None else None
        if plan is not None and (plan.shift or plan.diagonals):
            from morphcore.crossing_free import morph_as_planned

            results.append(morph_as_planned(pair.P0, pair.P1, times, plan, solver=solver, allow_flips=allow_flips))
            continue
        try:
            m = run_chunked(lambda ts, P0=pair.P0, P1=pair.P1: morph_with(
                                method, P0, P1, ts, solver=solver, allow_flips=allow_flips), times,
                            n=len(pair.P0), solver=solver, progress=progress)
        except RegmorphError as exc:
            raise exc.with_source(f"{name} ({pair.label})" if len(inputs.pairs) > 1 else name)
        if method == "regmorph":  # baselines may fail: they show it
            check_certified(m.certificates, times, name)
        if crossings == "avoid" and method == "regmorph":
            from morphcore.crossing_free import avoid_crossings

            try:
                # Start shifts only for the arc-length correspondence: anchors and nodes are the user's.
                m, _ = avoid_crossings(pair.P0, pair.P1, times, first=m, solver=solver, allow_flips=allow_flips,
                                       shifts=inputs.correspondence == "arclength")
            except RegmorphError as exc:
                raise exc.with_source(name)
        elif crossings == "avoid":  # a baseline: its frames are what it is compared by
            from morphcore.crossing_free import not_searched

            m = not_searched(m, f"--method {method} is a baseline: the crossing-free mode (--crossings avoid) "
                                f"searches regmorph's own morph only")
        results.append(m)
    return results


def crossing_reasons(inputs, results) -> list[str]:
    """Why frames still cross themselves, per pair the crossing-free mode could not fix."""
    return _crossing_lines(inputs, results, lambda rep: bool(rep.frames))


def thin_warnings(inputs, results) -> list[str]:
    """Pairs that do not cross but whose thin part still closes up (crossing-free mode)."""
    from morphcore.crossing_free import WAIST_RATIO

    return _crossing_lines(inputs, results, lambda rep: not rep.frames and rep.width < WAIST_RATIO)


def _crossing_lines(inputs, results, keep) -> list[str]:
    """The crossing-free mode's ``reason`` for every pair whose report ``keep`` selects,
    named by the pair's label when there are several."""
    where = len(inputs.pairs) > 1
    return [f"{pair.label}: {m.crossings.reason}" if where else m.crossings.reason
            for pair, m in zip(inputs.pairs, results) if m.crossings is not None and keep(m.crossings)]

