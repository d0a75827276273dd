"""One memory-measurement job for bench.py, run in its own process.

``python bench/memjob.py stream T n``: morph the star -> pentagon pair sampled
with n vertices over T frames, streamed: a first pass for the viewBox and the
certificates, a second that writes the animated SVG block by block (to
/dev/null). ``imports``: only the imports and the sampled pair, for the
baseline. Prints ``job=... peak_kb=... base_kb=... wall=...`` (peak resident
set, VmHWM, reset after the set-up so that it covers the morph and the write;
it includes the interpreter and the libraries, about 115 MB).
"""

from __future__ import annotations

import os
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _status_kb(field: str) -> int | None:
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def reset_peak() -> None:
    """Reset the peak resident set (Linux: writing 5 to clear_refs resets VmHWM).

    getrusage's ru_maxrss cannot be reset, and a child started by a big parent
    can inherit the parent's high-water mark, so it is not used when /proc is there.
    """
    try:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
    except OSError:
        pass


def peak_kb() -> int:
    hwm = _status_kb("VmHWM")
    return hwm if hwm is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def rss_kb() -> int:
    rss = _status_kb("VmRSS")
    return rss if rss is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def main() -> None:
    mode, T, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    import numpy as np

    from io_svg.read import read_shape
    from io_svg.sample import sample_pair
    from io_svg.stream import Bounds, bounds_box, write_animated_svg
    from io_svg.write import ShapeFrames
    from morphcore.frames import iter_morph
    from morphcore.ideal import prepare

    s0 = read_shape(str(ROOT / "samples" / "bootstrap-star-fill.svg"))
    s1 = read_shape(str(ROOT / "samples" / "bootstrap-pentagon-fill.svg"))
    smp = sample_pair(s0.subpaths[0], s1.subpaths[0], samples=n)
    setup = prepare(smp.P0, smp.P1)
    times = np.linspace(0.0, 1.0, T)
    base = rss_kb()
    reset_peak()
    t0 = time.perf_counter()
    if mode == "stream":
        bounds = Bounds()
        regular = True
        for blk in iter_morph(setup, times):
            bounds.add(blk.frames)
            regular &= blk.certificates.all_regular
        if not regular:
            raise SystemExit("a frame failed its certificate")
        box = bounds_box(bounds)
        first = next(iter_morph(setup, times[:1])).frames
        shapes = [ShapeFrames([first], {"fill": "#000"})]
        with open(os.devnull, "w") as fh:
            write_animated_svg(fh, shapes, times, lambda k: ([b.frames] for b in iter_morph(setup, times)),
                               box=box)
    wall = time.perf_counter() - t0
    print(f"job={mode} peak_kb={peak_kb()} base_kb={base} wall={wall:.3f}")


if __name__ == "__main__":
    main()
