"""Adaptive sampling against the frames' cost (issue 13): ``make bench``, or on its own.

Two tables.

``sampling_table``: a few real icons (tests/data/icons: MDI, Font Awesome,
Material, Adwaita) and glyphs (samples/: DejaVu), each morphed into another of
its family: vertices and time of sampling both drawings adaptively (the
default: each polygon within 1/1600 of the drawing's size of its curve, exact
turning numbers and corner signs kept) and with ``--samples 400`` (the fixed
count that was the default before), next to the time of closing all 60 frames
of the default morph (Newton, morphcore.closing) and of the whole 60-frame
morph (closing, placement, certificates).

``corpus_table``: every file of ../shared/corpus and tests/data/icons, each
morphed (``prepare_inputs`` with the defaults) into the next file of its family:
the vertices over both drawings, the sampling time (the calls of
``io_svg.sample.sample_pair`` that ``prepare_inputs`` makes: curves, exact
turning numbers, start-point alignment, refinement; reading and pairing are
not sampling) and the closing of all 60 frames of the same pairs, side by side,
per family, with the worst entries named. ``--baseline DIR`` runs the io_svg
of another checkout (e.g. a ``git worktree`` of main) in the same run,
interleaved, checks that it gives the same vertices and reports its time too.

Sampling time is the median over repeats of the sum over a job's calls.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from helpers import Table, fmt_time, median_time  # noqa: E402

ICONS = ROOT / "tests" / "data" / "icons"
SAMPLES = ROOT / "samples"
CORPUS = ROOT.parent / "shared" / "corpus"
if not CORPUS.is_dir():  # a worktree under /work/wt: the shared corpus is /work/shared/corpus
    CORPUS = ROOT.parents[1] / "shared" / "corpus"
FRAMES = 60
#: name, source, target.
PAIRS = [
    ("mdi bell -> bell-off", ICONS / "mdi" / "bell.svg", ICONS / "mdi" / "bell-off.svg"),
    ("mdi battery-20 -> 80", ICONS / "mdi" / "battery-20.svg", ICONS / "mdi" / "battery-80.svg"),
    ("fa bell -> cloud", ICONS / "fontawesome" / "regular-bell.svg", ICONS / "fontawesome" / "regular-cloud.svg"),
    ("fa chess-rook -> eye-slash", ICONS / "fontawesome" / "regular-chess-rook.svg",
     ICONS / "fontawesome" / "regular-eye-slash.svg"),
    ("adwaita bookmark -> undo", ICONS / "adwaita" / "actions-bookmark-new-symbolic.svg",
     ICONS / "adwaita" / "actions-edit-undo-symbolic.svg"),
    ("glyph S sans -> serif", SAMPLES / "dejavusans-S.svg", SAMPLES / "dejavuserif-S.svg"),
    ("glyph a sans -> serif", SAMPLES / "glyph-dejavusans-a.svg", SAMPLES / "glyph-dejavuserif-a.svg"),
    ("glyph a bold -> mono", SAMPLES / "glyph-dejavusans-bold-a.svg", SAMPLES / "glyph-dejavusansmono-a.svg"),
]


def _material_pair():
    """Two Material icons (the family's files differ between checkouts: the first two, sorted)."""
    files = sorted((ICONS / "material").glob("*.svg"))[:2]
    return [(f"material {files[0].stem} -> {files[1].stem}", *files)] if len(files) == 2 else []


class _Sampling:
    """Times the sampling calls that ``io_svg.inputs.prepare_inputs`` makes (``sample_pairs``,
    one call per layer, or ``sample_pair``, one per pair, in checkouts before it)."""

    NAMES = ("sample_pairs", "sample_pair")

    def __init__(self, inputs) -> None:
        self.inputs = inputs
        self.real = {n: getattr(inputs, n) for n in self.NAMES if hasattr(inputs, n)}
        self.spent = 0.0

    def __enter__(self):
        def timer(real):
            def timed(*args, **kwargs):
                t0 = time.perf_counter()
                try:
                    return real(*args, **kwargs)
                finally:
                    self.spent += time.perf_counter() - t0
            return timed

        for n, real in self.real.items():
            setattr(self.inputs, n, timer(real))
        return self

    def __exit__(self, *exc) -> None:
        for n, real in self.real.items():
            setattr(self.inputs, n, real)

    def run(self, a: bytes, b: bytes):
        """(prepare_inputs(a, b), seconds spent sampling)."""
        self.spent = 0.0
        with self:
            out = self.inputs.prepare_inputs(a, b)
        return out, self.spent


def _load_baseline(checkout: Path):
    """``io_svg.inputs`` of another checkout, imported as the package ``io_svg_baseline``
    (its modules import each other relatively; morphcore is this checkout's)."""
    name = "io_svg_baseline"
    spec = importlib.util.spec_from_file_location(name, checkout / "io_svg" / "__init__.py",
                                                  submodule_search_locations=[str(checkout / "io_svg")])
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return importlib.import_module(f"{name}.inputs")


def sampling_table(repeats: int = 3) -> Table:
    from io_svg import inputs
    from io_svg.read import read_shape
    from morphcore.closing import close_interpolated
    from morphcore.ideal import prepare
    from regmorph_cli.morph import run_pairs

    times = np.linspace(0.0, 1.0, FRAMES)
    tab = Table(["pair", "subpaths", "vertices adaptive", "vertices 400", "sample adaptive", "sample 400",
                 f"close {FRAMES} frames", f"morph {FRAMES} frames", "sample / close"])
    timer = _Sampling(inputs)
    for name, src, tgt in PAIRS[:5] + _material_pair() + PAIRS[5:]:
        a, b = src.read_bytes(), tgt.read_bytes()
        t_read = median_time(lambda: (read_shape(a), read_shape(b)), repeats)
        t_adapt = float(np.median([timer.run(a, b)[1] for _ in range(repeats)]))
        t_fixed = median_time(lambda: inputs.prepare_inputs(a, b, samples=400), repeats) - t_read
        adaptive = inputs.prepare_inputs(a, b)
        fixed = inputs.prepare_inputs(a, b, samples=400)
        setups = [prepare(p.P0, p.P1) for p in adaptive.pairs]
        t_close = median_time(lambda: [close_interpolated(s.L0, s.L1, s.phi0, s.phi1, times) for s in setups],
                              repeats)
        t0 = time.perf_counter()
        run_pairs(adaptive, times)
        t_morph = time.perf_counter() - t0
        tab.row(name, len(adaptive.pairs), sum(len(p.P0) for p in adaptive.pairs),
                sum(len(p.P0) for p in fixed.pairs), fmt_time(t_adapt), fmt_time(max(t_fixed, 0.0)),
                fmt_time(t_close), fmt_time(t_morph), f"{t_adapt / t_close:.2f}")
    tab.note = ("sample adaptive: the sample_pair calls of prepare_inputs; sample 400: prepare_inputs "
                "less reading both files (pairing included)")
    return tab


def corpus_jobs(step: int = 1) -> list[tuple[str, Path, Path]]:
    """(family, source, target): every ``step``-th file of each family, into the next file."""
    jobs = []
    families = sorted(p for p in CORPUS.iterdir() if p.is_dir()) if CORPUS.is_dir() else []
    families += sorted(p for p in ICONS.iterdir() if p.is_dir())
    for fam in families:
        files = sorted(fam.glob("*.svg"))
        label = ("corpus/" if fam.parent == CORPUS else "icons/") + fam.name
        jobs += [(label, files[i], files[(i + 1) % len(files)]) for i in range(0, len(files), step)]
    return jobs


def corpus_table(repeats: int = 3, step: int = 1, baseline: Path | None = None, worst: int = 8):
    """Per family: jobs, vertices, sampling and closing of 60 frames, their ratio; the worst jobs.

    Returns (family table, worst-jobs table, summary line).
    """
    from io_svg import inputs
    from morphcore.closing import close_interpolated
    from morphcore.errors import RegmorphError
    from morphcore.ideal import prepare

    times = np.linspace(0.0, 1.0, FRAMES)
    timer = _Sampling(inputs)
    base = _Sampling(_load_baseline(baseline)) if baseline is not None else None
    rows = []  # family, job, vertices, sample, close, baseline sample, same vertices
    refused = 0
    for fam, src, tgt in corpus_jobs(step):
        a, b = src.read_bytes(), tgt.read_bytes()
        try:
            got, _ = timer.run(a, b)
            setups = [prepare(p.P0, p.P1) for p in got.pairs]
        except RegmorphError:
            refused += 1  # e.g. turning numbers that differ: no default morph to compare with
            continue
        t_new, t_old = [], []
        for _ in range(repeats):  # interleaved, so that load changes hit both alike
            t_new.append(timer.run(a, b)[1])
            if base is not None:
                t_old.append(base.run(a, b)[1])
        same, old_vertices = None, 0
        if base is not None:
            old, _ = base.run(a, b)
            same = len(old.pairs) == len(got.pairs) and all(
                np.array_equal(p.P0, q.P0) and np.array_equal(p.P1, q.P1) for p, q in zip(old.pairs, got.pairs))
            old_vertices = sum(len(p.P0) for p in old.pairs)
        t_close = median_time(lambda: [close_interpolated(s.L0, s.L1, s.phi0, s.phi1, times) for s in setups],
                              repeats)
        rows.append((fam, f"{src.stem} -> {tgt.stem}", sum(len(p.P0) for p in got.pairs),
                     float(np.median(t_new)), t_close, float(np.median(t_old)) if t_old else float("nan"), same,
                     old_vertices))
    head = ["family", "jobs", "vertices median", "vertices max", "sample median", f"close {FRAMES} median",
            "sample / close median", "max", "jobs > 1"]
    if base is not None:
        head += ["baseline / close median", "max", "jobs > 1", "same vertices"]
    fams = Table(head)
    for fam in dict.fromkeys(r[0] for r in rows):
        rs = [r for r in rows if r[0] == fam]
        ratio = np.array([r[3] / r[4] for r in rs])
        cells = [fam, len(rs), int(np.median([r[2] for r in rs])), max(r[2] for r in rs),
                 fmt_time(float(np.median([r[3] for r in rs]))), fmt_time(float(np.median([r[4] for r in rs]))),
                 f"{np.median(ratio):.2f}", f"{ratio.max():.2f}", int((ratio > 1).sum())]
        if base is not None:
            old = np.array([r[5] / r[4] for r in rs])
            cells += [f"{np.median(old):.2f}", f"{old.max():.2f}", int((old > 1).sum()), sum(bool(r[6]) for r in rs)]
        fams.row(*cells)
    bad = sorted(rows, key=lambda r: -r[3] / r[4])[:worst]
    tail = Table(["worst jobs", "family", "vertices", "sample", f"close {FRAMES}", "sample / close"]
                 + (["baseline sample"] if base is not None else []))
    for r in bad:
        tail.row(r[1], r[0], r[2], fmt_time(r[3]), fmt_time(r[4]), f"{r[3] / r[4]:.2f}",
                 *([fmt_time(r[5])] if base is not None else []))
    ratio = np.array([r[3] / r[4] for r in rows])
    line = (f"{len(rows)} jobs ({refused} refused by the default morph, not counted): sampling <= closing {FRAMES} "
            f"frames in {int((ratio <= 1).sum())}, median ratio {np.median(ratio):.2f}; vertices {sum(r[2] for r in rows)} "
            f"(median {int(np.median([r[2] for r in rows]))})")
    if base is not None:
        old = np.array([r[5] / r[4] for r in rows])
        line += (f"; baseline median ratio {np.median(old):.2f}, speed-up median "
                 f"{np.median(old / ratio):.2f}x; same vertices in {sum(bool(r[6]) for r in rows)} of {len(rows)}; "
                 f"baseline vertices {sum(r[7] for r in rows)} (median {int(np.median([r[7] for r in rows]))}), "
                 f"jobs with more {sum(r[2] > r[7] for r in rows)}, fewer {sum(r[2] < r[7] for r in rows)}")
    return fams, tail, line


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, help="a checkout whose io_svg runs alongside (e.g. a worktree of main)")
    ap.add_argument("--step", type=int, default=1, help="every STEP-th file of each family")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    fams, tail, line = corpus_table(args.repeats, args.step, args.baseline)
    print(fams)
    print(tail)
    print(line)


if __name__ == "__main__":
    main()
