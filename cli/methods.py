"""Options shared by ``morph``, ``check`` and ``compare``: ``--method`` and ``--allow-flips``.

``morph --method angle-length`` animates a baseline instead of regmorph (to see
its cusps); ``--allow-flips`` lets regmorph join different turning numbers of
one sign with the fewest flips (SPEC 5).
"""

from __future__ import annotations

import click
import numpy as np

from morphcore.baselines import METHODS

from .common import SAMPLES, SAMPLES_HELP

__all__ = ["method_option", "allow_flips_option", "input_options", "strokes_option", "morph_with",
           "extra_notes"]


def method_option(f):
    """``--method NAME``: regmorph (default) or a baseline of SPEC 4."""
    return click.option(
        "--method", type=click.Choice(METHODS), default="regmorph", show_default=True,
        help="Morphing method: regmorph, or a baseline to compare with (angle-length of "
             "Sederberg et al. 1993, the same with uniform weights, straight lines). "
             "Baselines are not certified: their frames may have cusps.")(f)


def allow_flips_option(f):
    """``--allow-flips``: morph different turning numbers of one sign with flips."""
    return click.option(
        "--allow-flips", is_flag=True,
        help="Allow source and target turning numbers to differ (same sign): the morph makes "
             "the fewest possible flips, each at the vertex that costs least work.")(f)


def cusps_option(f):
    """``--cusps refuse|cut``: a real cusp refused, or its tip cut off (io_svg.cusp_cut)."""
    return click.option(
        "--cusps", type=click.Choice(["refuse", "cut"]), default="refuse", show_default=True,
        help="A real cusp (the outline turns back on itself while its sides part, as at the waist of "
             "a B): refuse it, or cut its tip off (0.5 % of the drawing's size along the outline "
             "either side, joined by a straight edge; said in a note).")(f)


def strokes_option(f):
    """``--strokes auto|outline|centerline``: how stroked paths are read (io_svg.read.STROKE_MODES)."""
    return click.option(
        "--strokes", type=click.Choice(["auto", "outline", "centerline"]), default="auto", show_default=True,
        help="Stroked paths: outline (morph the region the stroke paints, caps, joins and dashes "
             "included), centerline (morph the path and draw it with the stroke; open stroked paths "
             "are skipped), or auto (per layer pair: centerline when every stroked subpath of both "
             "is closed and the parts pair one to one, else outline).")(f)


def input_options(f):
    """The input options ``morph`` has, for commands that must see what ``morph`` sees."""
    opts = [
        click.option("--samples", type=SAMPLES, default=None,
                     help=SAMPLES_HELP),
        click.option("--correspondence", type=click.Choice(["arclength", "nodes", "anchors"]),
                     default="arclength", show_default=True,
                     help="Which points correspond (as for morph)."),
        click.option("--align", type=click.Choice(["angle", "position", "none"]), default="angle",
                     show_default=True, help="How to choose the target's start point (as for morph)."),
        click.option("--select", metavar="SEL", default=None,
                     help="What to use in both files: an element or group id, or N for the N-th visible shape."),
        click.option("--subpath", type=click.IntRange(0, None), default=None, metavar="K",
                     help="Use only subpath K (0-based) of each shape."),
        click.option("--unpaired", type=click.Choice(["refuse", "shrink"]), default="shrink",
                     show_default=True, help="Subpaths without a partner (as for morph)."),
        strokes_option,
        cusps_option,
    ]
    for opt in reversed(opts):
        f = opt(f)
    return f


def morph_with(name: str, P0, P1, times, *, solver: str = "newton", allow_flips: bool = False):
    """A ``morphcore.Morph`` of method ``name`` (what ``morph --method`` animates).

    For a baseline the certificate is computed from its frames like regmorph's
    (against the source's turning number), so reports show its failures;
    ``solver`` is then the method's name and ``iterations`` are zeros.
    """
    from morphcore.pipeline import Morph, morph

    if name == "regmorph":
        return morph(P0, P1, times, solver=solver, allow_flips=allow_flips)
    from morphcore.baselines import baseline
    from morphcore.certificate import certify
    from morphcore.ideal import prepare

    setup = prepare(P0, P1, check_turning=False)
    times = np.atleast_1d(np.asarray(times, dtype=np.float64))
    frames = baseline(name, None, None, times, setup=setup).frames
    return Morph(frames=frames, times=times, certificates=certify(frames, setup.tau),
                 iterations=np.zeros(len(times), dtype=np.int64), setup=setup, solver=name)


def extra_notes(m) -> list[str]:
    """stderr notes for a finished morph: each flip, or a baseline's irregular frames."""
    from morphcore.baselines import BASELINES

    if m.solver in BASELINES:
        bad = int(np.count_nonzero(~m.certificates.regular))
        return [f"{m.solver} is a baseline without guarantees: {bad} of {len(m.times)} frames are not "
                f"regular (a cusp, a vanished edge or another turning number)"] if bad else []
    from morphcore.flips import describe_flips

    return describe_flips(m.setup) if m.setup.flips else []
