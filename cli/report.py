"""The JSON report of ``regmorph morph --report FILE``.

Every field is documented in ``docs/report.md``; ``tests/cli/test_outputs.py``
reads the field list from that file and checks a real report against it, so
the two cannot drift apart. The report is deterministic except for the
``timings_s`` object (wall-clock seconds), the only place timings appear.
"""

from __future__ import annotations

import hashlib
import os

__all__ = ["REPORT_VERSION", "build_report", "input_info", "timings"]

#: Bumped when a field changes meaning or disappears (adding fields keeps it).
REPORT_VERSION = 1


def input_info(name: str, src, shape) -> dict:
    """``inputs.source`` / ``inputs.target``: file name, size, SHA-256, what was read."""
    data = None
    if isinstance(src, tuple):  # ("<stdin>", bytes)
        data = src[1]
    elif isinstance(src, (str, os.PathLike)):
        try:
            with open(src, "rb") as fh:
                data = fh.read()
        except OSError:
            data = None
    element = getattr(shape, "id", None)
    return {
        "file": name,
        "bytes": None if data is None else len(data),
        "sha256": None if data is None else hashlib.sha256(data).hexdigest(),
        "element_id": element,
        "element": getattr(shape, "element", None),
        "subpaths": len(shape.subpaths),
    }


def build_report(inputs, results, times, *, solver, clock, output, options=None, sources=None,
                 samples_used=None, parts=None) -> dict:
    """The report as a JSON-ready dict.

    Parameters
    ----------
    inputs : io_svg.MorphInputs
    results : list of morphcore.Morph, one per pair of ``inputs``
    times : (T,) array of the morph times of the written frames
    solver : str
    clock : dict of ``time.perf_counter()`` readings: start, read_sample, morph, write
        (and optionally filmstrip)
    output : str
        The ``-o`` argument.
    options : dict, optional
        The animation options as resolved (frames, duration, fps, easing, ...).
    sources : (source, target), optional
        What ``regmorph_cli.common.read_input`` returned for each input (path or
        ``(name, bytes)``), for sizes and hashes.
    samples_used : int, optional
        Uniform samples per subpath actually used.
    parts : regmorph_cli.parts.PartsCheck, optional
        The nesting check and the count of frames with new self-crossings
        (their fields are null when not given: not checked).
    """
    pairs = []
    for pair, m in zip(inputs.pairs, results):
        cert = m.certificates
        setup = m.setup
        iters = [int(i) for i in m.iterations]
        pairs.append({
            "label": pair.label,
            "kind": pair.kind,
            "source_subpath": pair.source_index,
            "target_subpath": pair.target_index,
            "vertices": int(setup.n),
            "start_shift": float(pair.shift),
            "target_reversed": bool(pair.reversed),
            "parent": getattr(pair, "parent", None),
            "seed": None if pair.point is None else [float(v) for v in pair.point],
            "k": int(setup.k),
            "turning_number": int(setup.tau),
            "turning_number_target": int(setup.tau1),
            "flips": [_plain(f) for f in setup.flips],
            "iterations": iters,
            "iterations_total": int(sum(iters)),
            "iterations_max": int(max(iters)) if iters else 0,
            "certificates": [dict(t=float(t), **cert.frame(f)) for f, t in enumerate(times)],
            "min_edge_ratio": float(cert.min_edge.min()),
            "max_abs_turn": float(cert.max_turn.max()),
            "max_closure_error": float(cert.closure.max()),
            "all_regular": cert.all_regular,
            "fallback": [_plain(dict(rec)) for rec in getattr(m, "fallback", ())],
            "layer": int(getattr(pair, "layer", 0)),
            "crossings": _crossings(m, times),
        })
    src = sources or (inputs.source_name, inputs.target_name)
    report = {
        "report_version": REPORT_VERSION,
        "regmorph_version": _version(),
        "command": "morph",
        "source": inputs.source_name,
        "target": inputs.target_name,
        "output": output,
        "inputs": {
            "source": input_info(inputs.source_name, src[0], inputs.source_shape),
            "target": input_info(inputs.target_name, src[1], inputs.target_shape),
        },
        "sampling": {
            "samples": samples_used,
            "vertices": [int(m.setup.n) for m in results],
        },
        "fit": inputs.fit.as_report() if getattr(inputs, "fit", None) is not None else None,
        "layers": [_layer(layer) for layer in getattr(inputs, "layers", [])],
        "correspondence": inputs.correspondence,
        "align": inputs.align,
        "solver": solver,
        "frames": len(times),
        "animation": dict(options or {}),
        "times": [float(t) for t in times],
        "turning_numbers": {
            "source": [int(m.setup.tau) for m in results],
            "target": [int(m.setup.tau1) for m in results],
        },
        "all_regular": all(m.certificates.all_regular for m in results),
        **_parts(parts, times),
        "pairs": pairs,
        "timings_s": timings(clock),
    }
    return report


def _layer(layer) -> dict:
    """``layers[]``: one output path, its paints at both ends and its pairs."""
    return {
        "kind": layer.kind,
        "source_layer": layer.source_layer,
        "target_layer": layer.target_layer,
        "paint_source": layer.paint0.attributes(),
        "paint_target": layer.paint1.attributes(),
        "pairs": list(layer.pairs),
        "strokes": getattr(layer, "strokes", "none"),
    }
def _crossings(m, times) -> dict:
    """Self-crossings and narrowest widths of a pair's frames (docs/crossings.md)."""
    import numpy as np

    if len(m.frames) != len(times):  # a streamed job keeps only its first frame
        return {"mode": "not checked: streamed job (frames are not held in memory)"}
    from morphcore.crossing_free import new_crossings
    from morphcore.intersections import self_intersections
    from morphcore.width import width_ratio

    rep = getattr(m, "crossings", None)
    out = {"mode": "avoid" if rep is not None else "allow"}
    if rep is not None:
        out.update(rep.to_dict())
    else:
        ends = int(max(self_intersections(m.frames[0])[0], self_intersections(m.frames[-1])[0]))
        out["frames_with_new_crossings"] = [int(f) for f in np.flatnonzero(new_crossings(m.frames, ends))]
    ratio = width_ratio(m.frames, times)
    out["narrowest_width_ratio"] = [round(float(r), 6) for r in ratio]
    out["min_narrowest_width_ratio"] = float(ratio.min())
    return out


def _parts(parts, times) -> dict:
    if parts is not None:
        return parts.as_report(times)
    return {"nesting_ok": None, "nesting_failed_frames": None, "nesting_failed_times": None,
            "nesting_adjusted_frames": None, "frames_with_new_self_crossings": None,
            "new_self_crossing_frames": None}


def timings(clock: dict) -> dict:
    """``timings_s``: seconds per stage from the clock's readings (the report's only nondeterminism)."""
    out = {
        "read_and_sample": clock["read_sample"] - clock["start"],
        "morph": clock["morph"] - clock["read_sample"],
        "write": clock["write"] - clock["morph"],
    }
    if "filmstrip" in clock:
        out["filmstrip"] = clock["filmstrip"] - clock["write"]
    out["total"] = max(clock.values()) - clock["start"]
    return {k: round(float(v), 6) for k, v in out.items()}


def _plain(value):
    """numpy scalars/arrays and tuples inside ``setup.flips`` as JSON-ready values."""
    import numpy as np

    from dataclasses import asdict, is_dataclass

    if is_dataclass(value):  # morphcore.flips.Flip
        value = asdict(value)
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def _version() -> str:
    from . import __version__

    return __version__
