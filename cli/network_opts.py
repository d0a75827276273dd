"""The section-8 options of ``regmorph morph``: diagonals and B-splines.

``--diagonal a:b`` (repeatable) or ``data-diagonals="a:b c:d"`` on the source
path join anchors by diagonals and morph the network of faces jointly (8.1);
``--show-diagonals`` draws them. ``--bspline D`` reads the inputs' nodes as
control polygons of closed uniform B-splines, subdivides them until Lemma 8.1
holds, morphs the control polygons and writes every frame as the exact spline.
The morph command calls :func:`extended_morph` first; it returns False when
none of these applies, and the ordinary morph runs.
"""

from __future__ import annotations

import json
import time

import click
import numpy as np

from morphcore.errors import InputError, RegmorphError

from .common import UsageProblem

__all__ = ["extended_morph", "run_network", "run_bspline", "DIAGONAL_COLOUR"]

#: Stroke colour of drawn diagonals.
DIAGONAL_COLOUR = "#d62728"


def _read(src, select, subpath):
    from io_svg.inputs import read_input_shape

    return read_input_shape(src, select=select, subpath=subpath)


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


def extended_morph(src, tgt, *, output, frames, times=None, samples=None, duration=2.0, solver="newton",
                   correspondence="arclength", align="angle", select=None, subpath=None, report=None,
                   quiet=False, diagonals=(), show_diagonals=False, bspline=None, animation=None) -> bool:
    """Run a network or B-spline morph when asked for (``--diagonal``,
    ``--show-diagonals``, ``--bspline``, or ``data-diagonals`` on the source path
    with ``--correspondence anchors``); return False to let the ordinary morph run."""
    opts = dict(output=output, frames=frames, times=times, samples=samples, duration=duration, solver=solver,
                correspondence=correspondence, align=align, select=select, subpath=subpath,
                report=report, quiet=quiet, animation=dict(animation or {}))
    if bspline is not None:
        if diagonals or show_diagonals:
            raise click.UsageError("--bspline cannot be combined with --diagonal or --show-diagonals")
        run_bspline(src, tgt, degree=bspline, **opts)
        return True
    shape0 = _read(src, select, subpath)
    from_file = bool(shape0.diagonals) and correspondence == "anchors"
    if not (diagonals or show_diagonals or from_file):
        if shape0.diagonals and not quiet:
            click.echo(f"Note: {shape0.source}: ignoring data-diagonals; they join anchors, so they apply with "
                       f"--correspondence anchors", err=True)
        return False
    shape1 = _read(tgt, select, subpath)
    names, origin = _diagonal_names(diagonals, shape0, shape1)
    if not names:
        raise InputError("--show-diagonals needs diagonals: add --diagonal NAME:NAME or a data-diagonals "
                         "attribute naming two anchors", source=shape0.source)
    run_network(src, tgt, names, show_diagonals=show_diagonals, diagonal_source=origin, **opts)
    return True


def _check_frames(frames: int, vertices: int, source: str) -> None:
    from morphcore.morph import MAX_FRAME_VERTICES

    from .common import check_vertex_limit

    check_vertex_limit(frames, vertices, MAX_FRAME_VERTICES, source)


def run_network(src, tgt, names, *, diagonal_source=None, output, frames, times=None, samples, duration, solver, correspondence, align,
                select, subpath, report, quiet, animation=None, show_diagonals=False):
    """Morph a shape cut by diagonals between anchors (8.1) and write it."""
    from io_svg.inputs import prepare_inputs
    from io_svg.nodes import anchor_vertices
    from io_svg.write import path_d
    from io_svg.write_ext import Layer, bounding_box, layers_decimals, segments_d
    from morphcore.network import morph_network

    clock = {"start": time.perf_counter()}
    inputs = prepare_inputs(src, tgt, samples=samples, correspondence="anchors", align=align,
                            select=select, subpath=subpath)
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
    times = np.linspace(0.0, 1.0, frames) if times is None else np.asarray(times, dtype=np.float64)
    _check_frames(frames, len(pair.P0), n0)
    clock["read_sample"] = time.perf_counter()
    try:
        m = morph_network(pair.P0, pair.P1, diags, times, labels=labels, solver=solver)
    except RegmorphError as exc:
        # Diagonals that cross or lie on the boundary: name where they were given.
        about_diagonals = "diagonal" in exc.message and diagonal_source is not None
        raise exc.with_source(diagonal_source if about_diagonals else n1)
    if not m.certificates.all_regular:
        bad = int(np.flatnonzero(~m.certificates.regular)[0])
        raise RegmorphError(f"frame at t = {times[bad]:.4g} failed its regularity certificate "
                            f"({json.dumps(m.certificates.frame(bad))}); this is a bug, please report it",
                            source=n1)
    clock["morph"] = time.perf_counter()
    box = bounding_box(m.frames)
    dec = layers_decimals(box)
    st = inputs.style
    style = {"fill": st.fill0, "fill-rule": st.fill_rule}
    if st.stroke and st.stroke != "none":
        style.update({"stroke": st.stroke, "stroke-width": f"{st.stroke_width:g}"})
    layers = [Layer([path_d([F], dec) for F in m.frames], style)]
    if show_diagonals:
        width = 0.006 * max(box[2], box[3])
        layers.append(Layer([segments_d(F, m.diagonals, dec) for F in m.frames],
                            {"fill": "none", "stroke": DIAGONAL_COLOUR, "stroke-width": f"{width:.3g}",
                             "stroke-linecap": "round"}))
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
    }
    strip = ([("", [m.frames])], [pair.s])
    _finish(output, layers, times, box, duration, report, data, clock, notes, quiet, animation, strip)


def _control_pair(path0, path1, align, label):
    """Control polygons (nodes) of two paths, orientation matched and start aligned."""
    from io_svg.nodes import path_nodes
    from morphcore.align import best_cyclic_shift, best_cyclic_shift_position
    from morphcore.polygon import edge_angles, external_angles

    C0, C1 = path_nodes(path0), path_nodes(path1)
    notes = []
    if len(C0) != len(C1):
        raise InputError(f"--bspline morphs control polygons point by point, so both need the same number of "
                         f"nodes; the source {label} has {len(C0)} and the target {label} has {len(C1)}")
    tau = [float(external_angles(C).sum()) for C in (C0, C1)]
    if tau[0] * tau[1] < 0:
        C1 = C1[::-1].copy()
        notes.append(f"the target {label} is drawn in the opposite direction; reversed its control polygon")
    if align == "angle":
        t1 = int(np.rint(external_angles(C1).sum() / (2 * np.pi)))
        d, _, _ = best_cyclic_shift(edge_angles(C0), edge_angles(C1), t1)
        C1 = np.roll(C1, -d, axis=0)
    elif align == "position":
        d, _ = best_cyclic_shift_position(C0, C1)
        C1 = np.roll(C1, -d, axis=0)
    return C0, C1, notes


def run_bspline(src, tgt, *, degree, output, frames, times=None, samples, duration, solver, correspondence, align,
                select, subpath, report, quiet, animation=None):
    """Morph closed uniform B-splines through their control polygons (Lemma 8.1)."""
    from io_svg.pairing import pair_subpaths
    from io_svg.write_ext import Layer, bounding_box, layers_decimals, spline_d
    from morphcore.bspline import bezier_segments, check_monotone, subdivide_until_monotone
    from morphcore.morph import morph as morph_pair

    clock = {"start": time.perf_counter()}
    shape0 = _read(src, select, subpath)
    shape1 = _read(tgt, select, subpath)
    n0, n1 = shape0.source, shape1.source
    notes = [f"{n0}: {m}" for m in shape0.notes] + [f"{n1}: {m}" for m in shape1.notes]
    if samples is not None or correspondence != "arclength":
        notes.append("--bspline uses the paths' nodes as control points; --samples and --correspondence "
                     "do not apply")
    try:
        pairings = pair_subpaths(shape0.subpaths, shape1.subpaths, unpaired="refuse")
    except RegmorphError as exc:
        raise exc.with_source(n1)
    times = np.linspace(0.0, 1.0, frames) if times is None else np.asarray(times, dtype=np.float64)
    compound = len(pairings) > 1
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
        _check_frames(frames, len(res.P0), n0)
        try:
            m = morph_pair(res.P0, res.P1, times, solver=solver)
        except RegmorphError as exc:
            raise exc.with_source(n1)
        lemma = np.array([m.certificates.regular[f] and check_monotone(F, degree).ok
                          for f, F in enumerate(m.frames)])
        if not lemma.all():
            bad = int(np.flatnonzero(~lemma)[0])
            raise RegmorphError(f"the control polygon at t = {times[bad]:.4g} fails Lemma 8.1's condition; "
                                f"this is a bug, please report it", source=n1)
        results.append((label, C0, res, m, bezier_segments(m.frames, degree)))
    clock["read_sample"] = clock["morph"] = time.perf_counter()
    box = bounding_box(np.concatenate([seg.reshape(len(times), -1, 2) for *_, seg in results], axis=1))
    dec = layers_decimals(box)
    st = shape0.style
    style = {"fill": st.fill, "fill-rule": st.fill_rule}
    if st.stroke and st.stroke != "none":
        style.update({"stroke": st.stroke, "stroke-width": f"{st.stroke_width:g}"})
    ds = ["".join(spline_d(seg[f], dec) for *_, seg in results) for f in range(len(times))]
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
        } for label, C0, res, m, _ in results],
    }
    from morphcore.bspline import evaluate

    per = 8  # filmstrip outlines: the splines evaluated densely
    dense = [np.stack([evaluate(F, degree, per) for F in m.frames]) for _, _, _, m, _ in results]
    svals = [np.arange(d.shape[1]) / d.shape[1] for d in dense]
    _finish(output, [Layer(ds, style)], times, box, duration, report, data, clock, notes, quiet, animation,
            ([("", dense)], svals))


def _finish(output, layers, times, box, duration, report, data, clock, notes, quiet, animation=None,
            strip=None):
    """Print notes, write the animation (or frames), filmstrip and report, atomically together."""
    from io_svg.atomic import AtomicGroup, atomic_write
    from io_svg.write import DEFAULT_PRECISION
    from io_svg.write_ext import animated_layers_svg, static_layers_svg

    animation = animation or {}
    precision = animation.get("precision") or DEFAULT_PRECISION
    loop = animation.get("loop") or "repeat"
    if animation.get("easing") not in (None, "linear"):
        notes.append("--easing is not applied with --diagonal or --bspline; the animation runs at constant speed")
    if not quiet:
        for note in notes:
            click.echo(f"Note: {note}", err=True)
    with AtomicGroup() as group:
        if "%" in output:
            from .outputs import frame_names

            names = frame_names(output, len(times))
            if not all(name.lower().endswith(".svg") for name in names[:1]):
                raise UsageProblem("with --diagonal or --bspline, frames are written as .svg files", source=output)
            for f, name in enumerate(names):
                group.write(name, static_layers_svg(layers, f, box, precision=precision))
        else:
            if output != "-" and not output.lower().endswith(".svg"):
                raise UsageProblem("the output should be an .svg file, a frame pattern such as "
                                 "'frames/f_%04d.svg', or - (GIF and PNG output are not available with "
                                 "--diagonal or --bspline)", source=output)
            key_times = np.asarray(times, dtype=np.float64)
            if loop == "pingpong":  # there and back in one cycle
                layers = [type(layer)(layer.ds + layer.ds[-2::-1], layer.style) for layer in layers]
                key_times = np.concatenate([key_times / 2, 0.5 + (1.0 - key_times[-2::-1]) / 2])
                duration = 2 * duration
            atomic_write(output, animated_layers_svg(layers, key_times, box, duration=duration,
                                                     repeat="1" if loop == "once" else "indefinite",
                                                     precision=precision))
        clock["write"] = time.perf_counter()
        if animation.get("filmstrip") and strip is not None:
            from .outputs import write_filmstrip

            rows, svals = strip
            k = int(animation.get("filmstrip_frames") or 7)
            pick = np.unique(np.rint(np.linspace(0, len(times) - 1, min(k, len(times)))).astype(int))
            rows = [(label, [F[pick] for F in subs]) for label, subs in rows]
            write_filmstrip(animation["filmstrip"], rows, svals, np.asarray(times)[pick],
                            precision=animation.get("precision"), width=animation.get("width"))
        if report is not None:
            data["timings_s"] = {"read_and_sample": clock["read_sample"] - clock["start"],
                                 "morph": clock["morph"] - clock["read_sample"],
                                 "write": clock["write"] - clock["morph"]}
            atomic_write(report, json.dumps(data, indent=2) + "\n")
