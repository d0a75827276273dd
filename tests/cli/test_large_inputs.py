"""Real logos with thousands of vertices get bounded work (every legal input: counts are checked
and big steps go in blocks of a fixed number of values). Run under a memory ulimit
(``tests/cli/limited.py``) so that a regression fails instead of swapping."""

from __future__ import annotations

from pathlib import Path

import pytest

from .limited import run_limited

ROOT = Path(__file__).resolve().parents[2]
ELSEVIER = ROOT / "tests" / "data" / "large" / "elsevier.svg"

#: Address space for ``turning`` of the 54 KB logo: it needs about 175 MB in blocks; the one dense
#: (points, vertices, 2) array of all its 94 subpaths needed 437 MB (333 MB resident).
TURNING_MEMORY = 300 * 1024 * 1024


@pytest.mark.heavy
def test_turning_of_a_94_subpath_logo_is_bounded():
    proc = run_limited(["turning", ELSEVIER], memory=TURNING_MEMORY, timeout=60)
    assert proc.returncode == 0, proc.stderr.decode()[-2000:]
    lines = proc.stdout.decode().splitlines()
    assert len(lines) == 94 and all(line.endswith(", regular") for line in lines)
    assert lines[0] == f"{ELSEVIER} subpath 0: turning number 1, clockwise, regular"
    counts = [sum(f"turning number {t}," in line for line in lines) for t in (1, -1, 0)]
    assert counts == [44, 48, 2]
