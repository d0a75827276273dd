"""``regmorph morph SOURCE TARGET -o OUT``: the regular homotopy as an animated SVG."""

from __future__ import annotations

import json
import sys
import time

import click
import numpy as np

from morphcore.errors import InputError, RegmorphError

from .common import read_input

__all__ = ["morph"]

#: Most frames a morph may have (memory and file size stay sensible).
MAX_FRAMES = 100_000


def _frames_pattern(out: str) -> bool:
    return "%" in out


@click.command("morph")
@click.argument("source", type=click.Path(dir_okay=False, allow_dash=True))
@click.argument("target", type=click.Path(dir_okay=False, allow_dash=True))
@click.option("-o", "--output", "output", required=True, metavar="OUT",
              help="Output: an .svg file (animated), a frame pattern like "
                   "'frames/frame_%04d.svg', or - for standard output.")
@click.option("--frames", type=click.IntRange(2, MAX_FRAMES), default=60, show_default=True,
              help="Number of frames, source and target included.")
@click.option("--samples", type=click.IntRange(3, None), default=None,
              help="Uniform samples per curve (corners of both curves are always added).")
@click.option("--duration", type=click.FloatRange(0, None, min_open=True), default=2.0,
              show_default=True, help="Animation length in seconds.")
@click.option("--solver", type=click.Choice(["newton", "ecos"]), default="newton",
              show_default=True, help="Closing solver: the dedicated Newton method or cvxpy + ECOS.")
@click.option("--correspondence", type=click.Choice(["arclength", "nodes", "anchors"]),
              default="arclength", show_default=True,
              help="Which points correspond: equal arc length, segment by segment, or "
                   "arc length between data-anchor points.")
@click.option("--align", type=click.Choice(["angle", "position", "none"]), default="angle",
              show_default=True, help="How to choose the target's start point.")
@click.option("--select", metavar="ID", default=None, help="Morph the element with this id.")
@click.option("--subpath", type=click.IntRange(0, None), default=None, metavar="K",
              help="Morph only subpath K (0-based) of each shape.")
@click.option("--unpaired", type=click.Choice(["refuse", "shrink"]), default="refuse",
              show_default=True,
              help="Subpaths without a partner: refuse, or shrink to / grow from a point.")
@click.option("--report", "report", metavar="FILE", default=None,
              help="Write a JSON report (inputs, turning numbers, per-frame certificates, timings); - for stdout.")
@click.option("-q", "--quiet", is_flag=True, help="No notes or progress on stderr.")
def morph(source, target, output, frames, samples, duration, solver, correspondence, align,
          select, subpath, unpaired, report, quiet):
    """Morph the closed shape of SOURCE into that of TARGET; every frame is regular.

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
    from io_svg.inputs import prepare_inputs

    clock = {"start": time.perf_counter()}
    src = read_input(source)
    tgt = read_input(target)
    inputs = prepare_inputs(src, tgt, samples=samples, correspondence=correspondence, align=align,
                            select=select, subpath=subpath, unpaired=unpaired)
    clock["read_sample"] = time.perf_counter()
    if not quiet:
        for note in inputs.notes:
            click.echo(f"Note: {note}", err=True)
    times = np.linspace(0.0, 1.0, frames)
    results = run_pairs(inputs, times, solver=solver)
    clock["morph"] = time.perf_counter()
    shapes = build_shapes(inputs, results, times)
    write_output(output, shapes, times, duration=duration)
    clock["write"] = time.perf_counter()
    if report is not None:
        from io_svg.atomic import atomic_write

        data = build_report(inputs, results, times, solver=solver, clock=clock, output=output)
        atomic_write(report, json.dumps(data, indent=2) + "\n")


def run_pairs(inputs, times, *, solver="newton"):
    """Morph every pair of ``inputs``; returns a list of ``morphcore.Morph``."""
    from morphcore.morph import morph as morph_pair

    results = []
    for pair in inputs.pairs:
        name = inputs.target_name if pair.kind != "shrink" else inputs.source_name
        try:
            m = morph_pair(pair.P0, pair.P1, times, solver=solver)
        except RegmorphError as exc:
            raise exc.with_source(f"{name} ({pair.label})" if len(inputs.pairs) > 1 else name)
        if not m.certificates.all_regular:
            bad = int(np.flatnonzero(~m.certificates.regular)[0])
            raise RegmorphError(
                f"frame at t = {times[bad]:.4g} failed its regularity certificate "
                f"({json.dumps(m.certificates.frame(bad))}); this is a bug, please report it",
                source=name,
            )
        results.append(m)
    return results


def build_shapes(inputs, results, times):
    """One output path holding every pair's frames, in the source's style."""
    from io_svg.write import ShapeFrames

    st = inputs.style
    style = {"fill": st.fill0, "fill-rule": st.fill_rule}
    if st.stroke and st.stroke != "none":
        style["stroke"] = st.stroke
        style["stroke-width"] = f"{st.stroke_width:g}"
    if st.opacity != 1:
        style["opacity"] = f"{st.opacity:g}"
    fills = fill_values(st.fill0, st.fill1, times)
    return [ShapeFrames([m.frames for m in results], style, fills)]


def fill_values(fill0, fill1, times):
    """Per-frame fill colours from ``fill0`` to ``fill1`` (None when not both colours)."""
    c0, c1 = _rgb(fill0), _rgb(fill1)
    if c0 is None or c1 is None or c0 == c1:
        return None
    a, b = np.array(c0, float), np.array(c1, float)
    out = []
    for t in times:
        r, g, bl = np.rint((1 - t) * a + t * b).astype(int)
        out.append(f"#{r:02x}{g:02x}{bl:02x}")
    return out


_NAMED = {"black": (0, 0, 0), "white": (255, 255, 255), "red": (255, 0, 0), "green": (0, 128, 0),
          "blue": (0, 0, 255), "yellow": (255, 255, 0), "gray": (128, 128, 128),
          "grey": (128, 128, 128), "orange": (255, 165, 0), "purple": (128, 0, 128)}


def _rgb(colour):
    if not colour:
        return None
    c = colour.strip().lower()
    if c in _NAMED:
        return _NAMED[c]
    if c.startswith("#") and len(c) in (4, 7):
        h = c[1:]
        if len(h) == 3:
            h = "".join(ch * 2 for ch in h)
        try:
            return tuple(int(h[i:i + 2], 16) for i in (0, 2, 4))
        except ValueError:
            return None
    return None


def write_output(output, shapes, times, *, duration):
    """Write the animation, or one static SVG per frame for a printf pattern."""
    from io_svg.atomic import AtomicGroup, atomic_write
    from io_svg.write import animated_svg, static_svg, view_box

    if _frames_pattern(output):
        try:
            names = [output % f for f in range(len(times))]
        except (TypeError, ValueError):
            raise InputError(
                "a frame pattern needs exactly one integer field such as %04d", source=output
            ) from None
        if len(set(names)) != len(names):
            raise InputError("the frame pattern gives every frame the same name; use %04d",
                             source=output)
        box = view_box(shapes)
        with AtomicGroup() as group:
            for f, name in enumerate(names):
                group.write(name, static_svg(shapes, f, box=box))
        return
    lower = output.lower()
    if output != "-" and not lower.endswith(".svg"):
        raise InputError("the output should be an .svg file, a frame pattern such as "
                         "'frames/f_%04d.svg', or -", source=output)
    atomic_write(output, animated_svg(shapes, times, duration=duration))


def build_report(inputs, results, times, *, solver, clock, output):
    """The JSON report: inputs, sampling, turning numbers, certificates, timings."""
    pairs = []
    for pair, m in zip(inputs.pairs, results):
        cert = m.certificates
        pairs.append({
            "label": pair.label,
            "kind": pair.kind,
            "vertices": int(m.setup.n),
            "start_shift": float(pair.shift),
            "target_reversed": bool(pair.reversed),
            "k": int(m.setup.k),
            "turning_number": int(m.setup.tau),
            "iterations": [int(i) for i in m.iterations],
            "certificates": [dict(t=float(t), **cert.frame(f)) for f, t in enumerate(times)],
            "all_regular": cert.all_regular,
        })
    return {
        "source": inputs.source_name,
        "target": inputs.target_name,
        "output": output,
        "correspondence": inputs.correspondence,
        "align": inputs.align,
        "solver": solver,
        "frames": len(times),
        "pairs": pairs,
        "timings_s": {
            "read_and_sample": clock["read_sample"] - clock["start"],
            "morph": clock["morph"] - clock["read_sample"],
            "write": clock["write"] - clock["morph"],
        },
    }
