"""The limits table of ``make bench`` (issue 17): every command at the largest input each limit allows.

Each row runs one ``regmorph`` command in a subprocess at a limit (samples,
frame vertices in memory and per job, frames, compare's vertices, grid,
subpaths and subpath morphs, segments and the turning-number difference they
allow, file size) and reports its wall time and its peak resident set
(``os.wait4``'s ``ru_maxrss`` of that child), next to the budget: no row may
take more than 2 GB or 30 s on the project's machine. Then the same command
just over the limit, which must end within :data:`OVER_SECONDS` with the one
error line naming the limit. The README states each number next to its limit.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SOURCE = ROOT / "samples" / "bootstrap-star-fill.svg"
OK = ROOT / "tests" / "data" / "bad" / "ok-square.svg"
#: Width (and height) of the raster row's frames: the largest a frame may be (io_svg.raster.MAX_PIXELS).
GIF_SIDE = 4000
TARGET = ROOT / "samples" / "bootstrap-pentagon-fill.svg"
REGMORPH = [sys.executable, "-c", "from regmorph_cli.main import main; main()"]
#: The budget of every row.
MAX_SECONDS = 30.0
MAX_BYTES = 2 * 1024 ** 3


def _squares(path: Path, count: int) -> Path:
    """One path of ``count`` small squares (4 segments each), ``count`` subpaths."""
    d = "".join(f"M{3 * (i % 200)} {3 * (i // 200)}h2v2h-2z" for i in range(count))
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>')
    return path


def _winding(path: Path, n: int, tau: int) -> Path:
    """A regular n-vertex polygon going ``tau`` times round (turning number tau)."""
    import math

    pts = [(100 * math.cos(2 * math.pi * tau * k / n), 100 * math.sin(2 * math.pi * tau * k / n))
           for k in range(n)]
    d = "M" + " L".join(f"{x:.9g} {y:.9g}" for x, y in pts) + "Z"
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>')
    return path


def _padded(path: Path, size: int) -> Path:
    """A square padded with an XML comment to ``size`` bytes (the file-size limit)."""
    head = '<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0h10v10h-10z"/><!--'
    tail = "--></svg>"
    path.write_text(head + "x" * (size - len(head) - len(tail)) + tail)
    return path


def _vertices(samples: int | None, source: Path = SOURCE, target: Path = TARGET) -> int:
    """Vertices of a pair (the star -> pentagon by default) sampled as the commands sample it."""
    from io_svg.inputs import prepare_inputs

    return sum(len(p.P0) for p in prepare_inputs(str(source), str(target), samples=samples).pairs)


def _spaced(n: int) -> str:
    return f"{n:,}".replace(",", " ")


def measured_limits() -> list[tuple[str, str]]:
    """(limit, its value as the README writes it) of every limit the table runs a command at."""
    from io_svg.outline import MAX_SUBPATHS
    from io_svg.pathdata import MAX_SEGMENTS
    from io_svg.raster import MAX_RASTER_PIXELS
    from io_svg.sample import MAX_SAMPLES
    from io_svg.xmlsafe import MAX_FILE_BYTES

    from morphcore.tolerances import MAX_FRAME_VERTICES
    from regmorph_cli.blend import MAX_GRID_SIDE
    from regmorph_cli.morph import MAX_FRAMES, MAX_JOB_VERTICES

    return [("file size", f"{MAX_FILE_BYTES // 2 ** 20} MB"), ("segments", _spaced(MAX_SEGMENTS)),
            ("subpaths", _spaced(MAX_SUBPATHS)), ("samples", _spaced(MAX_SAMPLES)),
            ("frame vertices in memory", _spaced(MAX_FRAME_VERTICES)),
            ("frame vertices of a job", _spaced(MAX_JOB_VERTICES)), ("frames", _spaced(MAX_FRAMES)),
            ("grid", f"{MAX_GRID_SIDE} × {MAX_GRID_SIDE}"), ("raster pixels", _spaced(MAX_RASTER_PIXELS))]


class Case:
    """One row: ``at`` runs at the limit (must succeed within the budget), ``over`` just past
    it (must fail at once with ``over_line`` in its one error line, exit ``over_code``)."""

    def __init__(self, label, at, over, over_line, over_code=1, stdin=None):
        self.label, self.at, self.over = label, at, over
        self.over_line, self.over_code, self.stdin = over_line, over_code, stdin


def cases(tmp: Path) -> list[Case]:
    """Every row of the table."""
    from io_svg.outline import MAX_SUBPATHS
    from io_svg.pathdata import MAX_SEGMENTS
    from io_svg.raster import MAX_RASTER_PIXELS
    from io_svg.sample import MAX_SAMPLES
    from io_svg.xmlsafe import MAX_FILE_BYTES

    from morphcore.tolerances import MAX_FRAME_VERTICES
    from regmorph_cli.blend import MAX_GRID_SIDE
    from regmorph_cli.compare import MAX_FRAMES as MAX_COMPARE_FRAMES
    from regmorph_cli.morph import MAX_FRAMES, MAX_JOB_VERTICES

    out = tmp / "out.svg"
    n_max = _vertices(MAX_SAMPLES)  # the samples plus the corners
    memory_frames = MAX_FRAME_VERTICES // n_max
    job_frames = MAX_JOB_VERTICES // n_max
    methods = 5
    compare_samples = 230
    n_compare = _vertices(compare_samples)
    compare_frames = min(MAX_COMPARE_FRAMES, MAX_FRAME_VERTICES // (methods * n_compare))
    # the most frames, of the largest polygon they allow within the job limit
    ngon = _winding(tmp / "ngon.svg", MAX_JOB_VERTICES // MAX_FRAMES, 1)
    n_ngon = _vertices(None, ngon, ngon)
    k = MAX_SUBPATHS
    sq, sq_over = _squares(tmp / "squares.svg", k), _squares(tmp / "squares-over.svg", k + 1)
    sq5, sq5_over = _squares(tmp / "squares-5.svg", k // methods), _squares(tmp / "squares-5-over.svg",
                                                                            k // methods + 1)
    sq4, sq4_over = _squares(tmp / "squares-4.svg", k // 4), _squares(tmp / "squares-4-over.svg", k // 4 + 1)
    gon = _winding(tmp / "winding.svg", MAX_SEGMENTS - 1, 20_000)
    gon_over = _winding(tmp / "winding-over.svg", MAX_SEGMENTS + 1, 20_000)
    circle = ROOT / "tests" / "data" / "bad" / "ok-circle.svg"
    gif_frames = MAX_RASTER_PIXELS // GIF_SIDE ** 2  # a square viewBox: GIF_SIDE x GIF_SIDE pixels
    big, big_over = _padded(tmp / "big.svg", MAX_FILE_BYTES), _padded(tmp / "big-over.svg", MAX_FILE_BYTES + 1)
    morph = ["morph", SOURCE, TARGET, "-q", "-o", out]
    return [
        Case(f"samples {MAX_SAMPLES}: turning", ["turning", SOURCE, "--samples", MAX_SAMPLES],
             ["turning", SOURCE, "--samples", MAX_SAMPLES + 1], "above the limit of", 2),
        Case(f"samples {MAX_SAMPLES}: check", ["check", SOURCE, TARGET, "--samples", MAX_SAMPLES, "-q"],
             ["check", SOURCE, TARGET, "--samples", MAX_SAMPLES + 1, "-q"], "above the limit of", 2),
        Case(f"frame vertices in memory {MAX_FRAME_VERTICES} ({memory_frames} frames x {n_max}): "
             f"morph --loop pingpong",
             morph + ["--samples", MAX_SAMPLES, "--frames", memory_frames, "--loop", "pingpong"],
             morph + ["--samples", MAX_SAMPLES, "--frames", memory_frames + 1, "--loop", "pingpong"],
             f"above the limit of {MAX_FRAME_VERTICES}"),
        Case(f"frame vertices of a job {MAX_JOB_VERTICES} ({job_frames} frames x {n_max}, streamed): morph",
             morph + ["--samples", MAX_SAMPLES, "--frames", job_frames],
             morph + ["--samples", MAX_SAMPLES, "--frames", job_frames + 1],
             f"above the limit of {MAX_JOB_VERTICES} for one job"),
        Case(f"frames {MAX_FRAMES} (x {n_ngon} vertices, streamed): morph",
             ["morph", ngon, ngon, "-q", "-o", out, "--frames", MAX_FRAMES],
             ["morph", ngon, ngon, "-q", "-o", out, "--frames", MAX_FRAMES + 1], "above the limit of", 2),
        Case(f"frame vertices in memory {MAX_FRAME_VERTICES} ({methods} methods x {compare_frames} frames x "
             f"{n_compare}): compare",
             ["compare", SOURCE, TARGET, "--frames", compare_frames, "--samples", compare_samples, "-q"],
             ["compare", SOURCE, TARGET, "--frames", compare_frames + 1, "--samples", compare_samples, "-q"],
             f"above the limit of {MAX_FRAME_VERTICES}"),
        Case(f"grid {MAX_GRID_SIDE}x{MAX_GRID_SIDE}: blend",
             ["blend", SOURCE, TARGET, SOURCE, TARGET, "--grid", f"{MAX_GRID_SIDE}x{MAX_GRID_SIDE}", "-q",
              "-o", out],
             ["blend", SOURCE, TARGET, SOURCE, TARGET, "--grid", f"{MAX_GRID_SIDE + 1}x{MAX_GRID_SIDE}", "-q",
              "-o", out], "above the limit of", 2),
        Case(f"subpaths {k}: turning", ["turning", sq], ["turning", sq_over], f"limit of {k} subpaths"),
        Case(f"subpaths {k} against {k}: check", ["check", sq, sq, "-q"], ["check", sq_over, sq, "-q"],
             f"limit of {k} subpaths"),
        Case(f"subpaths {k} against {k}: morph", ["morph", sq, sq, "-q", "-o", out],
             ["morph", sq, sq_over, "-q", "-o", out], f"limit of {k} subpaths"),
        Case(f"subpath morphs {k} ({methods} methods x {k // methods} pairs): compare",
             ["compare", sq5, sq5, "-q"], ["compare", sq5_over, sq5_over, "-q"], f"above the limit of {k}"),
        Case(f"subpath morphs {k} (4 inputs x {k // 4} subpaths): blend",
             ["blend", sq4, sq4, sq4, sq4, "-q", "-o", out], ["blend", sq4, sq4, sq4, sq4_over, "-q", "-o", out],
             f"above the limit of {k}"),
        Case(f"segments {MAX_SEGMENTS} (a {MAX_SEGMENTS - 1}-gon of turning number 20000): check --allow-flips "
             f"against a circle (turning-number difference 19999)",
             ["check", gon, circle, "--allow-flips", "-q"], ["check", gon_over, circle, "--allow-flips", "-q"],
             f"limit of {MAX_SEGMENTS} path segments"),
        Case(f"raster pixels {MAX_RASTER_PIXELS} ({gif_frames} frames of {GIF_SIDE} x {GIF_SIDE}): morph -o a.gif",
             ["morph", OK, circle, "--frames", gif_frames, "--width", GIF_SIDE, "-q", "-o", tmp / "a.gif"],
             ["morph", OK, circle, "--frames", gif_frames + 1, "--width", GIF_SIDE, "-q", "-o", tmp / "a.gif"],
             f"above the limit of {MAX_RASTER_PIXELS}"),
        Case(f"file size {MAX_FILE_BYTES // 2 ** 20} MB: turning", ["turning", big], ["turning", big_over],
             "larger than the limit of"),
        Case("file size, standard input (/dev/zero): morph", None, ["morph", "-", TARGET, "-q", "-o", out],
             "larger than the limit of", stdin="/dev/zero"),
    ]


#: A run is stopped after this long, or when its address space passes this size (the table says so).
KILL_SECONDS = 120
ADDRESS_SPACE = 6 * 1024 ** 3


def run_case(argv, stdin=None) -> tuple[float, float, int, str, str]:
    """(wall seconds, CPU seconds, peak resident bytes, exit status or "killed", last stderr line)
    of one run."""
    import resource
    import signal
    import threading

    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))

    with tempfile.TemporaryFile() as err, open(stdin or os.devnull, "rb") as inp:
        t0 = time.perf_counter()
        proc = subprocess.Popen(REGMORPH + [str(a) for a in argv], stdin=inp, stdout=subprocess.DEVNULL,
                                stderr=err, env=env, preexec_fn=limit)
        timer = threading.Timer(KILL_SECONDS, lambda: proc.send_signal(signal.SIGKILL))
        timer.start()
        try:
            _, status, usage = os.wait4(proc.pid, 0)
        finally:
            timer.cancel()
        wall = time.perf_counter() - t0
        err.seek(0)
        lines = [line for line in err.read().decode(errors="replace").splitlines() if line.strip()]
    proc.returncode = os.waitstatus_to_exitcode(status)
    code = "killed" if proc.returncode == -signal.SIGKILL else str(proc.returncode)
    cpu = usage.ru_utime + usage.ru_stime
    return wall, cpu, usage.ru_maxrss * 1024, code, lines[-1] if lines else ""


#: Just over a limit, the one error line must come within this long.
OVER_SECONDS = 10.0


def limits_table(only: str | None = None):
    """The table (rows whose label contains ``only``, default all); its ``note`` says whether every
    row kept the budget, and the machine's load (wall times on a shared machine grow with it; the
    budget is judged on the run's CPU time, its own cost on this machine)."""
    from helpers import Table, fmt_time

    tab = Table(["limit: command", "at the limit: CPU", "wall", "peak RSS", "exit", "just over: wall", "exit",
                 "one error line", "within budget"])
    failures = []
    loads = []
    with tempfile.TemporaryDirectory() as tmp:
        for case in cases(Path(tmp)):
            if only and only not in case.label:
                continue
            loads.append(os.getloadavg()[0])
            if case.at is not None:
                wall, cpu, peak, code, _ = run_case(case.at, case.stdin)
                at_ok = code == "0" and cpu <= MAX_SECONDS and peak <= MAX_BYTES
                at = (fmt_time(cpu), fmt_time(wall), f"{peak / 2 ** 20:.0f} MB", code)
            else:
                at_ok, at = True, ("-", "-", "-", "-")
            wall_o, _, _, code_o, line = run_case(case.over, case.stdin)
            over_ok = (code_o == str(case.over_code) and wall_o <= OVER_SECONDS and line.startswith("Error:")
                       and case.over_line in line)
            ok = at_ok and over_ok
            if not ok:
                failures.append(case.label)
            tab.row(case.label, *at, fmt_time(wall_o), code_o, "yes" if over_ok else f"NO: {line[:60]}",
                    "yes" if ok else "NO")
    tab.note = (f"load average {min(loads):.1f} to {max(loads):.1f} on {os.cpu_count()} cores during the "
                f"runs; " + ("every row within budget" if not failures else f"OVER BUDGET: {'; '.join(failures)}"))
    return tab


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    tab = limits_table(sys.argv[1] if len(sys.argv) > 1 else None)
    print(tab)
    print(tab.note)
