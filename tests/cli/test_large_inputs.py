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


def _stars(path: Path, holes: int, outer_points: int) -> Path:
    """A star with ``holes`` star-shaped holes (sharp corners: the clearance bounds leave them open)."""
    import math

    def star(cx, cy, r1, r2, k, sign=1):
        pts = [(cx + (r1, r2)[i % 2] * math.cos(sign * math.pi * i / k),
                cy + (r1, r2)[i % 2] * math.sin(sign * math.pi * i / k)) for i in range(2 * k)]
        return "M" + " L".join(f"{x:.4f} {y:.4f}" for x, y in pts) + "Z"

    rings = [star(12, 12, 11.5, 10, outer_points)] + [star(6 + 6 * (i % 3), 6 + 6 * (i // 3), 2, 1, 6, -1)
                                                       for i in range(holes)]
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 24 24">'
                    f'<path fill-rule="evenodd" d="{" ".join(rings)}"/></svg>')
    return path


#: Address space for the morph of nine star holes shrinking away (10 000 vertices, 60 frames): about
#: 315 MB with the rounding check's gaps and the nesting check's pairs in bounded runs; all at once
#: they took more than 900 MB (1.35 GB resident).
SHRINKING_MEMORY = 512 * 1024 * 1024


@pytest.mark.heavy
def test_holes_shrinking_to_points_are_bounded(tmp_path):
    """Holes that shrink away to points put all their vertices in one cell of the rounding check's
    grid and all their edges' boxes on top of each other (quadratic pairs): the checks go in runs
    of a bounded number of pairs."""
    import re

    a, b = _stars(tmp_path / "a.svg", 9, 40), _stars(tmp_path / "b.svg", 0, 5)
    out = tmp_path / "out.svg"
    proc = run_limited(["morph", a, b, "--samples", "1000", "-q", "-o", out], memory=SHRINKING_MEMORY, timeout=120)
    assert proc.returncode == 0, proc.stderr.decode()[-2000:]
    frames = re.search(r' values="([^"]*)"', out.read_text()).group(1).split(";")
    assert len(frames) == 60 and all(f.count("M") == 10 for f in frames)  # the holes shrink, never vanish
