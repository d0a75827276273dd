"""``regmorph check SOURCE TARGET``: would ``morph`` succeed, and if not, why (SPEC 5).

The inputs are prepared exactly as ``morph`` prepares them (same correspondence,
alignment, samples), then every subpath pair is classified: equal non-zero
turning numbers (always feasible, Theorem 5.1); both zero (Theorem A.1 along
t: the infeasible t-interval, and the start shifts or ``--align`` modes that
fix it); different turning numbers of one sign (the flips ``--allow-flips``
would make); opposite signs. Exit 0 when ``morph`` with the same options
would succeed, 1 when not.
"""

from __future__ import annotations

import json

import click

from .common import cli_message, quiet_option, read_input, require_stdout
from .methods import allow_flips_option, input_options

__all__ = ["check", "verdicts"]

#: --align modes tried for a zero-turning-number pair that is infeasible as invoked.
_ALIGN_MODES = ("angle", "position", "none")


def verdicts(inputs, *, allow_flips: bool):
    """``(pair, Feasibility)`` for every morphed pair of ``inputs`` (shrinking pairs skip)."""
    from morphcore.feasibility import check_pair

    out = []
    for pair in inputs.pairs:
        if pair.kind != "morph":
            continue
        out.append((pair, check_pair(pair.P0, pair.P1, allow_flips=allow_flips)))
    return out


def _other_aligns(src, tgt, options, index, current):
    """--align modes (other than ``current``) under which pair ``index`` becomes feasible."""
    from io_svg.inputs import prepare_inputs
    from morphcore.errors import RegmorphError
    from morphcore.feasibility import check_pair

    good = []
    for mode in _ALIGN_MODES:
        if mode == current:
            continue
        try:
            other = prepare_inputs(src, tgt, **{**options, "align": mode})
            pair = [p for p in other.pairs if p.kind == "morph"][index]
            if check_pair(pair.P0, pair.P1, alternatives=0).feasible:  # only whether, not how
                good.append(mode)
        except (RegmorphError, IndexError):
            continue
    return good


@click.command("check")
@click.argument("source", type=click.Path(allow_dash=True))
@click.argument("target", type=click.Path(allow_dash=True))
@input_options
@allow_flips_option
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of text.")
@quiet_option
def check(source, target, samples, correspondence, align, select, subpath, unpaired, strokes, cusps, allow_flips,
          as_json, quiet):
    """Say whether SOURCE can be morphed into TARGET with these options, and why.

    Exit status 0 when `regmorph morph` with the same options would succeed, 1
    when it would not (different turning numbers without --allow-flips, opposite
    turning numbers, or a turning-number-0 pair whose correspondence makes the
    closing infeasible for some t; the output then says which alternative works).

    \b
    Examples:
      regmorph check a.svg b.svg
      regmorph check a.svg b.svg --allow-flips --json
    """
    from io_svg.inputs import prepare_inputs

    if source == "-" and target == "-":
        raise click.UsageError("only one of SOURCE and TARGET can be - (standard input)")
    require_stdout()
    src, tgt = read_input(source), read_input(target)
    options = dict(samples=samples, correspondence=correspondence, align=align, select=select,
                   subpath=subpath, unpaired=unpaired, strokes=strokes, cusps=cusps)
    inputs = prepare_inputs(src, tgt, **options)
    results = verdicts(inputs, allow_flips=allow_flips)
    records = []
    for index, (pair, v) in enumerate(results):
        rec = {"pair": pair.label, "vertices": len(pair.P0), **v.to_dict()}
        rec["reason"] = cli_message(rec["reason"])  # the library names parameters, the CLI its flags
        if v.case == "zero" and not v.feasible and correspondence == "arclength":
            rec["feasible_with_align"] = _other_aligns(src, tgt, options, index, align)
        records.append(rec)
    ok = all(v.feasible for _, v in results)
    if as_json:
        click.echo(json.dumps({"source": inputs.source_name, "target": inputs.target_name,
                               "morph_would_succeed": ok, "notes": inputs.notes, "pairs": records},
                              indent=2))
    else:
        for note in [] if quiet else inputs.notes:
            click.echo(f"Note: {note}", err=True)
        for (pair, v), rec in zip(results, records):
            head = f"{pair.label}: " if len(results) > 1 else ""
            click.echo(f"{head}{'feasible' if v.feasible else 'not feasible'}: {cli_message(v.reason)}.")
            if v.case == "zero" and v.alternatives and not v.feasible:
                click.echo("  correspondences that work (target vertex that should match source vertex 0):")
                for a in v.alternatives:
                    click.echo(f"    {a.describe(v.n)}, smallest spread {a.min_spread:.4f} rad")
            if rec.get("feasible_with_align"):
                modes = ", ".join(f"--align {m}" for m in rec["feasible_with_align"])
                click.echo(f"  morph succeeds with {modes}")
            if v.case == "flips" and not allow_flips and v.flips:
                click.echo("  run with --allow-flips to morph anyway")
            if v.case == "flips" and v.flips:
                for f in v.flips:
                    x, y = pair.P0[f.vertex]
                    click.echo(f"  flip at vertex {f.vertex} (source point ({x:.6g}, {y:.6g})) near t = {f.t:.4f}")
        click.echo("morph would succeed" if ok else "morph would fail")
    if not ok:
        raise SystemExit(1)
