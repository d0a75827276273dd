"""``regmorph turning FILE...``: turning number, orientation and regularity of each shape.

The turning number is computed exactly from the path (io_svg.curve_turning:
tangent sweeps of the segments plus corner turns), so it does not depend on
``--samples``; the sampled polygon is reported beside it (its vertex count) and
has the same turning number by construction (io_svg.sample). It is counted in
the document's own coordinates (x right, y down, as every other regmorph
message counts it): +1 for a simple curve drawn clockwise on screen, -1
counter-clockwise, 0 for a figure-eight.

Over many files every file is reported; a file that cannot be read gets one
``Error: FILE: ...`` line on stderr, the scan carries on, and the exit status
is 1 if any file failed.
"""

from __future__ import annotations

import json

import click

from .common import SAMPLES, quiet_option, read_input, require_stdout
from .methods import strokes_option

__all__ = ["turning", "describe_subpath", "orientation"]


def orientation(tau: int | None) -> str:
    """How a curve of turning number ``tau`` (document coordinates, y down) runs on screen."""
    if tau is None:
        return "undefined"
    if tau == 0:
        return "no orientation (it turns as much one way as the other)"
    return "clockwise" if tau > 0 else "counter-clockwise"


def describe_subpath(path, samples: int | None = None) -> dict:
    """Exact turning number, orientation and regularity of one closed svgpathtools path,
    and the vertex count of its sampled polygon (``samples``: as ``morph --samples``)."""
    from io_svg.multisample import sample_curve
    from io_svg.sample import Curve
    from morphcore.errors import NotRegularError

    curve = Curve(path)
    try:
        tau = curve.turning.turning_number
    except NotRegularError as exc:
        return {"turning_number": None, "orientation": orientation(None), "regular": False,
                "problem": exc.message, "vertices": None}
    P = sample_curve(curve, samples=samples)
    return {"turning_number": tau, "orientation": orientation(tau), "regular": True,
            "problem": None, "vertices": int(len(P))}


def _describe_file(f: str, select, samples, strokes: str = "auto") -> dict:
    from io_svg.inputs import read_input_shape
    from morphcore.errors import RegmorphError

    shape = read_input_shape(read_input(f), select=select, strokes=strokes)
    subs = []
    for k, path in enumerate(shape.subpaths):
        try:
            d = describe_subpath(path, samples)
        except RegmorphError as exc:  # from sampling: name the file
            raise exc.with_source(shape.source)
        subs.append({"subpath": k, **d})
    return {"file": shape.source, "element": shape.element, "subpaths": subs}


def _text(entry: dict) -> list[str]:
    subs = entry["subpaths"]
    lines = []
    for d in subs:
        where = entry["file"] + (f" subpath {d['subpath']}" if len(subs) > 1 else "")
        if d["regular"]:
            lines.append(f"{where}: turning number {d['turning_number']}, {d['orientation']}, regular")
        else:
            lines.append(f"{where}: not regular ({' '.join(d['problem'].split())})")
    return lines


@click.command("turning")
@click.argument("files", nargs=-1, required=True, type=click.Path(allow_dash=True))
@click.option("--select", metavar="ID", default=None, help="Read the element with this id.")
@click.option("--samples", type=SAMPLES, default=None,
              help="Sample as morph --samples would (the turning number is exact and does not depend on it; "
                   "the vertex count in --json does).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON (one object, or a list for several files).")
@click.option("--json-lines", "as_lines", is_flag=True,
              help="Print one JSON object per file and line, as each file is done (for scans).")
@strokes_option
@quiet_option
def turning(files, select, samples, strokes, as_json, as_lines, quiet):
    """Print the turning number of each shape (and each subpath of a compound shape),
    its orientation and whether it is regular.

    Turning numbers are exact (from the path's segments, not from samples) and
    counted in the document's coordinates (y down): a simple shape drawn
    clockwise on screen has +1, counter-clockwise -1; a figure-eight 0.
    Shapes with the same turning number can be morphed into each other without
    a cusp. Every file is reported; a file that cannot be read gets one error
    line on stderr and the others go on (exit status 1 if any failed).

    \b
    Examples:
      regmorph turning icon.svg
      regmorph turning a.svg b.svg --json
      regmorph turning icons/*.svg --json-lines > scan.jsonl
    """
    from morphcore.errors import RegmorphError

    if list(files).count("-") > 1:
        raise click.UsageError("standard input (-) can be read only once")
    if as_json and as_lines:
        raise click.UsageError("--json and --json-lines cannot be combined")
    require_stdout()
    out = []
    failed = 0
    for f in files:
        try:
            entry = _describe_file(f, select, samples, strokes)
        except RegmorphError as exc:
            failed += 1
            click.echo(f"Error: {exc.with_source(f)}", err=True)
            continue
        if as_lines:
            click.echo(json.dumps(entry))
        elif as_json:
            out.append(entry)
        else:
            for line in _text(entry):
                click.echo(line)
    if as_json and out:
        click.echo(json.dumps(out if len(files) > 1 else out[0], indent=2))
    if failed:
        raise SystemExit(1)
