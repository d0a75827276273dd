"""regmorph benchmarks (SPEC 9, issues 2 and 8): ``make bench``.

Prints, measured side by side in one run on this machine:

1. closing: Newton vs cvxpy + ECOS per frame at n = 500, 2000, 10000 (ECOS
   builds its problem per frame, as the paper does with YALMIP), their ratio
   and the largest relative difference of the solutions;
2. stages of the pipeline (read, sample, align, close, place, certify, write) for
   n = 512, 2012, 10012 and 100 000 vertices and T = 100 frames, medians over
   interleaved repeats, with the ratio of ECOS's closing time to Newton's;
3. the Newton iterations that warm starts save;
4. linear growth: time per frame and vertex across n and T;
5. peak memory of a streamed T = 1000, n = 100 000 morph (in a subprocess);
6. the CLI's wall time on two sample icons next to the bare import time of
   its dependencies;
7. the crossing-free mode's cost per frame next to the plain morph's, at
   n = 512 and 2000 (bench/crossings.py);
8. the costliest imports of one morph (python -X importtime, bench/batchbench.py);
9. a batch of 1,000 icon pairs: 1,000 morph processes under make -j2 against
   one regmorph batch -j2, and whether every output is byte-identical;
11. the limits table (bench/limits.py, issue 17): every command at the
    largest input each limit allows, with its time and peak memory.
12. tree matching of compound shapes with 300 and 1,000 parts (the subpath limit; bench/pairing.py);
13. sampling (issue 13, bench/sampling.py): adaptive sampling's time and vertex counts
    against the old fixed 400 samples and against closing the 60 frames of the morph,
    on a few pairs and (13b) per family over the whole corpus;
14. output size (issue 13, bench/output_size.py): the default animated SVG of every
    bundled sample pair against its size before issue 13, and its fidelity (IoU);
15. before/after issue 14 (bench/before_after.py): plain, flips, network, B-spline,
    blend and CLI workloads on the code before the redesign and on this tree,
    interleaved in one run, with the ratios.

Timings are medians of several runs (the machine is shared; single runs are
noisy). Nothing here is a test: no timing is asserted. Run ``--quick`` for a
smaller, faster pass.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from helpers import Table, median_time, fmt_time  # noqa: E402

SOURCE = ROOT / "samples" / "bootstrap-star-fill.svg"
TARGET = ROOT / "samples" / "bootstrap-pentagon-fill.svg"
PY = sys.executable


# --------------------------------------------------------------------------- inputs


def pair_at(n: int):
    """The star -> pentagon pair sampled with about n vertices, and its setup."""
    from io_svg.read import read_shape
    from io_svg.sample import sample_pair
    from morphcore.ideal import prepare

    s0, s1 = read_shape(str(SOURCE)), read_shape(str(TARGET))
    smp = sample_pair(s0.subpaths[0], s1.subpaths[0], samples=n)
    return smp, prepare(smp.P0, smp.P1)


def ecos_frames(setup, times):
    """ECOS solutions (problem built per frame) and the median seconds per frame."""
    from morphcore.ideal import ideal_curve
    from morphcore.reference import ecos_close

    sols, secs = [], []
    for t in times:
        a, phi = ideal_curve(setup, t)
        a = a / a.sum()
        t0 = time.perf_counter()
        sols.append(ecos_close(a, phi))
        secs.append(time.perf_counter() - t0)
    return np.array(sols), float(np.median(secs))


def newton_close_at(setup, times, warm_start=True):
    from morphcore.closing import close_interpolated

    return close_interpolated(setup.L0, setup.L1, setup.phi0, setup.phi1, np.asarray(times),
                              warm_start=warm_start)


# --------------------------------------------------------------------------- 1. closing


def closing_table(sizes, T, repeats, ecos_counts, cache):
    """Issue 2's table: per-frame closing, Newton vs ECOS."""
    import cvxpy  # noqa: F401  (import time is not ECOS's solve time)

    tab = Table(["n", "Newton / frame", "iters", "ECOS / frame", "ECOS frames", "ratio",
                 "max rel diff"])
    times = np.linspace(0.0, 1.0, T)
    for n in sizes:
        smp, setup = pair_at(n)
        newton = median_time(lambda: newton_close_at(setup, times), repeats) / T
        res = newton_close_at(setup, times)
        k = ecos_counts[n]
        # ECOS at interior frames of the same morph; Newton's lengths at those frames.
        pick = np.linspace(0, T - 1, k + 2)[1:-1].round().astype(int)
        ecos_newton_warmup(setup)
        L_ecos, ecos = ecos_frames(setup, times[pick])
        L_newton = res.lengths[pick]
        diff = float(np.max(np.abs(L_newton - L_ecos) / np.abs(L_ecos)))
        cache[setup.n] = dict(newton=newton, ecos=ecos)
        tab.row(setup.n, fmt_time(newton), f"{res.iterations.mean():.2f}", fmt_time(ecos), k,
                f"{ecos / newton:,.0f}x", f"{diff:.1e}")
    return tab


#: What the ECOS column solves (morphcore.reference), stated with every run.
ECOS_FORMULATION = """\
ECOS formulation (morphcore/reference.py, the fastest cvxpy + ECOS one we know): the SOCP (5.2)
in the ratio x = L / L-bar, as deviations y = x - 1 and zeta = eta - 1 (both near 0), every
coefficient of order one (w = n L-bar), built anew for each frame:
    minimise   1/2 sum_j w_j (y_j^2 + y_j + zeta_j)
    subject to (1 + y_j)(1 + zeta_j) >= 1   (rotated cone, as an SOC)
               sum_j w_j (1 + y_j) e^{i phi_j} = 0,  sum_j w_j y_j = 0
ECOS tolerances 1e-10 (abs, rel, feas), at most 200 iterations; times are cvxpy's whole
solve() per frame (canonicalisation + ECOS), after a warm-up solve.
"""


def ecos_newton_warmup(setup):
    """One small ECOS solve so that cvxpy's first-call costs are not counted."""
    from morphcore.reference import ecos_close

    n = 64
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ecos_close(np.full(n, 1.0 / n), phi)


# --------------------------------------------------------------------------- 2. stages

#: Sizes of the stage table (issue 16: n = 512, 2012, 10012; and 100 000 without --quick).
STAGE_SIZES = (512, 2012, 10012)


def pair_with_n(n: int):
    """``(samples, sampled pair, setup)``: the star -> pentagon pair with exactly n vertices
    where the sampler allows it (it adds the corners to the samples asked for)."""
    samples = n
    for _ in range(4):
        smp, setup = pair_at(samples)
        if setup.n == n:
            break
        samples -= setup.n - n
    return samples, smp, setup


def interleaved_medians(fns: dict, repeats: int) -> dict:
    """Median seconds of each of ``fns`` (name -> callable) with the calls interleaved, so
    that the load of a shared machine falls on all of them alike (one warm-up call each)."""
    for fn in fns.values():
        fn()
    secs = {name: [] for name in fns}
    for _ in range(max(1, repeats)):
        for name, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            secs[name].append(time.perf_counter() - t0)
    return {name: float(np.median(v)) for name, v in secs.items()}


def stage_table(sizes, T, repeats, ecos_cache, quick):
    """Issues 8 and 16's stage table: median seconds per stage (per frame where it says so).

    The per-frame stages (close, close + place + certify, certify alone, write, and the
    writer's rounding check alone) are timed interleaved, repeat by repeat."""
    from io_svg.read import read_shape
    from io_svg.sample import sample_pair, uniform_polygon, Curve
    from io_svg.write import ShapeFrames, animated_svg, safe_decimals, units, view_box
    from morphcore.align import best_cyclic_shift
    from morphcore.frames import solve_frames
    from morphcore.polygon import edge_angles, turning_number

    from morphcore.certificate import certify
    from morphcore.ideal import expected_turning_numbers
    from morphcore.tolerances import CLOSING_CHUNK_VALUES

    tab = Table(["n", "read", "sample", "align", "close/frame", "place/frame", "cert/frame", "write/frame",
                 "of which check", "frame total", "(place+cert+write)/close", "ECOS/frame", "ECOS/close",
                 "ECOS/frame total"])
    tab.verdicts = []
    times = np.linspace(0.0, 1.0, T)
    for n in sizes:
        reps = repeats if n < 50_000 else max(1, repeats // 2)
        t_read = median_time(lambda: (read_shape(str(SOURCE)), read_shape(str(TARGET))), reps)
        s0, s1 = read_shape(str(SOURCE)), read_shape(str(TARGET))
        p0, p1 = s0.subpaths[0], s1.subpaths[0]
        samples, smp, setup = pair_with_n(n)
        t_sample = median_time(lambda: sample_pair(p0, p1, samples=samples, align="none"), reps)

        def align():
            c0, c1 = Curve(p0), Curve(p1)
            Q0, Q1 = uniform_polygon(c0, setup.n), uniform_polygon(c1, setup.n)
            tau1 = turning_number(Q1)
            return best_cyclic_shift(edge_angles(Q0), edge_angles(Q1), tau1)

        t_align = median_time(align, reps)
        block = solve_frames(setup, times)
        frames = block.frames
        # The certificate alone, chunk by chunk as the pipeline runs it (on vertex planes).
        m = max(1, CLOSING_CHUNK_VALUES // setup.n)
        expected = expected_turning_numbers(setup, times)
        planes = [(np.ascontiguousarray(frames[lo:lo + m, :, 0]), np.ascontiguousarray(frames[lo:lo + m, :, 1]))
                  for lo in range(0, T, m)]
        gaps = block.certificates.closure
        shapes = [ShapeFrames([frames], {"fill": "#000"})]
        dec = units(view_box(shapes))[1]
        med = interleaved_medians({
            "close": lambda: newton_close_at(setup, times),
            "frames": lambda: solve_frames(setup, times),
            "cert": lambda: [certify(None, expected[lo:lo + m], closure_ratio=gaps[lo:lo + m], planes=xy)
                             for lo, xy in zip(range(0, T, m), planes)],
            "write": lambda: animated_svg(shapes, times),
            "check": lambda: safe_decimals([frames], dec),
        }, reps if n < 50_000 else 1)
        t_close, t_frames, t_cert, t_write, t_check = (med[k] / T for k in ("close", "frames", "cert", "write",
                                                                           "check"))
        t_place = max(t_frames - t_close - t_cert, 0.0)
        if setup.n in ecos_cache:
            ecos = ecos_cache[setup.n]["ecos"]
        elif quick and n >= 50_000:
            ecos = float("nan")
        else:
            ecos_newton_warmup(setup)
            _, ecos = ecos_frames(setup, [0.5] if n >= 50_000 else [0.25, 0.5, 0.75])
        rest = t_place + t_cert + t_write
        tab.row(setup.n, fmt_time(t_read), fmt_time(t_sample), fmt_time(t_align), fmt_time(t_close),
                fmt_time(t_place), fmt_time(t_cert), fmt_time(t_write), fmt_time(t_check),
                fmt_time(t_frames + t_write), f"{rest / t_close:.2f}", fmt_time(ecos),
                _ratio(ecos, t_close), _ratio(ecos, t_frames))
        if setup.n == 2012:  # issue 16: place + certificate + write per frame <= close per frame at n = 2012
            tab.verdicts.append(
                f"n = {setup.n}: place + certificate + write {fmt_time(rest)} per frame vs "
                f"close {fmt_time(t_close)}: {'met' if rest <= t_close else 'not met'} "
                f"(target: at most the closing); closing vs ECOS {_ratio(ecos, t_close)} "
                f"(target >= 1000x: {'met' if np.isfinite(ecos) and ecos >= 1000 * t_close else 'not met'})")
    return tab


def _ratio(a, b):
    return "-" if not np.isfinite(a) or b <= 0 else f"{a / b:,.0f}x"


# --------------------------------------------------------------------------- 3. warm start


def warm_table(sizes, T, repeats):
    tab = Table(["n", "T", "iterations cold", "iterations warm", "saved", "time cold", "time warm"])
    times = np.linspace(0.0, 1.0, T)
    for n in sizes:
        _, setup = pair_at(n)
        cold = newton_close_at(setup, times, warm_start=False).iterations.sum()
        warm = newton_close_at(setup, times, warm_start=True).iterations.sum()
        tc = median_time(lambda: newton_close_at(setup, times, warm_start=False), repeats) / T
        tw = median_time(lambda: newton_close_at(setup, times, warm_start=True), repeats) / T
        tab.row(setup.n, T, int(cold), int(warm), f"{1 - warm / cold:.0%}", fmt_time(tc), fmt_time(tw))
    return tab


# --------------------------------------------------------------------------- 4. growth


def growth_table(ns, Ts, repeats):
    """Closing and whole-frame time per frame per vertex: flat rows mean linear growth."""
    from morphcore.frames import solve_frames

    tab = Table(["n", "T", "close ns/(frame*vertex)", "frame total ns/(frame*vertex)",
                 "one frame: close", "one frame: total"])
    for n in ns:
        _, setup = pair_at(n)
        for T in Ts:
            if T * n > 20_000_000:
                continue  # T = 1000 at n = 100 000 is the memory job's (section 5)
            times = np.linspace(0.0, 1.0, T)
            small = T * n <= 1_000_000
            reps, warm = (repeats, 1) if small else (1, 0)
            c = median_time(lambda: newton_close_at(setup, times), reps, warm)
            f = median_time(lambda: solve_frames(setup, times), reps, warm)
            half = np.array([0.5])
            one_c = median_time(lambda: newton_close_at(setup, half), repeats)
            one = median_time(lambda: solve_frames(setup, half), repeats)
            tab.row(setup.n, T, f"{c / (T * setup.n) * 1e9:.1f}", f"{f / (T * setup.n) * 1e9:.1f}",
                    fmt_time(one_c), fmt_time(one))
    return tab


# --------------------------------------------------------------------------- 5. memory


def memory_table(T, n, quick):
    tab = Table(["job", "T x n", "peak RSS", "RSS before the job", "wall"])
    for mode in ("stream",):
        out = subprocess.run([PY, str(ROOT / "bench" / "memjob.py"), mode, str(T), str(n)],
                             capture_output=True, text=True, cwd=ROOT, check=False)
        if out.returncode != 0:
            tab.row(mode, f"{T} x {n}", "failed", out.stderr.strip().splitlines()[-1:], "")
            continue
        rec = dict(kv.split("=") for kv in out.stdout.split())
        tab.row(rec["job"], f"{T} x {n}", f"{int(rec['peak_kb']) / 1024:.0f} MiB",
                f"{int(rec['base_kb']) / 1024:.0f} MiB", fmt_time(float(rec["wall"])))
    return tab


# --------------------------------------------------------------------------- 6. CLI


def cli_table(runs, frames=60):
    env = dict(os.environ)
    # Bytecode caching as on a normal install (this workplace sets
    # PYTHONDONTWRITEBYTECODE); the cache goes outside the work tree.
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = str(Path(tempfile.gettempdir()) / "regmorph-bench-pycache")
    regmorph = str(Path(PY).parent / "regmorph")
    bare = [PY, "-c", "import numpy, scipy, svgpathtools, svgwrite, click"]
    tab = Table(["command", "median wall", "min", "ratio to bare import"])
    with tempfile.TemporaryDirectory() as tmp:
        pairs = [("star -> pentagon", SOURCE, TARGET),
                 ("caret -> lightning", ROOT / "samples" / "bootstrap-caret-up-fill.svg",
                  ROOT / "samples" / "bootstrap-lightning-charge-fill.svg")]
        cmds = [("bare import", bare)]
        for label, a, b in pairs:
            if a.exists() and b.exists():
                cmds.append((f"regmorph morph {label}, {frames} frames",
                             [regmorph, "morph", str(a), str(b), "-o", str(Path(tmp) / "o.svg"),
                              "--frames", str(frames), "-q"]))
        walls = {}
        for _, cmd in cmds:  # warm-up: bytecode cache and file cache
            subprocess.run(cmd, env=env, capture_output=True, check=False)
        for _ in range(runs):  # interleaved, so that load changes hit all alike
            for label, cmd in cmds:
                t0 = time.perf_counter()
                r = subprocess.run(cmd, env=env, capture_output=True, check=False)
                walls.setdefault(label, []).append(time.perf_counter() - t0)
                if r.returncode != 0:
                    raise SystemExit(f"{label} failed: {r.stderr.decode()[-400:]}")
        base = float(np.median(walls["bare import"]))
        for label, _ in cmds:
            w = walls[label]
            tab.row(label, fmt_time(float(np.median(w))), fmt_time(min(w)), f"{np.median(w) / base:.2f}")
    return tab


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer sizes and repeats (about a minute)")
    ap.add_argument("--only", default="", help="comma-separated sections: closing,stages,warm,growth,memory,cli,crossings,"
                                          "imports,batch,drawing,limits,pairing,sampling,output-size,before-after")
    args = ap.parse_args(argv)
    only = set(filter(None, args.only.split(",")))
    want = lambda s: not only or s in only  # noqa: E731
    quick = args.quick
    repeats = 3 if quick else 7
    started = time.perf_counter()
    print(f"regmorph benchmarks  (python {sys.version.split()[0]}, numpy {np.__version__}, "
          f"{os.cpu_count()} cores; medians of {repeats} runs unless noted)\n")
    ecos_cache: dict = {}
    if want("closing"):
        sizes = [500, 2000] if quick else [500, 2000, 10000]
        print("1. Closing per frame, T = 100 frames: Newton (batched, warm-started) vs cvxpy + ECOS "
              "(problem built per frame)")
        print(closing_table(sizes, 100, repeats, {500: 3, 2000: 3, 10000: 2}, ecos_cache))
        print(ECOS_FORMULATION)
    if want("stages"):
        sizes = list(STAGE_SIZES) if quick else [*STAGE_SIZES, 100000]
        print("2. Stages, T = 100 frames (read/sample/align per morph; the rest per frame, timed "
              "interleaved). place = rebuild + diameter + centre (solve_frames less the closing and the "
              "certificate); write = the animated SVG text, of which check = its rounding check "
              "(safe_decimals); ECOS as in section 1")
        stages = stage_table(sizes, 100, repeats, ecos_cache, quick)
        print(stages)
        for line in stages.verdicts:
            print(line)
        if not want("closing"):
            print(ECOS_FORMULATION)
        print()
    if want("warm"):
        print("3. Warm starts: Newton iterations for the whole morph, from the ideal curve (cold) "
              "and extrapolated from the previous chunks (warm)")
        print(warm_table([500, 2000, 10000, 100000] if not quick else [2000], 100, repeats))
    if want("growth"):
        print("4. Growth: time per frame per vertex (flat down a column = linear in n and T)")
        print(growth_table([2000, 20000, 100000] if not quick else [2000, 20000],
                           [10, 100, 1000] if not quick else [10, 100], 3))
    if want("memory"):
        T, n = (1000, 100_000) if not quick else (100, 100_000)
        print(f"5. Peak memory, streamed morph to an animated SVG (T = {T}, n = {n}), in a subprocess")
        print(memory_table(T, n, quick))
    if want("cli"):
        print("6. CLI wall time (subprocess), interleaved runs")
        print(cli_table(5 if quick else 9))
    if want("crossings"):
        from crossings import PAIR_SEED, crossings_table, default_cost_table, icon_share_table

        print("7. Crossing-free mode (--crossings avoid) per frame next to the plain morph (allow), T = 60")
        print(crossings_table(repeats=2 if quick else 3))
        print("7b. The mode's share of typical icon jobs (tests/data/icons, 12 pairs per family, defaults, T = 60)")
        print(icon_share_table(repeats=2 if quick else 3))
        print(f"7c. CPU per regmorph morph job, defaults (--crossings avoid) vs --crossings allow, random filled "
              f"icon pairs (seed {PAIR_SEED}), interleaved")
        print(default_cost_table(*((20, 5) if quick else (80, 20))))
    if want("imports"):
        from batchbench import import_table

        print("8. Start-up: python -X importtime of one regmorph morph on two icons, costliest modules")
        tab = import_table()
        print(tab)
        print(tab.note, end="\n\n")
    if want("batch"):
        from batchbench import batch_table

        count = 100 if quick else 1000
        from batchbench import JOB_OPTIONS

        print(f"9. Batch: {count} pairs of filled one-contour icons (tests/data corpus and icons, seed 16; "
              f"every job: morph {' '.join(JOB_OPTIONS)}) as {count} processes under make -j2 vs "
              "regmorph batch -j2, alternating in chunks of 100 pairs (one batch per chunk), so that both "
              "see the same load of the shared machine; and one regmorph batch -j2 of all the pairs, halfway "
              "through (its workers' per-file caches see every reuse of a file)")
        tab = batch_table(count, workers=2)
        print(tab)
        print(tab.note, end="\n\n")
    if want("drawing"):
        from drawing import drawing_table

        print("10. Whole drawings (issue 11): reading and sampling a 10-layer drawing of Adwaita icons "
              "next to the morph's cost per frame (60 frames)")
        print(drawing_table(repeats=3 if quick else 5))
    if want("limits"):
        from limits import limits_table  # issue 17's section

        print("11. Limits: every command at the largest input each limit allows, in a subprocess "
              "(wall time, peak resident set; budget 30 s and 2 GB each)")
        tab = limits_table()
        print(tab)
        print(tab.note, end="\n\n")
    if want("pairing"):
        from pairing import pairing_table

        print("12. Tree matching of compound shapes (io_svg.pairing.match_parts), a path of k small squares "
              "against itself; before the sort-and-sweep, k = 1000 took 66.5 s")
        print(pairing_table((300, 1000), repeats=1 if quick else 3))  # 1000: the subpath limit
    if want("sampling"):
        from sampling import corpus_table, sampling_table  # issue 13's section

        print("13. Sampling (issue 13): adaptive (the default, within 1/1600 of the drawing's size) vs "
              "the old fixed --samples 400, vertices over both drawings' subpaths, next to closing the "
              "60 frames of the default morph (and the whole 60-frame morph)")
        tab = sampling_table(repeats=1 if quick else 3)
        print(tab)
        print(tab.note, end="\n\n")
        step = 8 if quick else 1
        print(f"13b. Sampling the corpus (../shared/corpus, tests/data/icons; every {step}. file into the next "
              "of its family, defaults): vertices over both drawings, sampling time (the sample_pairs calls "
              "of prepare_inputs) and closing all 60 frames of the same morph, per family; baseline: "
              "python bench/sampling.py --baseline CHECKOUT")
        fams, worst, line = corpus_table(repeats=1 if quick else 3, step=step)
        print(fams)
        print(worst)
        print(line, end="\n\n")
    if want("output-size"):
        from output_size import output_size_table  # issue 13's section

        print("14. Output size (issue 13): the default animated SVG of each bundled sample pair, bytes "
              "before issue 13 and now; smallest coverage IoU of a frame (60 frames at 512 px; the criterion, "
              ">= 0.995) and silhouette IoU against --samples 4000 --precision 8, and against --precision 8 "
              "alone (rounding only)")
        print(output_size_table())
    if want("before-after"):
        from before_after import before_after_table  # issue 14's section

        print("15. Before/after issue 14's redesign: the same workloads on the code before it (git archive "
              "of its parent commit) and on this tree, interleaved in one run (bench/before_after.py)")
        tab = before_after_table(runs=3 if quick else 7)
        print(tab)
        print(tab.note, end="\n\n")
    print(f"total bench time {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
