"""``regmorph compare SOURCE TARGET``: regmorph against the baselines of SPEC 4.

Every method gets the same corresponding polygons and the same frames; each
frame is judged from its vertices (see :mod:`morphcore.comparison`). The table
goes to stdout, ``-o`` draws the methods as the rows of one filmstrip.
"""

from __future__ import annotations

import json

import click
import numpy as np

from morphcore.comparison import COMPARED as METHODS

from .common import LimitedInt, check_part_limit, check_vertex_limit, quiet_option, read_input, require_stdout
from .methods import allow_flips_option, input_options

__all__ = ["compare", "format_table"]

#: Frames compared by default (source and target included).
DEFAULT_FRAMES = 60
#: Most frames compare accepts (every method keeps all of them in memory).
MAX_FRAMES = 2000

_COLUMNS = ("method", "irregular frames", "tau changes", "min edge ratio", "new self-crossings", "min width",
            "time ms")


def format_table(rows) -> str:
    """The comparison as a fixed-width text table (one line per method)."""
    cells = []
    for r in rows:
        if r.error:
            cells.append((r.method, "failed: " + r.error, "", "", "", "", f"{1e3 * r.seconds:.1f}"))
            continue
        T = len(r.times)
        cells.append((r.method, f"{r.n_irregular} / {T}", str(r.tau_changes), f"{r.min_edge_ratio:.3f}",
                      f"{r.n_new_intersections} / {T}", f"{r.min_width_ratio:.3f}", f"{1e3 * r.seconds:.1f}"))
    widths = [max(len(h), *(len(c[i]) for c in cells if not (i == 1 and c[1].startswith("failed"))))
              for i, h in enumerate(_COLUMNS)]
    lines = ["  ".join(h.ljust(w) if i == 0 else h.rjust(w) for i, (h, w) in enumerate(zip(_COLUMNS, widths)))]
    for c in cells:
        if c[1].startswith("failed"):
            lines.append(f"{c[0].ljust(widths[0])}  {c[1]}")
            continue
        lines.append("  ".join(x.ljust(w) if i == 0 else x.rjust(w) for i, (x, w) in enumerate(zip(c, widths))))
    return "\n".join(lines)


@click.command("compare")
@click.argument("source", type=click.Path(allow_dash=True))
@click.argument("target", type=click.Path(allow_dash=True))
@click.option("-o", "--output", "output", metavar="FILMSTRIP", default=None,
              help="Also draw the methods as rows of one filmstrip (.svg, or .png with the raster extra).")
@click.option("--frames", type=LimitedInt(2, MAX_FRAMES, "frames"), default=DEFAULT_FRAMES, show_default=True,
              help="Frames compared per method, source and target included.")
@click.option("--filmstrip-frames", type=click.IntRange(2, 100), default=7, show_default=True,
              help="Frames drawn per row of the filmstrip.")
@click.option("--methods", default=",".join(METHODS), show_default=True,
              help="Comma-separated methods to compare.")
@input_options
@allow_flips_option
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of the table.")
@quiet_option
def compare(source, target, output, frames, filmstrip_frames, methods, samples, correspondence, align,
            select, subpath, unpaired, strokes, cusps, allow_flips, as_json, quiet):
    """Compare regmorph, its crossing-free mode (regmorph-avoid, as morph
    --crossings avoid), the angle-length method (Sederberg et al. 1993), the
    same with uniform weights, and straight-line interpolation, on the same
    correspondence and frames.

    \b
    Columns:
      irregular frames    frames with a cusp, a vanished or reversed edge, or a
                          turning number other than the inputs'
      tau changes         times the turning number changes between frames
      min edge ratio      smallest edge length / its interpolated length (<= 0:
                          an edge vanished or ran backwards)
      new self-crossings  frames whose edges cross more often than either input's
      min width           smallest narrowest width / its value interpolated between
                          the ends (near 0: a thin part collapsed)
      time ms             computing the frames

    \b
    Examples:
      regmorph compare a.svg b.svg
      regmorph compare a.svg b.svg -o strip.svg --frames 30
    """
    from io_svg.inputs import prepare_inputs
    from morphcore.comparison import combine, compare_methods
    from morphcore.errors import InputError

    names = [m.strip() for m in methods.split(",") if m.strip()]
    bad = [m for m in names if m not in METHODS]
    if bad or not names:
        raise click.BadParameter(
            f"{bad[0] if bad else methods!r} is not a valid method, must be one of {', '.join(METHODS)}",
            param_hint="--methods")
    if source == "-" and target == "-":
        raise click.UsageError("only one of SOURCE and TARGET can be - (standard input)")
    if output is not None:
        from .outputs import check_filmstrip_path

        check_filmstrip_path(output)
        from .collisions import check_collisions

        check_collisions([source, target], [("-o", output)])
    require_stdout()
    src, tgt = read_input(source), read_input(target)
    inputs = prepare_inputs(src, tgt, samples=samples, correspondence=correspondence, align=align,
                            select=select, subpath=subpath, unpaired=unpaired, strokes=strokes, cusps=cusps)
    # Every method keeps all its frames: count them all before any is computed.
    check_part_limit(len(names) * len(inputs.pairs), inputs.source_name,
                     f"compare runs {len(names)} methods on {len(inputs.pairs)} subpath pairs")
    from morphcore.tolerances import MAX_FRAME_VERTICES

    check_vertex_limit(frames * len(names), sum(len(p.P0) for p in inputs.pairs), MAX_FRAME_VERTICES,
                       inputs.source_name, f" ({len(names)} methods x {frames} frames)")
    if not as_json and not quiet:
        for note in inputs.notes:
            click.echo(f"Note: {note}", err=True)
    times = np.linspace(0.0, 1.0, frames)
    per_pair = []
    for pair in inputs.pairs:
        try:
            per_pair.append(compare_methods(pair.P0, pair.P1, times, names, allow_flips=allow_flips,
                                            timed=timed))
        except InputError as exc:
            raise exc.with_source(inputs.target_name)
    rows = combine(per_pair)
    if output is not None:
        _filmstrip(output, names, per_pair, rows, inputs, times, filmstrip_frames)
    if as_json:
        click.echo(json.dumps({"source": inputs.source_name, "target": inputs.target_name,
                               "frames": frames, "vertices": [len(p.P0) for p in inputs.pairs],
                               "methods": [r.to_dict() for r in rows]}, indent=2))
    else:
        click.echo(format_table(rows))
        if output is not None and not quiet:
            click.echo(f"Wrote {output}", err=True)


def _filmstrip(path, names, per_pair, rows, inputs, times, columns):
    from io_svg.filmstrip import pick_frames

    from .outputs import write_filmstrip

    picks = pick_frames(len(times), columns)
    strip, flags = [], []
    for k, name in enumerate(names):
        stats = [pp[k] for pp in per_pair]
        if any(s.frames is None for s in stats):
            continue  # a method that failed has no frames to draw
        strip.append((name, [s.frames[picks] for s in stats]))
        flags.append(rows[k].irregular[picks])
    if not strip:
        return
    write_filmstrip(path, strip, [p.s for p in inputs.pairs], times[picks], flags=flags)


def timed(work):
    """``(work(), seconds)``: the clock of the "time ms" column (morphcore keeps none)."""
    import time

    start = time.perf_counter()
    value = work()
    return value, time.perf_counter() - start
