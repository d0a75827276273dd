"""Issue 14's before/after bench: the same workloads on the code before the redesign
and on the current code, interleaved in one run, with the ratios.

"Before" is :data:`BEFORE`, the parent of the first commit of issue 14's redesign
(eb92ee1, "One frame pipeline for two-curve morphs"); its tree is exported with
``git archive`` into a temporary folder (nothing in the repository changes). Each
side runs in its own worker process with the same Python and venv, its tree first
on PYTHONPATH (so ``morphcore``, ``io_svg`` and the CLI are that tree's); the worker
imports, warms every workload up once, then times one run at a time as the
harness asks. The harness alternates the sides (and which goes first) run by run,
so both see the same load; the tables give medians and after / before.

The workloads are the same inputs for both sides: polygons made here (numpy) and
saved, so sampling changes do not enter the morph rows:

- plain: ``morph`` of two smooth polygons, n = 2000, T = 60;
- flips: ``morph(..., allow_flips=True)``, circle (turning number 1) to a limaçon with
  an inner loop (2), n = 400, T = 60;
- network: ``morph_network`` of the section-8 snake (samples/snake-*.svg sampled
  once by the current reader, anchors correspondence) with its belly:back diagonal, T = 60;
- bspline: ``subdivide_until_monotone`` + ``morph`` of the control polygons of
  samples/bspline-plus.svg and -trefoil.svg (degree 3), T = 60;
- blend: ``blend`` of three polygons (n = 300) at the 16 weights of a 4 x 4 bilinear grid;
- cli: ``regmorph morph`` of two one-contour icons (mdi) in the worker's process, 60
  frames to an animated SVG, with ``--samples 400`` (before's default) and, on the
  current side, ``--crossings allow`` (before had no crossing-free mode): the same
  work; and cli-defaults: each side's default options (current: adaptive sampling
  and the crossing-free check), which measures more than issue 14.

Frames: the largest difference between the sides' frames, relative to the
drawing's size (the redesign keeps the frames; 0 or rounding).

Run ``python bench/before_after.py`` (``--quick``: fewer runs); ``make bench``
runs it as its own section.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from helpers import Table, fmt_time  # noqa: E402

#: The parent of eb92ee1, the first commit of issue 14's redesign (git log: "One frame
#: pipeline for two-curve morphs ..."); the code before issue 14.
BEFORE = "6c458cf"
#: The two icons of the CLI rows (one contour each, in both trees).
ICONS = ("tests/data/icons/mdi/heart.svg", "tests/data/icons/mdi/home.svg")
WORKLOADS = ("plain", "flips", "network", "bspline", "blend", "cli", "cli-defaults")
T = 60

# The worker: reads workload names on stdin, answers with seconds (and saves its frames once).
WORKER = r'''
import json, sys, time, io, contextlib, os
import numpy as np
data_dir, side = sys.argv[1], sys.argv[2]
import morphcore
from morphcore import morph, morph_network, blend
from morphcore.bspline import subdivide_until_monotone, bezier_segments
if side == "before":  # before issue 14 the CLI package was the top-level "cli"
    from cli.main import main as cli_main
else:
    from regmorph_cli.main import main as cli_main
load = lambda name: np.load(os.path.join(data_dir, name + ".npy"))
times = np.linspace(0.0, 1.0, %(T)d)
meta = json.load(open(os.path.join(data_dir, "meta.json")))

def cli(extra):
    out = os.path.join(data_dir, side + "-cli.svg")
    args = ["morph", *meta["icons"], "-o", out, "-q", "--frames", "%(T)d", *extra]
    with contextlib.redirect_stderr(io.StringIO()):
        cli_main(args=args, prog_name="regmorph", standalone_mode=False)
    return None

def run(name):
    if name == "plain":
        return morph(load("plain0"), load("plain1"), times).frames
    if name == "flips":
        return morph(load("flips0"), load("flips1"), times, allow_flips=True).frames
    if name == "network":
        d = [tuple(int(v) for v in p) for p in load("snake_diagonals")]
        return morph_network(load("snake0"), load("snake1"), d, times).frames
    if name == "bspline":
        res = subdivide_until_monotone(load("bspline0"), load("bspline1"), 3)
        m = morph(res.P0, res.P1, times)
        return bezier_segments(m.frames, 3)
    if name == "blend":
        return blend([load("blend%%d" %% k) for k in range(3)], load("blend_weights")).frames
    if name == "cli":
        return cli(meta["same_work"][side])
    if name == "cli-defaults":
        return cli([])
    raise SystemExit("unknown workload " + name)

print(json.dumps({"morphcore": morphcore.__file__, "cli": sys.modules[cli_main.__module__].__file__}),
      flush=True)
for line in sys.stdin:
    name = line.strip()
    if name.startswith("warm "):
        name = name[5:]
        frames = run(name)
        if frames is not None:
            np.save(os.path.join(data_dir, side + "-" + name + ".npy"), frames)
        print("ok", flush=True)
        continue
    t0 = time.perf_counter()
    run(name)
    print(time.perf_counter() - t0, flush=True)
''' % {"T": T}


def _smooth(n: int, bumps: int, amp: float, phase: float = 0.0) -> np.ndarray:
    a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    r = 1.0 + amp * np.cos(bumps * a + phase)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=1)


def _inputs(data: Path) -> None:
    """The workloads' inputs, made once by the current code and read by both sides."""
    from io_svg.inputs import prepare_inputs
    from io_svg.nodes import anchor_vertices, path_nodes
    from io_svg.read import read_shape

    np.save(data / "plain0.npy", 80 * _smooth(2000, 5, 0.3))
    np.save(data / "plain1.npy", 60 * _smooth(2000, 3, 0.2, 0.4) + [10.0, 5.0])
    a = np.linspace(0.0, 2 * np.pi, 400, endpoint=False)
    np.save(data / "flips0.npy", np.stack([np.cos(a), np.sin(a)], axis=1) * 50)
    r = 0.5 + np.cos(a)  # a limacon with an inner loop: turning number 2
    np.save(data / "flips1.npy", np.stack([r * np.cos(a), r * np.sin(a)], axis=1) * 50)
    snake = prepare_inputs(str(ROOT / "samples/snake-a.svg"), str(ROOT / "samples/snake-b.svg"),
                           correspondence="anchors", samples=200)
    pair = snake.pairs[0]
    idx = anchor_vertices(snake.source_shape.subpaths[pair.source_index], snake.source_shape.anchors, pair.P0,
                          which="source")
    np.save(data / "snake0.npy", pair.P0)
    np.save(data / "snake1.npy", pair.P1)
    np.save(data / "snake_diagonals.npy", np.array([[idx["belly"], idx["back"]]]))
    C0 = path_nodes(read_shape(str(ROOT / "samples/bspline-plus.svg")).subpaths[0])
    C1 = path_nodes(read_shape(str(ROOT / "samples/bspline-trefoil.svg")).subpaths[0])
    from morphcore.align import start_shift

    np.save(data / "bspline0.npy", C0)
    np.save(data / "bspline1.npy", np.roll(C1, -start_shift(C0, C1, "angle"), axis=0))
    for k, (bumps, amp) in enumerate([(3, 0.2), (4, 0.25), (5, 0.15)]):
        np.save(data / f"blend{k}.npy", 40 * _smooth(300, bumps, amp, 0.3 * k) + [5.0 * k, 0.0])
    u, v = np.meshgrid(np.linspace(0, 1, 4), np.linspace(0, 1, 4))
    u, v = u.ravel(), v.ravel()
    w = np.stack([(1 - u) * (1 - v), u * (1 - v), v], axis=1)  # three corners of the bilinear grid
    np.save(data / "blend_weights.npy", w / w.sum(axis=1, keepdims=True))
    icons = [str(data / Path(p).name) for p in ICONS]
    for src, dst in zip(ICONS, icons):
        shutil.copy(ROOT / src, dst)
    (data / "meta.json").write_text(json.dumps({
        "icons": icons,
        "same_work": {"before": ["--samples", "400"], "after": ["--samples", "400", "--crossings", "allow"]},
    }))


def _export(rev: str, into: Path) -> None:
    """The tree of ``rev`` in ``into`` (git archive; the repository is left as it is)."""
    blob = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", rev], check=True,
                          capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
        tar.extractall(into, filter="data")


class Worker:
    def __init__(self, side: str, tree: Path, data: Path):
        env = dict(os.environ, PYTHONPATH=str(tree))
        self.side = side
        self.proc = subprocess.Popen([sys.executable, "-c", WORKER, str(data), side], cwd=str(tree), env=env,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.where = json.loads(self.proc.stdout.readline())

    def ask(self, line: str) -> str:
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        answer = self.proc.stdout.readline().strip()
        if not answer:
            raise RuntimeError(f"the {self.side} worker stopped (workload {line!r})")
        return answer

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait(timeout=60)


def _difference(data: Path, name: str) -> str:
    a, b = data / f"before-{name}.npy", data / f"after-{name}.npy"
    if not (a.exists() and b.exists()):
        return "-"
    A, B = np.load(a), np.load(b)
    if A.shape != B.shape:
        return f"shapes {A.shape} / {B.shape}"
    size = float(np.ptp(A.reshape(-1, 2), axis=0).max())
    return f"{float(np.abs(A - B).max()) / size:.1e}"


def before_after_table(runs: int = 7, workloads=WORKLOADS) -> Table:
    """Medians of ``runs`` interleaved runs per workload and side, and after / before."""
    tab = Table(["workload", "before", "after", "after / before", "frames: max diff / size"])
    with tempfile.TemporaryDirectory(prefix="regmorph-before-after-") as tmp:
        tmp = Path(tmp)
        before_tree, data = tmp / "before", tmp / "data"
        before_tree.mkdir()
        data.mkdir()
        _export(BEFORE, before_tree)
        _inputs(data)
        workers = {"before": Worker("before", before_tree, data), "after": Worker("after", ROOT, data)}
        try:
            for side, tree in (("before", before_tree), ("after", ROOT)):  # each side runs its own tree
                assert all(f.startswith(str(tree)) for f in workers[side].where.values()), workers[side].where
            seconds: dict = {(w, s): [] for w in workloads for s in workers}
            for name in workloads:
                for side in ("before", "after"):
                    workers[side].ask(f"warm {name}")
            for r in range(runs):
                for k, name in enumerate(workloads):
                    order = ("before", "after") if (r + k) % 2 == 0 else ("after", "before")
                    for side in order:
                        seconds[name, side].append(float(workers[side].ask(name)))
        finally:
            for w in workers.values():
                w.close()
        ratios = []
        for name in workloads:
            b, a = (float(np.median(seconds[name, s])) for s in ("before", "after"))
            ratios.append(a / b)
            tab.row(name, fmt_time(b), fmt_time(a), f"{a / b:.2f}", _difference(data, name))
    same = [r for n, r in zip(workloads, ratios) if n != "cli-defaults"]
    tab.note = (f"before = {BEFORE} (the parent of issue 14's first redesign commit), after = this tree; "
                f"medians of {runs} interleaved runs each. after / before over the same-work rows: "
                f"{min(same):.2f} to {max(same):.2f} (below 1: faster now). cli-defaults runs each "
                f"side's defaults, so it measures the other issues' changes too (adaptive sampling, the "
                f"crossing-free check).")
    return tab


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 runs per workload instead of 7")
    ap.add_argument("--only", default="", help="comma-separated workloads: " + ",".join(WORKLOADS))
    args = ap.parse_args(argv)
    workloads = tuple(w for w in WORKLOADS if not args.only or w in args.only.split(","))
    tab = before_after_table(3 if args.quick else 7, workloads)
    print(tab)
    print(tab.note)


if __name__ == "__main__":
    main()
