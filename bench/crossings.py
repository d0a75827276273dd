"""Section 7 of ``make bench``: the crossing-free mode's cost per frame next to the plain morph's.

For the default (adaptive) sampling and n = 512 and 2000 uniform samples, T =
60 frames, on a pair whose plain morph does not cross itself (star ->
pentagon: the mode costs one detection pass and the width of a few frames)
and on one whose plain morph does (Adwaita undo -> redo: the mode searches
start shifts and automatic diagonals). Medians of a few runs.

Then the mode's share of typical icon morphs (:func:`icon_share_table`): pairs
of icons of one family from tests/data/icons, default sampling, T = 60: the
plain morph of every part of a job next to the mode's work on them.
"""

from __future__ import annotations

import random
import time
from pathlib import Path

import numpy as np

from helpers import Table, fmt_time, median_time

ROOT = Path(__file__).resolve().parent.parent
PAIRS = {
    "star -> pentagon": (ROOT / "samples" / "bootstrap-star-fill.svg", ROOT / "samples" / "bootstrap-pentagon-fill.svg"),
    "undo -> redo": (ROOT / "tests/data/icons/adwaita/actions-edit-undo-symbolic.svg",
                     ROOT / "tests/data/icons/adwaita/actions-edit-redo-symbolic.svg"),
}
#: Icon pairs per family of tests/data/icons for the share table, drawn with this seed.
ICON_PAIRS, ICON_SEED = 12, 15


def crossings_table(sizes=(None, 512, 2000), T: int = 60, repeats: int = 3) -> Table:
    from io_svg.inputs import prepare_inputs
    from morphcore.crossing_free import avoid_crossings, new_crossings
    from morphcore.intersections import self_intersections
    from morphcore.pipeline import morph

    tab = Table(["pair", "samples", "n", "T", "plain / frame", "detect / frame", "avoid / frame", "avoid / plain",
                 "method", "crossing frames plain -> avoid"])
    times = np.linspace(0.0, 1.0, T)
    for label, (a, b) in PAIRS.items():
        for samples in sizes:
            pair = prepare_inputs(a, b, samples=samples).pairs[0]
            P0, P1 = pair.P0, pair.P1
            plain = median_time(lambda: morph(P0, P1, times), repeats)
            m = morph(P0, P1, times)
            ends = int(self_intersections(np.stack([m.setup.P0, m.setup.P1])).max())
            detect = median_time(lambda: new_crossings(m.frames, ends), repeats)
            avoid = median_time(lambda: avoid_crossings(P0, P1, times), 1 if label != "star -> pentagon" else repeats)
            _, rep = avoid_crossings(P0, P1, times)
            tab.row(label, "default" if samples is None else samples, len(P0), T, fmt_time(plain / T),
                    fmt_time(detect / T), fmt_time(avoid / T), f"{avoid / plain:.2f}x", rep.method,
                    f"{rep.plain_frames} -> {len(rep.frames)}")
    return tab


def _icon_jobs(T):
    from io_svg.inputs import prepare_inputs
    from morphcore.errors import RegmorphError

    rng = random.Random(ICON_SEED)
    jobs = []
    for family in sorted(p for p in (ROOT / "tests/data/icons").iterdir() if p.is_dir()):
        files = sorted(family.glob("*.svg"))
        got = 0
        for _ in range(20 * ICON_PAIRS):
            if got == ICON_PAIRS:
                break
            a, b = rng.sample(files, 2)
            try:
                inputs = prepare_inputs(a, b)
            except RegmorphError:
                continue
            jobs.append([(p.P0, p.P1) for p in inputs.pairs])
            got += 1
    return jobs


def icon_share_table(T: int = 60, repeats: int = 3) -> Table:
    """The mode's work on typical icon jobs next to their plain morphs (best of ``repeats``)."""
    from morphcore.crossing_free import avoid_crossings
    from morphcore.errors import RegmorphError
    from morphcore.pipeline import morph

    times = np.linspace(0.0, 1.0, T)
    jobs, plains = [], []
    for job in _icon_jobs(T):
        try:
            plains.append([morph(P0, P1, times) for P0, P1 in job])
        except RegmorphError:
            continue
        jobs.append(job)
    parts = [(P0, P1, m) for job, ms in zip(jobs, plains) for (P0, P1), m in zip(job, ms)]

    def best(fn):
        out = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
        return min(out)

    reps = [avoid_crossings(P0, P1, times, first=m)[1] for P0, P1, m in parts]
    quiet = [k for k, r in enumerate(reps) if not r.tried]  # nothing crossed or thinned: the check only
    t_plain = best(lambda: [morph(P0, P1, times) for P0, P1, _ in parts])
    t_all = best(lambda: [avoid_crossings(P0, P1, times, first=m) for P0, P1, m in parts])
    t_check = best(lambda: [avoid_crossings(parts[k][0], parts[k][1], times, first=parts[k][2]) for k in quiet])
    t_plain_quiet = best(lambda: [morph(parts[k][0], parts[k][1], times) for k in quiet])
    J = len(jobs)
    tab = Table(["jobs", "parts", "parts searched", "mean n", "plain morph / job", "mode / job",
                 "mode / plain", "check / plain (parts not searched)"])
    tab.row(J, len(parts), len(parts) - len(quiet), f"{np.mean([len(p[0]) for p in parts]):.0f}",
            fmt_time(t_plain / J), fmt_time(t_all / J), f"{t_all / t_plain:.2f}x", f"{t_check / t_plain_quiet:.2f}x")
    return tab


#: Seed of :func:`default_cost_table`'s draw of icon pairs (the pairs of docs/crossings.md's Cost).
PAIR_SEED = 1616


def filled_icon_pairs(one: int, compound: int, seed: int = PAIR_SEED):
    """``one`` pairs of filled one-contour icons and ``compound`` pairs of filled compound
    ones (several subpaths), from tests/data/corpus and tests/data/icons, drawn with ``seed``."""
    from io_svg.read import read_shape

    files = sorted((ROOT / "tests/data/corpus").rglob("*.svg")) + sorted((ROOT / "tests/data/icons").rglob("*.svg"))
    single, several = [], []
    for f in files:
        try:
            shape = read_shape(str(f))
        except Exception:  # unreadable or open: not a candidate
            continue
        if any(layer.paint.strokes for layer in shape.layers):
            continue
        (single if len(shape.subpaths) == 1 else several).append(f)
    rng = random.Random(seed)
    return ([("one contour", *rng.sample(single, 2)) for _ in range(one)]
            + [("compound", *rng.sample(several, 2)) for _ in range(compound)])


def default_cost_table(one: int = 80, compound: int = 20, seed: int = PAIR_SEED) -> Table:
    """CPU time of one ``regmorph morph`` job (the batch's in-process entry,
    :func:`regmorph_cli.batch.run_job`) with the defaults (``--crossings avoid``)
    against ``--crossings allow``, per pair, the two interleaved pair by pair."""
    import tempfile

    import regmorph_cli.batch as batch

    for name in batch.PRELOAD:  # as a batch worker has them
        __import__(name)
    pairs = filled_icon_pairs(one, compound, seed)
    cpu = {"avoid": [], "allow": []}
    with tempfile.TemporaryDirectory(prefix="regmorph-crossings-bench-") as tmp:
        out = str(Path(tmp) / "o.svg")
        batch.run_job([str(pairs[0][1]), str(pairs[0][2]), "-o", out, "-q"])  # warm
        for k, (_, a, b) in enumerate(pairs):
            for mode in (("avoid", "allow") if k % 2 == 0 else ("allow", "avoid")):
                t0 = time.process_time()
                batch.run_job([str(a), str(b), "-o", out, "-q"] + (["--crossings", "allow"] if mode == "allow" else []))
                cpu[mode].append(time.process_time() - t0)
    tab = Table(["pairs", "n", "avoid: median", "allow: median", "avoid: total", "allow: total", "avoid / allow (totals)"])
    kinds = [kind for kind, *_ in pairs]
    for kind in ("one contour", "compound", "all"):
        sel = [k for k, x in enumerate(kinds) if kind in ("all", x)]
        if not sel:
            continue
        av, al = (np.array([cpu[m][k] for k in sel]) for m in ("avoid", "allow"))
        tab.row(kind, len(sel), fmt_time(float(np.median(av))), fmt_time(float(np.median(al))),
                fmt_time(float(av.sum())), fmt_time(float(al.sum())), f"{av.sum() / al.sum():.2f}x")
    return tab
