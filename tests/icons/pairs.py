"""Random icon pairs morphed as a user morphs them, both ends compared with the icons' renderings."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from regmorph_cli.main import main

from .render import in_box, iou, placed_target_box, silhouette


def morph_pairs(pairs, tmp_path: Path, iou_min: float, reference=None, check=None):
    """Morph each (source, target) pair with default options (two frames) and compare frame 0
    with the source's rendering and the last frame, seen through the box the target was
    fitted into, with the target's (alpha silhouettes at 128 px).

    ``reference(path)`` gives the SVG bytes an icon's own rendering is made from (default:
    the file); ``check(report)`` may return a failure of its own for a pair. Returns
    (failures: one line per pair that failed, ends: {family folder: [IoU, ...]}).
    """
    runner = CliRunner()
    failures: list[str] = []
    ends: dict[str, list[float]] = {}
    refs: dict[Path, object] = {}
    for a, b in pairs:
        frames, report = tmp_path / "f_%d.svg", tmp_path / "r.json"
        result = runner.invoke(main, ["morph", str(a), str(b), "--frames", "2", "-q", "-o", str(frames),
                                      "--report", str(report)])
        name = f"{a.parent.name}/{a.name} -> {b.parent.name}/{b.name}"
        if result.exit_code != 0:
            failures.append(f"{name}: {(result.stderr or str(result.exception)).strip()}")
            continue
        rep = json.loads(report.read_text())
        own = check(rep) if check is not None else None
        if own:
            failures.append(f"{name}: {own}")
        for p in (a, b):
            if p not in refs:
                refs[p] = silhouette(reference(p) if reference is not None else p.read_bytes())
        first = (tmp_path / "f_0.svg").read_bytes()
        last = in_box((tmp_path / "f_1.svg").read_bytes(), placed_target_box(rep))
        i0, i1 = iou(silhouette(first), refs[a]), iou(silhouette(last), refs[b])
        ends.setdefault(a.parent.name, []).append(i0)
        ends.setdefault(b.parent.name, []).append(i1)
        if min(i0, i1) < iou_min:
            failures.append(f"{name}: IoU of frame 0 {i0:.3f}, of the last frame {i1:.3f}")
    return failures, ends


def summary(what: str, n: int, failures: list[str], ends: dict[str, list[float]], iou_min: float) -> str:
    """The lines a pair test prints: how many pairs passed, IoU per family, each failure."""
    lines = [f"\n{what}: {n - len(failures)} of {n} pairs morph with both ends at IoU >= {iou_min}"]
    for fam, values in ends.items():
        lines.append(f"  {fam}: {len(values)} ends, IoU min {min(values):.4f}, "
                     f"median {sorted(values)[len(values) // 2]:.4f}")
    lines.extend("  " + line for line in failures)
    return "\n".join(lines)
