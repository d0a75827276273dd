"""``regmorph blend A.svg B.svg [C.svg ...]``: convex combinations of several shapes.

Section 8 of the paper (Figure 13): the ideal curve is the weighted average of
the inputs' lengths and (aligned) angles, closed by the same projection as a
morph, so every blend is regular. All inputs are sampled together into one
correspondence.
"""

from __future__ import annotations

import json
import re

import click
import numpy as np

from morphcore.errors import RegmorphError

from .common import SAMPLES, SAMPLES_HELP, UsageProblem, check_part_limit, quiet_option, read_input
from .methods import strokes_option

__all__ = ["blend", "parse_weights", "parse_grid", "run_blend", "MAX_GRID_SIDE"]

#: Most rows (and most columns) of ``--grid``; the cells x vertices of a grid
#: also count against the frame-vertex limit (morphcore.tolerances.MAX_FRAME_VERTICES).
MAX_GRID_SIDE = 50


def parse_weights(text: str | None, m: int):
    """``"0.2,0.3,0.5"`` -> list of floats (BadParameter when not m numbers)."""
    if text is None:
        return None
    parts = [p for p in re.split(r"[,\s]+", text.strip()) if p]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise click.BadParameter(f"{text!r} is not a comma-separated list of numbers",
                                 param_hint="'--weights'") from None
    if len(values) != m:
        raise click.BadParameter(f"expected {m} weights, one per input, not {len(values)}",
                                 param_hint="'--weights'")
    return values


def parse_grid(text: str | None):
    """``"4x4"`` -> (4, 4) (BadParameter otherwise)."""
    if text is None:
        return None
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m or int(m.group(1)) < 2 or int(m.group(2)) < 2:
        raise click.BadParameter(f"{text!r} should be ROWSxCOLS with at least 2 of each, e.g. 4x4",
                                 param_hint="'--grid'")
    rows, cols = int(m.group(1)), int(m.group(2))  # digits only: no sign, no NaN
    if max(rows, cols) > MAX_GRID_SIDE:
        raise UsageProblem(f"a {rows}x{cols} grid is above the limit of {MAX_GRID_SIDE} rows and "
                           f"{MAX_GRID_SIDE} columns", source="--grid")
    return rows, cols


def run_blend(sources, *, weights=None, grid=None, samples=None, correspondence="arclength",
              align="angle", select=None, subpath=None, strokes="auto"):
    """Read, sample and blend; returns (svg text, report dict, notes)."""
    from io_svg.multisample import sample_shapes
    from io_svg.read import read_shape
    from io_svg.write import ShapeFrames, static_svg
    from io_svg.write_ext import grid_svg
    from morphcore.blending import blend as blend_polys
    from morphcore.blending import check_weights, grid_weights, prepare_blend

    shapes = []
    for src in sources:
        if isinstance(src, tuple):
            name, data = src
            shapes.append(read_shape(data, select=select, subpath=subpath, name=name, strokes=strokes))
        else:
            shapes.append(read_shape(src, select=select, subpath=subpath, strokes=strokes))
    if strokes == "auto" and any(layer.strokes == "outline" for s in shapes for layer in s.layers):
        from io_svg.read import outline_strokes

        shapes = [outline_strokes(s, None) for s in shapes]  # one file has an open stroke: outline them all
    names = [s.source for s in shapes]
    m = len(shapes)
    parts = sum(len(s.subpaths) for s in shapes)
    check_part_limit(parts, names[0], f"blend has {parts} subpaths in its {m} inputs")
    if grid is not None:
        W = grid_weights(*grid)
    elif weights is not None:
        try:
            W = check_weights(weights, m)
        except RegmorphError as exc:  # a usage mistake: no input file could fix it
            raise UsageProblem(exc.message, source="--weights") from None
    else:
        W = np.full((1, m), 1.0 / m)
    groups = sample_shapes(shapes, samples=samples, correspondence=correspondence, align=align)
    from morphcore.tolerances import MAX_FRAME_VERTICES

    from .common import check_vertex_limit

    # Every blend (grid cell) holds a whole shape: count them before blending.
    check_vertex_limit(len(W), sum(len(g.polygons[0]) for g in groups), MAX_FRAME_VERTICES, names[0],
                       " (blends x vertices)")
    notes = [f"{names[0]}: {msg}" for g in groups for msg in g.notes]
    results = []
    for gi, g in enumerate(groups):
        label = names[0] if len(groups) == 1 else f"{names[0]} (subpath {gi})"
        try:
            setup = prepare_blend(g.polygons, names)
            b = blend_polys(None, W, setup=setup)
        except RegmorphError as exc:
            raise exc.with_source(label)
        if not b.certificates.all_regular:
            bad = int(np.flatnonzero(~b.certificates.regular)[0])
            raise RegmorphError(f"blend {bad} failed its regularity certificate "
                                f"({json.dumps(b.certificates.frame(bad))}); this is a bug, please report it",
                                source=label)
        results.append(b)
        notes += [f"{label}: {note}" for note in b.notes]  # blends the fallback ladder closed with ECOS
    st = shapes[0].style
    style = {"fill": st.fill, "fill-rule": st.fill_rule}
    if st.stroke and st.stroke != "none":
        style.update({"stroke": st.stroke, "stroke-width": f"{st.stroke_width:g}"})
    if grid is not None:
        cells = [[b.frames[c] for b in results] for c in range(len(W))]
        svg = grid_svg(cells, grid[0], grid[1], style)
    else:
        svg = static_svg([ShapeFrames([b.frames for b in results], style)], 0)
    report = {
        "inputs": names,
        "weights": W.tolist(),
        "grid": list(grid) if grid else None,
        "correspondence": correspondence,
        "align": align,
        "subpaths": [{
            "vertices": int(b.setup.n),
            "turning_number": int(b.setup.tau),
            "k": [int(k) for k in b.setup.k],
            "iterations": [int(i) for i in b.iterations],
            "certificates": [b.certificates.frame(f) for f in range(len(W))],
            "all_regular": b.certificates.all_regular,
        } for b in results],
    }
    return svg, report, notes


@click.command("blend")
@click.argument("inputs", nargs=-1, required=True, type=click.Path(allow_dash=True))
@click.option("-o", "--output", "output", required=True, metavar="OUT",
              help="Output .svg file, or - for standard output.")
@click.option("--weights", metavar="W1,W2,...", default=None,
              help="One non-negative weight per input, summing to 1 (default: equal weights).")
@click.option("--grid", metavar="RxC", default=None,
              help="With exactly four inputs (top-left, top-right, bottom-left, bottom-right): "
                   "the bilinear grid of blends, R rows by C columns.")
@click.option("--samples", type=SAMPLES, default=None,
              help=SAMPLES_HELP)
@click.option("--correspondence", type=click.Choice(["arclength", "nodes"]), default="arclength",
              show_default=True, help="Equal arc length, or segment by segment.")
@click.option("--align", type=click.Choice(["angle", "position", "none"]), default="angle",
              show_default=True, help="How to choose every input's start point against the first.")
@click.option("--select", metavar="ID", default=None, help="Blend the element with this id in every file.")
@click.option("--subpath", type=click.IntRange(0, None), default=None, metavar="K",
              help="Blend only subpath K (0-based) of each shape.")
@click.option("--report", "report", metavar="FILE", default=None,
              help="Write a JSON report (weights, certificates); - for stdout.")
@strokes_option
@quiet_option
def blend(inputs, output, weights, grid, samples, correspondence, align, select, subpath, strokes, report, quiet):
    """Blend two or more closed shapes; every blended shape is regular.

    \b
    Examples:
      regmorph blend a.svg b.svg c.svg --weights 0.2,0.3,0.5 -o out.svg
      regmorph blend tl.svg tr.svg bl.svg br.svg --grid 4x4 -o grid.svg
    """
    if len(inputs) < 2:
        raise click.UsageError("blend needs at least two input files")
    if sum(1 for p in inputs if p == "-") > 1:
        raise click.UsageError("only one input can be - (standard input)")
    if weights is not None and grid is not None:
        raise click.UsageError("give either --weights or --grid, not both")
    if output == "-" and report == "-":
        raise click.UsageError("the output and the report cannot both go to standard output")
    size = parse_grid(grid)
    if size is not None and len(inputs) != 4:
        raise click.UsageError(f"--grid needs exactly four inputs (the corners), not {len(inputs)}")
    w = parse_weights(weights, len(inputs))
    if output != "-" and not output.lower().endswith(".svg"):
        raise UsageProblem("the output should be an .svg file or -", source=output)
    from .collisions import check_collisions

    check_collisions(inputs, [("-o", output), ("--report", report)])
    sources = [read_input(p) for p in inputs]
    svg, data, notes = run_blend(sources, weights=w, grid=size, samples=samples, strokes=strokes,
                                 correspondence=correspondence, align=align, select=select, subpath=subpath)
    if not quiet:
        for note in notes:
            click.echo(f"Note: {note}", err=True)
    from io_svg.atomic import AtomicGroup, atomic_write

    with AtomicGroup():
        atomic_write(output, svg)
        if report is not None:
            atomic_write(report, json.dumps(data, indent=2) + "\n")
