"""Issue 16's bench sections: one batch against one process per pair, and start-up.

- :func:`batch_table`: N pairs of one-contour icons (tests/data/corpus and
  tests/data/icons, drawn with a fixed seed) morphed as N ``regmorph morph`` processes under
  ``make -j2`` and by ``regmorph batch -j2``, in chunks of 100 pairs with the two ways
  alternating (the same load for both); wall times and their ratio,
  CPU times (user + system of all the processes: what the other users of a
  shared machine do not change) and theirs, the jobs' own times, and a
  byte-for-byte comparison of every output (a pair that fails fails in both).
- :func:`import_table`: ``python -X importtime`` of one ``regmorph morph`` on
  two icons: the modules that cost most, by their own time and with what
  they import.
"""

from __future__ import annotations

import os
import random
import re
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from helpers import Table, fmt_time

ROOT = Path(__file__).resolve().parent.parent
PY = sys.executable
REGMORPH = str(Path(PY).parent / "regmorph")
#: The seed of the pair draw (the same pairs on every run).
SEED = 16
#: Options of every job, in both runs: the paper's morph (SPEC 2). The default
#: crossing-free search (--crossings avoid) costs 0.1-3 s on some pairs, work
#: that no batch can share; this table measures what a batch saves, start-up.
JOB_OPTIONS = ["-q", "--crossings", "allow"]

__all__ = ["icon_pairs", "batch_table", "import_table", "cli_env"]


def cli_env() -> dict:
    """The environment of a normal install: bytecode cached (outside the work tree)."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = str(Path(tempfile.gettempdir()) / "regmorph-bench-pycache")
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    return env


def icon_pairs(count: int, seed: int = SEED) -> list[tuple[Path, Path]]:
    """``count`` (source, target) pairs of distinct real one-contour icons, drawn with ``seed``.

    One closed, filled contour per icon: compound icons spend their time in the part
    matching and nesting checks (seconds per pair on this machine), and a stroked
    icon (lucide, tabler, ionicons outline) is morphed as the outline its stroke
    paints, a compound shape: neither is what this table measures (start-up
    against work).
    """
    from io_svg.read import read_shape

    files = sorted((ROOT / "tests" / "data" / "corpus").rglob("*.svg"))
    files += sorted((ROOT / "tests" / "data" / "icons").rglob("*.svg"))
    simple = []
    for f in files:
        try:
            shape = read_shape(str(f))
        except Exception:  # unreadable or open: not a candidate
            continue
        if len(shape.subpaths) == 1 and not any(layer.paint.strokes for layer in shape.layers):
            simple.append(f)
    rng = random.Random(seed)
    return [tuple(rng.sample(simple, 2)) for _ in range(count)]


MAKEFILE_RULE = "{out}:\n\t@$(R) morph {a} {b} -o $@ {opts} 2>/dev/null\n"
#: Pairs per chunk: the two ways alternate chunk by chunk, so that both see the same load.
CHUNK = 100


def batch_table(count: int, workers: int = 2, chunk: int = CHUNK, baseline: str | None = None) -> Table:
    """make -j{workers} of ``count`` morph processes against regmorph batch, and byte identity.

    The pairs are run in chunks of ``chunk``: each chunk once as ``make -j{workers}`` of
    one ``regmorph morph`` per pair and once as one ``regmorph batch -j{workers}``, the
    order alternating from chunk to chunk, and each way's wall and CPU times summed
    over the chunks. On a shared machine whose load changes over the minutes of a
    run, both ways see the same load. Each chunk's batch pays the batch's
    start-up again (once per chunk instead of once in all) and starts with empty
    per-file caches (io_svg/filecache.py): against the batch. Halfway through the
    chunks, one ``regmorph batch -j{workers}`` of all ``count`` pairs runs too (the
    issue's "one batch"): a row of its own.
    ``baseline``: another ``regmorph`` executable (an older tree's) whose batch runs
    in each chunk too, in turn with the others: a row of its own, its outputs
    compared with make's as well.
    """
    pairs = icon_pairs(count)
    env = cli_env()
    opts = " ".join(JOB_OPTIONS)
    names = [f"{k:04d}.svg" for k in range(count)]
    times = {way: [0.0, 0.0] for way in ("make", "batch", "baseline", "whole", "whole-baseline")}  # wall, CPU
    loads, stdout, summaries = [], [], []
    with tempfile.TemporaryDirectory(prefix="regmorph-batch-bench-") as tmp:
        tmp = Path(tmp)
        (tmp / "make").mkdir()
        (tmp / "batch").mkdir()
        (tmp / "baseline").mkdir()
        wholes = {"whole": REGMORPH, "whole-baseline": baseline} if baseline else {"whole": REGMORPH}
        for way in wholes:
            (tmp / way).mkdir()
            _write_jobs(tmp / f"{way}.txt", pairs, tmp / way, names, range(count), opts)
        halfway = (count + chunk - 1) // chunk // 2
        # Warm the bytecode cache and the file cache once, outside the timings.
        subprocess.run([REGMORPH, "morph", str(pairs[0][0]), str(pairs[0][1]), "-o",
                        str(tmp / "warm.svg"), *JOB_OPTIONS], env=env, capture_output=True, check=False)
        for c, lo in enumerate(range(0, count, chunk)):
            part = range(lo, min(lo + chunk, count))
            rules = [MAKEFILE_RULE.format(out=names[k], a=shlex.quote(str(pairs[k][0])),
                                          b=shlex.quote(str(pairs[k][1])), opts=opts) for k in part]
            (tmp / "make" / "Makefile").write_text(
                "all: " + " ".join(names[k] for k in part) + "\n\n" + "\n".join(rules))
            for way in ("batch", "baseline"):
                _write_jobs(tmp / f"{way}.txt", pairs, tmp / way, names, part, opts)
            runs = {
                "make": (["make", f"-j{workers}", "-k", "-s", f"R={REGMORPH}"], tmp / "make"),
                "batch": ([REGMORPH, "batch", str(tmp / "batch.txt"), "-j", str(workers)], tmp),
            }
            if baseline:
                runs["baseline"] = ([baseline, "batch", str(tmp / "baseline.txt"), "-j", str(workers)], tmp)
            loads.append(os.getloadavg()[0])
            if c == halfway:  # the one batch of every pair
                for way, exe in wholes.items():
                    c0, t0 = _children_cpu(), time.perf_counter()
                    subprocess.run([exe, "batch", str(tmp / f"{way}.txt"), "-j", str(workers)], cwd=tmp, env=env,
                                   capture_output=True, check=False)
                    times[way] = [time.perf_counter() - t0, _children_cpu() - c0]
            ways = list(runs)
            for way in ways[c % len(ways):] + ways[:c % len(ways)]:
                cmd, cwd = runs[way]
                c0, t0 = _children_cpu(), time.perf_counter()
                res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, check=False)
                times[way][0] += time.perf_counter() - t0
                times[way][1] += _children_cpu() - c0
                if way == "batch":  # the summaries and job times of this tree's batch
                    stdout.append(res.stdout)
                    summaries += res.stderr.strip().splitlines()[-1:]
        loads.append(os.getloadavg()[0])
        made, batched, base = (_written(tmp / way) for way in ("make", "batch", "baseline"))
        same = _same(tmp / "make", tmp / "batch", made & batched)
        same_base = _same(tmp / "make", tmp / "baseline", made & base)
        whole = {way: _written(tmp / way) for way in wholes}
        same_whole = {way: _same(tmp / "make", tmp / way, made & w) for way, w in whole.items()}
    t_make, (t_batch, c_batch) = times["make"][0], times["batch"]
    tab = Table(["run", "pairs", "wall", "per pair", "CPU", "CPU per pair", "written", "ratio (wall)",
                 "ratio (CPU)"])
    _row(tab, f"{count} x regmorph morph, make -j{workers}", count, times["make"], len(made))
    _row(tab, f"regmorph batch -j{workers}", count, times["batch"], len(batched), times["make"])
    if baseline:
        _row(tab, f"baseline: {baseline} batch -j{workers}", count, times["baseline"], len(base), times["make"])
    for way in wholes:
        who = "this tree" if way == "whole" else f"baseline {baseline}"
        _row(tab, f"one regmorph batch -j{workers} of all {count} ({who})", count, times[way], len(whole[way]),
             times["make"])
    verdict = "met" if t_make / t_batch >= 20 else "not met"
    t_whole = times["whole"][0]
    verdict_whole = "met" if t_make / t_whole >= 20 else "not met"
    failed = sum(int(m.group(1)) for m in (re.search(r"(\d+) failed", s) for s in summaries) if m)
    tab.note = (f"in {len(loads) - 1} chunks of {chunk} pairs, make and batch alternating first; load average "
                f"(1 min) during the run {min(loads):.1f} to {max(loads):.1f}, mean {sum(loads) / len(loads):.1f} "
                f"(2 cores)\n"
                f"byte-identical outputs: {same} of {len(made | batched)} written "
                f"({len(made ^ batched)} written by one way only; {count - len(made | batched)} pairs fail "
                f"in both, e.g. open paths or different turning numbers; batch: {failed} failed jobs); "
                f"target ratio >= 20x: {verdict} by the batches of 100, {verdict_whole} by the one batch "
                f"({t_make / t_whole:.1f}x; its outputs: {same_whole['whole']} of {len(made | whole['whole'])} "
                f"byte-identical to make's)\n"
                f"per job in the batch (its 'seconds'): {job_times(''.join(stdout))}"
                + (f"\nbaseline: {same_base} of {len(made | base)} byte-identical to make's; this batch "
                   f"against it: {times['baseline'][0] / t_batch:.2f}x the wall time, "
                   f"{times['baseline'][1] / c_batch:.2f}x the CPU" if baseline else ""))
    return tab


def _write_jobs(path: Path, pairs, folder: Path, names: list[str], ks, opts: str) -> None:
    """A job file of pairs ``ks``: a line each, source, target and output in ``folder``
    (shell-quoted), then ``opts``."""
    path.write_text("".join(" ".join(shlex.quote(str(x)) for x in (*pairs[k], folder / names[k])) + f" {opts}\n"
                            for k in ks))


def _written(folder: Path) -> set[str]:
    """The names of the SVG files in ``folder``."""
    return {p.name for p in folder.glob("*.svg")}


def _same(a: Path, b: Path, names) -> int:
    """How many of the files ``names`` are byte-identical in folders ``a`` and ``b``."""
    return sum((a / n).read_bytes() == (b / n).read_bytes() for n in names)


def _row(tab: Table, label: str, count: int, wall_cpu, written: int, against=None) -> None:
    """A row of the batch table: wall and CPU times (``wall_cpu``), in all and per pair, the
    outputs written, and the ratios of ``against``'s (make's) times to these ("1" without)."""
    t, c = wall_cpu
    ratios = ("1", "1") if against is None else (f"{against[0] / t:.1f}x faster", f"{against[1] / c:.1f}x less")
    tab.row(label, count, fmt_time(t), fmt_time(t / count), fmt_time(c), fmt_time(c / count), written, *ratios)


def _children_cpu() -> float:
    """User + system seconds of every finished child process (and theirs) so far."""
    import resource

    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def job_times(stdout: str) -> str:
    """Median, 90th percentile, largest and total of the jobs' own times (JSON lines)."""
    import json

    import numpy as np

    secs = np.array([json.loads(line)["seconds"] for line in stdout.splitlines() if line.strip()])
    if not len(secs):
        return "-"
    return (f"median {fmt_time(float(np.median(secs)))}, 90 % {fmt_time(float(np.percentile(secs, 90)))}, "
            f"largest {fmt_time(float(secs.max()))}, sum {fmt_time(float(secs.sum()))} over {len(secs)} jobs")


def import_table(top: int = 12) -> Table:
    """The costliest imports of one ``regmorph morph`` (python -X importtime)."""
    samples = ROOT / "samples"
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [PY, "-X", "importtime", "-c", "from regmorph_cli.main import main; main()", "morph",
               str(samples / "bootstrap-star-fill.svg"), str(samples / "bootstrap-pentagon-fill.svg"),
               "-o", str(Path(tmp) / "o.svg"), "-q"]
        env = cli_env()
        subprocess.run(cmd, env=env, capture_output=True, check=False)  # warm the caches
        out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False, cwd=ROOT)
    rows = []
    for line in out.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        _, self_us, cum_us, name = (part for part in [""] + line[len("import time:"):].split("|"))
        depth = (len(name) - len(name.lstrip())) // 2
        rows.append((int(self_us), int(cum_us), name.strip(), depth))
    total = sum(r[0] for r in rows)
    tab = Table(["module", "self", "with its imports", "imported by"])
    for self_us, cum_us, name, depth in sorted(rows, reverse=True)[:top]:
        tab.row(name, fmt_time(self_us * 1e-6), fmt_time(cum_us * 1e-6), "top level" if depth == 0 else f"depth {depth}")
    unused = ("scipy.optimize", "scipy.integrate", "scipy.spatial", "numpy.ma", "cvxpy", "PIL", "cairosvg",
              "svgwrite", "shapely", "importlib.metadata", "tinycss2", "urllib.request")
    heavy = [m for m in unused if any(r[2] == m for r in rows)]
    tab.note = (f"{len(rows)} modules, {fmt_time(total * 1e-6)} of import time in all; "
                f"imported but unused by a plain morph: {', '.join(heavy) if heavy else 'none of ' + ', '.join(unused)}")
    return tab


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description="make -j2 of regmorph morph processes against regmorph batch -j2")
    ap.add_argument("--pairs", type=int, default=200, help="icon pairs (default 200; make bench runs 1000)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--baseline", default=None, metavar="REGMORPH",
                    help="another tree's regmorph executable, whose batch runs side by side")
    a = ap.parse_args()
    table = batch_table(a.pairs, a.workers, baseline=a.baseline)
    print(table)
    print(table.note)
