"""The limits table of ``make bench`` (issue 17): every command at the largest input each limit allows.

Each row runs one ``regmorph`` command in a subprocess at a limit (vertices,
subpaths, frames, grid, samples, file size) and reports its wall time and its
peak resident set (``os.wait4``'s ``ru_maxrss`` of that child), next to the
budget: no row may take more than 2 GB or 30 s on the project's machine. The
README states each number next to its limit.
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
TARGET = ROOT / "samples" / "bootstrap-pentagon-fill.svg"
REGMORPH = [sys.executable, "-c", "from regmorph_cli.main import main; main()"]
#: The budget of every row.
MAX_SECONDS = 30.0
MAX_BYTES = 2 * 1024 ** 3


def _squares(path: Path, count: int) -> Path:
    """One path of ``count`` small squares (4 segments each): the subpath count the segment limit allows."""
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


def cases(tmp: Path):
    """(limit, command line) of every row."""
    from io_svg.sample import MAX_SAMPLES
    from io_svg.xmlsafe import MAX_FILE_BYTES

    from regmorph_cli.blend import MAX_GRID_SIDE
    from regmorph_cli.morph import MAX_FRAMES
    from morphcore.tolerances import MAX_FRAME_VERTICES

    out = tmp / "out.svg"
    frames_in_memory = MAX_FRAME_VERTICES // MAX_SAMPLES
    squares = _squares(tmp / "squares.svg", 25_000)
    big = _padded(tmp / "big.svg", MAX_FILE_BYTES)
    return [
        (f"samples {MAX_SAMPLES}: turning", ["turning", SOURCE, "--samples", MAX_SAMPLES]),
        (f"samples {MAX_SAMPLES} x {frames_in_memory} frames (frame vertices {MAX_FRAME_VERTICES}): morph",
         ["morph", SOURCE, TARGET, "--samples", MAX_SAMPLES, "--frames", frames_in_memory, "-q", "-o", out]),
        (f"frames {MAX_FRAMES} (default samples, streamed): morph",
         ["morph", SOURCE, TARGET, "--frames", MAX_FRAMES, "-q", "-o", out]),
        (f"samples {MAX_SAMPLES}: check", ["check", SOURCE, TARGET, "--samples", MAX_SAMPLES, "-q"]),
        ("compare, 2000 frames x 4 methods at 500 samples (frame vertices)",
         ["compare", SOURCE, TARGET, "--frames", 2000, "--samples", 500, "-q"]),
        (f"grid {MAX_GRID_SIDE}x{MAX_GRID_SIDE}: blend",
         ["blend", SOURCE, TARGET, SOURCE, TARGET, "--grid", f"{MAX_GRID_SIDE}x{MAX_GRID_SIDE}", "-q",
          "-o", out]),
        ("subpaths 25000 (segment limit 100000): turning", ["turning", squares]),
        ("turning-number difference 199 (10000-gon of tau 200 against a circle): check --allow-flips",
         ["check", _winding(tmp / "winding.svg", 10_000, 200), ROOT / "tests" / "data" / "bad" / "ok-circle.svg",
          "--allow-flips", "--samples", 10_000, "-q"]),
        (f"file size {MAX_FILE_BYTES // 2 ** 20} MB: turning", ["turning", big]),
        ("file size over the limit (stdin /dev/zero): morph", ["morph", "-", TARGET, "-q", "-o", out]),
    ]


#: A run is stopped after this long, or when its address space passes this size (the table says so).
KILL_SECONDS = 120
ADDRESS_SPACE = 6 * 1024 ** 3


def run_case(argv, stdin=None) -> tuple[float, int, str]:
    """(wall seconds, peak resident bytes, exit status or "killed") of one regmorph run."""
    import resource
    import signal
    import threading

    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))

    t0 = time.perf_counter()
    proc = subprocess.Popen(REGMORPH + [str(a) for a in argv], stdin=stdin or subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, preexec_fn=limit)
    timer = threading.Timer(KILL_SECONDS, lambda: proc.send_signal(signal.SIGKILL))
    timer.start()
    try:
        _, status, usage = os.wait4(proc.pid, 0)
    finally:
        timer.cancel()
    proc.returncode = os.waitstatus_to_exitcode(status)
    code = "killed" if proc.returncode == -signal.SIGKILL else str(proc.returncode)
    return time.perf_counter() - t0, usage.ru_maxrss * 1024, code


def limits_table():
    from helpers import Table, fmt_time

    tab = Table(["limit: command", "wall", "peak RSS", "exit", "within 30 s / 2 GB"])
    with tempfile.TemporaryDirectory() as tmp:
        for label, argv in cases(Path(tmp)):
            if argv[1] == "-":
                with open("/dev/zero", "rb") as zero:
                    wall, peak, code = run_case(argv, stdin=zero)
            else:
                wall, peak, code = run_case(argv)
            ok = wall <= MAX_SECONDS and peak <= MAX_BYTES
            tab.row(label, fmt_time(wall), f"{peak / 2 ** 20:.0f} MB", code, "yes" if ok else "NO")
    return tab


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    print(limits_table())
