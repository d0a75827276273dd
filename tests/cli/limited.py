"""Run ``regmorph`` in a subprocess under a memory ulimit (issue 17: a regression fails, never swaps).

``resource.setrlimit(RLIMIT_AS)`` caps the child's address space, so an
input that makes regmorph allocate gigabytes ends in a MemoryError (a
traceback and exit 1) instead of pushing the machine into swap; the tests
then see the wrong exit line and fail.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
REGMORPH = [sys.executable, "-c", "from regmorph_cli.main import main; main()"]
#: Address space a heavy case may use: numpy and scipy alone map ~400 MB.
MEMORY_LIMIT = 1536 * 1024 * 1024


def env() -> dict:
    out = dict(os.environ)
    out["PYTHONPATH"] = str(ROOT) + os.pathsep + out.get("PYTHONPATH", "")
    out["OPENBLAS_NUM_THREADS"] = "1"
    return out


def run_limited(argv, *, memory: int = MEMORY_LIMIT, stdin=subprocess.DEVNULL, close_stdin=False,
                close_stdout=False, cwd=None, timeout: float = 120) -> subprocess.CompletedProcess:
    """``regmorph ARGV`` in a child limited to ``memory`` bytes of address space."""

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        if close_stdin:
            os.close(0)
        if close_stdout:
            os.close(1)

    return subprocess.run(REGMORPH + [str(a) for a in argv], stdin=stdin, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, preexec_fn=limit, env=env(), cwd=cwd, timeout=timeout)


def error_lines(proc) -> list[str]:
    return [line for line in proc.stderr.decode().splitlines() if line.strip()]


#: How long a signal test waits for the run to start writing.
WRITE_WAIT_S = 60


def wait_until_writing(proc: subprocess.Popen, folder: Path, what: str = "the run") -> None:
    """Return once ``proc`` has temporary output files in ``folder`` (it is mid-write), so that
    a signal sent now lands while an atomic group is open; fail if it ended first."""
    import time

    from io_svg.atomic import TEMP_PREFIX

    deadline = time.monotonic() + WRITE_WAIT_S
    while time.monotonic() < deadline and proc.poll() is None:
        if any(name.startswith(TEMP_PREFIX) for name in os.listdir(folder)):
            break
        time.sleep(0.005)
    assert proc.poll() is None, f"{what} ended before it could be interrupted"
