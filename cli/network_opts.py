"""The section-8 modes of ``regmorph morph``: diagonals and B-splines.

``--diagonal a:b`` (repeatable) or ``data-diagonals="a:b c:d"`` on the source
path join anchors by diagonals and morph the network of faces jointly (8.1);
``--show-diagonals`` draws them. ``--bspline D`` reads the inputs' nodes as
control polygons of closed uniform B-splines, subdivides them until Lemma 8.1
holds, morphs the control polygons and writes every frame as the exact spline.

The morph command calls :func:`extended_morph` first; it returns None when
none of these applies (the ordinary morph runs), else a
:class:`regmorph_cli.outputs.Rendering` that the morph command writes through the same
output path as every other mode (animated SVG, frame files, GIF/PNG, easing,
loops, filmstrip, report).
"""

from __future__ import annotations

import click
import numpy as np

from morphcore.errors import InputError, RegmorphError

from .common import check_certified
from .outputs import Rendering, build_shapes, frames_at

__all__ = ["extended_morph", "section_8_mode", "refuse_options", "run_network", "run_bspline", "DIAGONAL_COLOUR"]

#: Stroke colour of drawn diagonals.
DIAGONAL_COLOUR = "#d62728"
#: Points per B-spline piece in the filmstrip's outlines.
STRIP_POINTS_PER_PIECE = 8


def _diagonal_names(options: tuple, shape0, shape1) -> tuple[list[tuple[str, str]], str | None]:
    """Diagonals from --diagonal and both files' data-diagonals, each once, in order.

    Also returns where they came from, for error messages: ``--diagonal`` or a
    file name when they all came from one place, else None.
    """
    from io_svg.nodes import parse_diagonals

    pairs, origins = [], []
    for text in options:
        found = parse_diagonals(text, where=f"--diagonal {text}")
        pairs += found
        origins += ["--diagonal"] * len(found)
    for shape in (shape0, shape1):
        if shape.diagonals:
            try:
                found = parse_diagonals(shape.diagonals, where=f"{shape.element} data-diagonals")
            except RegmorphError as exc:
                raise exc.with_source(shape.source)
            pairs += found
            origins += [shape.source] * len(found)
    seen, out = set(), []
    for a, b in pairs:
        key = frozenset((a, b))
        if key not in seen:
            seen.add(key)
            out.append((a, b))
    return out, (origins[0] if len(set(origins)) == 1 else None)


def section_8_mode(diagonals=(), show_diagonals=False, bspline=None) -> str | None:
    """The option that asks for a network or B-spline morph, or None (data-diagonals are seen later)."""
    if bspline is not None:
        return "--bspline"
    return "--diagonal" if diagonals else "--show-diagonals" if show_diagonals else None


def refuse_options(mode: str, options: dict, given) -> None:
    """Options of ``morph`` that a network or B-spline morph cannot honour: a usage
    error (exit 2) whose one line names both options and why.

    ``mode`` is what chose the mode (``--diagonal``, ``--show-diagonals``,
    ``data-diagonals`` or ``--bspline``); ``options`` holds the morph command's
    values (method, allow_flips, correspondence, samples, unpaired, crossings,
    diagonal, show_diagonals); ``given`` the names of the options given on the
    command line. An option given with the value the mode uses anyway is accepted:
    ``--crossings allow``; ``--correspondence anchors`` for a network;
    ``--correspondence nodes`` and ``--unpaired refuse`` for B-splines. Every
    other option works in both modes (``--samples`` samples a network's outline
    between its anchors; ``--strokes``, ``--align``, ``--fit``, the selections and
    every output option as for the plain morph).
    """
    bspline = mode == "--bspline"

    def refuse(option: str, why: str):
        raise click.UsageError(f"{option} cannot be combined with {mode}: {why}")

    if bspline:
        for name, flag in (("diagonal", "--diagonal"), ("show_diagonals", "--show-diagonals")):
            if options.get(name):  # worded from --bspline, as it always was
                raise click.UsageError(f"--bspline cannot be combined with {flag}: diagonals cut a polygon into "
                                       f"a network, and --bspline morphs control polygons")
    method = options.get("method", "regmorph")
    if method != "regmorph":
        refuse(f"--method {method}", "the baselines morph single polygons")
    if options.get("allow_flips"):
        refuse("--allow-flips", "its inputs need one turning number")
    correspondence = options.get("correspondence")
    if "correspondence" in given and correspondence != ("nodes" if bspline else "anchors"):
        refuse(f"--correspondence {correspondence}",
               "the control polygons correspond node by node" if bspline else
               "diagonals join anchors, so a network uses the anchors correspondence")
    if bspline and "samples" in given:
        refuse("--samples", "the paths' nodes are the control points; nothing is sampled")
    unpaired = options.get("unpaired")
    if "unpaired" in given and (not bspline or unpaired != "refuse"):
        refuse(f"--unpaired {unpaired}", "B-spline parts pair one to one, a part without partner is refused"
               if bspline else "a network morphs one closed subpath into one")
    if "crossings" in given and options.get("crossings") != "allow":
        refuse(f"--crossings {options.get('crossings')}",
               "the crossing-free mode searches polygon morphs; a B-spline morph is the paper's as it is"
               if bspline else "the crossing-free mode chooses its own diagonals; a network morph keeps the ones it is given")


def extended_morph(src, tgt, times, *, output, samples=None, solver="newton", correspondence="arclength",
                   align="angle", select=None, subpath=None, quiet=False, diagonals=(), show_diagonals=False,
                   bspline=None, fit="viewbox", strokes="auto", options=None, given=frozenset()):
    """Run a network or B-spline morph when asked for (``--diagonal``,
    ``--show-diagonals``, ``--bspline``, or ``data-diagonals`` on the source path
    with ``--correspondence anchors``).

    The morph command calls :func:`refuse_options` for ``--diagonal``,
    ``--show-diagonals`` and ``--bspline`` before it reads a file; a network
    that the source's ``data-diagonals`` choose is checked here, with
    ``options`` and ``given`` as :func:`refuse_options` takes them.
    Returns ``(rendering, notes)``, or None to let the ordinary morph run.
    """
    opts = dict(output=output, samples=samples, solver=solver, correspondence=correspondence, align=align,
                select=select, subpath=subpath, fit=fit, strokes=strokes)
    if bspline is not None:
        return run_bspline(src, tgt, times, degree=bspline, **opts)
    from io_svg.inputs import read_input_shape

    shape0 = read_input_shape(src, select=select, subpath=subpath, strokes=strokes)
    from_file = bool(shape0.diagonals) and correspondence == "anchors"
    if not (diagonals or show_diagonals or from_file):
        if shape0.diagonals and not quiet:
            click.echo(f"Note: {shape0.source}: ignoring data-diagonals; they join anchors, so they apply with "
                       f"--correspondence anchors", err=True)
        return None
    if section_8_mode(diagonals, show_diagonals) is None:
        refuse_options("data-diagonals", options or {}, given)
    shape1 = read_input_shape(tgt, select=select, subpath=subpath, strokes=strokes)
    names, origin = _diagonal_names(diagonals, shape0, shape1)
    if not names:
        raise InputError("--show-diagonals needs diagonals: add --diagonal NAME:NAME or a data-diagonals "
                         "attribute naming two anchors", source=shape0.source)
    return run_network(src, tgt, names, times, show_diagonals=show_diagonals, diagonal_source=origin, **opts)


def _check_frames(frames: int, vertices: int, source: str) -> None:
    from morphcore.tolerances import MAX_FRAME_VERTICES

    from .common import check_vertex_limit

    check_vertex_limit(frames, vertices, MAX_FRAME_VERTICES, source)


def run_network(src, tgt, names, times, *, diagonal_source=None, output, samples, solver, correspondence,
                align, select, subpath, fit="viewbox", strokes="auto", show_diagonals=False):
    """Morph a shape cut by diagonals between anchors (8.1): ``(Rendering, notes)``."""
    from io_svg.inputs import prepare_inputs
    from io_svg.nodes import anchor_vertices
    from io_svg.write import ShapeFrames, view_box
    from io_svg.write_ext import segments_d
    from morphcore.network import morph_network

    from .report import timings

    inputs = prepare_inputs(src, tgt, samples=samples, correspondence="anchors", align=align,
                            select=select, subpath=subpath, fit=fit, strokes=strokes)
    notes = list(inputs.notes)
    if correspondence != "anchors":
        notes.append("diagonals join anchors, so the anchors correspondence is used")
    n0, n1 = inputs.source_name, inputs.target_name
    if len(inputs.pairs) != 1:
        raise InputError(f"diagonals need a shape with one closed subpath, not {len(inputs.pairs)}; "
                         f"choose one with --subpath K", source=n0)
    pair = inputs.pairs[0]
    shape0, shape1 = inputs.source_shape, inputs.target_shape
    idx0 = anchor_vertices(shape0.subpaths[pair.source_index], shape0.anchors, pair.P0, which="source")
    idx1 = anchor_vertices(shape1.subpaths[pair.target_index], shape1.anchors, pair.P1, which="target")
    diags, labels = [], []
    for a, b in names:
        label = f"{a}:{b}"
        for name in (a, b):
            for idx, file in ((idx0, n0), (idx1, n1)):
                if name not in idx:
                    known = ", ".join(sorted(idx)) or "none"
                    raise InputError(f"diagonal {label} names anchor {name!r}, which this file does not have "
                                     f"(its anchors: {known})", source=file)
            if idx0[name] != idx1[name]:  # pragma: no cover - anchors are knots of the correspondence
                raise InputError(f"anchor {name!r} does not sit at corresponding points", source=n1)
        diags.append((idx0[a], idx0[b]))
        labels.append(label)
    _check_frames(len(times), len(pair.P0), n0)

    def network_frames(ts):
        try:
            m = morph_network(pair.P0, pair.P1, diags, ts, labels=labels, solver=solver)
        except RegmorphError as exc:
            # Diagonals that cross or lie on the boundary: name where they were given.
            about_diagonals = "diagonal" in exc.message and diagonal_source is not None
            raise exc.with_source(diagonal_source if about_diagonals else n1)
        check_certified(m.certificates, ts, n1)
        return m

    m = network_frames(times)
    notes += m.notes  # frames the fallback ladder closed with ECOS
    shapes = build_shapes(inputs, [m], times)
    if show_diagonals:
        box = view_box(shapes)
        width = 0.006 * max(box[2], box[3])
        shapes.append(ShapeFrames([m.frames], {"fill": "none", "stroke": DIAGONAL_COLOUR,
                                               "stroke-width": f"{width:.3g}", "stroke-linecap": "round"},
                                  draw=lambda polys, dec: segments_d(polys[0], m.diagonals, dec)))
    data = {
        "source": n0, "target": n1, "output": output, "mode": "network",
        "correspondence": "anchors", "align": align, "solver": solver, "frames": len(times),
        "vertices": int(len(pair.P0)),
        "diagonals": [{"name": lab, "vertices": [int(i), int(j)]} for lab, (i, j) in zip(labels, diags)],
        "faces": int(m.setup.network.F),
        "turning_number": int(m.setup.tau),
        "iterations": [int(i) for i in m.iterations],
        "certificates": [dict(t=float(t), **m.certificates.frame(f)) for f, t in enumerate(times)],
        "all_regular": m.certificates.all_regular,
        "fallback": [dict(rec) for rec in m.fallback],
    }
    rendering = Rendering(
        shapes=shapes,
        strip=lambda want: frames_at(times, want, [m.frames], lambda w: [network_frames(w).frames]),
        strip_s=[pair.s],
        report=lambda clock: {**data, "timings_s": timings(clock)},
    )
    return rendering, notes


def _control_pair(path0, path1, align, label):
    """Control polygons (nodes) of two paths, orientation matched and start aligned."""
    from io_svg.nodes import path_nodes
    from morphcore.align import start_shift
    from morphcore.polygon import turning_numbers

    C0, C1 = path_nodes(path0), path_nodes(path1)
    notes = []
    if len(C0) != len(C1):
        raise InputError(f"--bspline morphs control polygons point by point, so both need the same number of "
                         f"nodes; the source {label} has {len(C0)} and the target {label} has {len(C1)}")
    if turning_numbers(C0) * turning_numbers(C1) < 0:
        C1 = C1[::-1].copy()
        notes.append(f"the target {label} is drawn in the opposite direction; reversed its control polygon")
    return C0, np.roll(C1, -start_shift(C0, C1, align), axis=0), notes


def run_bspline(src, tgt, times, *, degree, output, samples, solver, correspondence, align, select, subpath,
                fit="viewbox", strokes="auto"):
    """Morph closed uniform B-splines through their control polygons (Lemma 8.1): ``(Rendering, notes)``."""
    from io_svg.fit import fit_target
    from io_svg.inputs import choose_strokes, read_input_shape
    from io_svg.pairing import pair_subpaths
    from io_svg.write import ShapeFrames
    from io_svg.write_ext import spline_d
    from morphcore.bspline import bezier_segments, check_monotone, evaluate, subdivide_until_monotone
    from morphcore.pipeline import morph as morph_pair

    from .report import timings

    shape0 = read_input_shape(src, select=select, subpath=subpath, strokes=strokes)
    shape1 = read_input_shape(tgt, select=select, subpath=subpath, strokes=strokes)
    shape0, shape1 = choose_strokes(shape0, shape1, strokes)
    try:
        shape1, _ = fit_target(shape0, shape1, fit)  # --fit: the target's nodes in the source's box
    except RegmorphError as exc:
        raise exc.with_source(shape1.source)
    n0, n1 = shape0.source, shape1.source
    notes = [f"{n0}: {m}" for m in shape0.notes] + [f"{n1}: {m}" for m in shape1.notes]
    try:
        pairings = pair_subpaths(shape0.subpaths, shape1.subpaths, unpaired="refuse")
    except RegmorphError as exc:
        raise exc.with_source(n1)
    compound = len(pairings) > 1

    def control_frames(res, ts):
        try:
            m = morph_pair(res.P0, res.P1, ts, solver=solver)
        except RegmorphError as exc:
            raise exc.with_source(n1)
        lemma = np.array([m.certificates.regular[f] and check_monotone(F, degree).ok
                          for f, F in enumerate(m.frames)])
        if not lemma.all():
            bad = int(np.flatnonzero(~lemma)[0])
            raise RegmorphError(f"the control polygon at t = {ts[bad]:.4g} fails Lemma 8.1's condition; "
                                f"this is a bug, please report it", source=n1)
        return m

    results = []
    for i, j in pairings:
        label = f"subpath {i}" if compound else "shape"
        try:
            C0, C1, more = _control_pair(shape0.subpaths[i], shape1.subpaths[j], align, label)
            res = subdivide_until_monotone(C0, C1, degree)
        except RegmorphError as exc:
            raise exc.with_source(n1)
        notes += [f"{n1}: {m}" for m in more]
        if res.rounds:
            notes.append(f"{label}: subdivided both control polygons {res.rounds} time"
                         f"{'s' if res.rounds > 1 else ''} ({len(C0)} -> {len(res.P0)} points) until every "
                         f"run of {degree + 1} consecutive points is monotone (Lemma 8.1)")
        _check_frames(len(times), len(res.P0), n0)
        results.append((label, C0, res, control_frames(res, times)))
        notes += [f"{label}: {note}" for note in results[-1][-1].notes]  # frames ECOS closed
    st = shape0.style
    style = {"fill": st.fill, "fill-rule": st.fill_rule}
    if st.stroke and st.stroke != "none":
        style.update({"stroke": st.stroke, "stroke-width": f"{st.stroke_width:g}"})
    pieces = [bezier_segments(m.frames, degree) for *_, m in results]  # (T, n, D+1, 2) per subpath
    shapes = [ShapeFrames(pieces, style, draw=lambda segs, dec: "".join(spline_d(seg, dec) for seg in segs))]
    data = {
        "source": n0, "target": n1, "output": output, "mode": "bspline", "degree": int(degree),
        "align": align, "solver": solver, "frames": len(times),
        "subpaths": [{
            "label": label,
            "control_points": int(len(C0)),
            "subdivision_rounds": int(res.rounds),
            "control_points_after_subdivision": int(len(res.P0)),
            "turning_number": int(m.setup.tau),
            "iterations": [int(k) for k in m.iterations],
            "certificates": [dict(t=float(t), lemma_8_1=True, **m.certificates.frame(f))
                             for f, t in enumerate(times)],
            "all_regular": m.certificates.all_regular,
            "fallback": [dict(rec) for rec in m.fallback],
        } for label, C0, res, m in results],
    }

    def dense(frames):  # the splines evaluated densely, for the filmstrip's outlines
        return np.stack([evaluate(F, degree, STRIP_POINTS_PER_PIECE) for F in frames])

    def strip(want):
        controls = frames_at(times, want, [m.frames for *_, m in results],
                             lambda w: [control_frames(res, w).frames for _, _, res, _ in results])
        return [dense(F) for F in controls]

    svals = [np.arange(len(res.P0) * STRIP_POINTS_PER_PIECE) / (len(res.P0) * STRIP_POINTS_PER_PIECE)
             for _, _, res, _ in results]
    rendering = Rendering(shapes=shapes, strip=strip, strip_s=svals,
                          report=lambda clock: {**data, "timings_s": timings(clock)})
    return rendering, notes
