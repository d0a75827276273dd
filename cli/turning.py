"""``regmorph turning FILE...``: turning number, orientation and regularity of each shape.

The turning number is counted in the document's own coordinates (x right, y
down, as every other regmorph message counts it): +1 for a simple curve drawn
clockwise on screen, -1 counter-clockwise, 0 for a figure-eight.
"""

from __future__ import annotations

import json

import click
import numpy as np

from .common import SAMPLES, quiet_option, read_input, require_stdout

__all__ = ["turning", "describe_subpath", "orientation"]


def orientation(tau: int | None) -> str:
    """How a curve of turning number ``tau`` (document coordinates, y down) runs on screen."""
    if tau is None:
        return "undefined"
    if tau == 0:
        return "no orientation (it turns as much one way as the other)"
    return "clockwise" if tau > 0 else "counter-clockwise"


def describe_subpath(path, samples: int | None = None) -> dict:
    """Turning number, orientation and regularity of one closed svgpathtools path."""
    from io_svg.sample import sample_pair
    from morphcore.errors import NotRegularError
    from morphcore.polygon import check_regular, external_angles

    P = sample_pair(path, path, samples=samples, align="none").P0
    try:
        check_regular(P, "subpath")
        problem = None
        tau = int(np.rint(external_angles(P).sum() / (2 * np.pi)))
    except NotRegularError as exc:
        problem, tau = str(exc), None
    return {"turning_number": tau, "orientation": orientation(tau), "regular": problem is None,
            "problem": problem, "vertices": int(len(P))}


@click.command("turning")
@click.argument("files", nargs=-1, required=True, type=click.Path(allow_dash=True))
@click.option("--select", metavar="ID", default=None, help="Read the element with this id.")
@click.option("--samples", type=SAMPLES, default=None,
              help="Uniform samples per curve used to count the turning (corners are always added).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of text.")
@quiet_option
def turning(files, select, samples, as_json, quiet):
    """Print the turning number of each shape (and each subpath of a compound shape),
    its orientation and whether it is regular.

    Turning numbers are counted in the document's coordinates (y down): a simple
    shape drawn clockwise on screen has +1, counter-clockwise -1; a figure-eight 0.
    Shapes with the same turning number can be morphed into each other without
    a cusp.

    \b
    Examples:
      regmorph turning icon.svg
      regmorph turning a.svg b.svg --json
    """
    from io_svg.read import read_shape
    from morphcore.errors import RegmorphError

    if list(files).count("-") > 1:
        raise click.UsageError("standard input (-) can be read only once")
    require_stdout()
    out = []
    for f in files:
        src = read_input(f)
        if isinstance(src, tuple):
            shape = read_shape(src[1], select=select, name=src[0])
        else:
            shape = read_shape(src, select=select)
        subs = []
        for k, path in enumerate(shape.subpaths):
            try:
                d = describe_subpath(path, samples)
            except RegmorphError as exc:  # from sampling: name the file
                raise exc.with_source(shape.source)
            subs.append({"subpath": k, **d})
        out.append({"file": shape.source, "element": shape.element, "subpaths": subs})
    if as_json:
        click.echo(json.dumps(out if len(out) > 1 else out[0], indent=2))
        return
    for entry in out:
        subs = entry["subpaths"]
        for d in subs:
            where = entry["file"] + (f" subpath {d['subpath']}" if len(subs) > 1 else "")
            if d["regular"]:
                click.echo(f"{where}: turning number {d['turning_number']}, {d['orientation']}, regular")
            else:
                click.echo(f"{where}: not regular ({' '.join(d['problem'].split())})")
