"""Real icons, as a user morphs them (issue 11): random pairs within and across four families.

For each pair, ``regmorph morph`` runs with default options (two frames); frame 0
rendered by cairosvg at 128 px must match the source rendered in its own viewBox
(alpha silhouettes, IoU), and the last frame, seen through the box the target was
fitted into, must match the target rendered in its own viewBox. Pairs that do not
morph, or do not match, are listed with the reason in the test's output.
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

from .render import in_box, iou, placed_target_box, silhouette

pytest.importorskip("cairosvg", reason="the real-icon test renders with cairosvg: pip install 'regmorph[raster]'")

pytestmark = pytest.mark.icons

ICONS = Path(__file__).resolve().parents[1] / "data" / "icons"
FAMILIES = ("mdi", "fontawesome", "material", "adwaita")
#: Pairs per run, drawn with this seed (the seed of the icon sample, tests/data/icons/README.md).
PAIRS, SEED = 200, 2026
#: Both ends must match their icon this well (intersection over union of 128 px silhouettes).
IOU_MIN = 0.98
#: Share of pairs that must morph with both ends matching (the issue's 0.97). Measured 0.985
#: (197 / 200; every morphed pair has both ends at IoU >= 0.99): the 3 left are real cusps,
#: refused by the spec (mdi fast-forward-30 twice, fishbowl).
PASS_RATE_MIN = 0.97


def _pairs():
    files = {f: sorted((ICONS / f).glob("*.svg")) for f in FAMILIES}
    rng = random.Random(SEED)
    out = []
    for _ in range(PAIRS):
        a, b = rng.choice(FAMILIES), rng.choice(FAMILIES)
        out.append((rng.choice(files[a]), rng.choice(files[b])))
    return out


def test_real_icon_pairs_morph_and_both_ends_look_like_the_icons(tmp_path):
    runner = CliRunner()
    failures, per_family = [], {f: [] for f in FAMILIES}
    for a, b in _pairs():
        frames, report = tmp_path / "f_%d.svg", tmp_path / "r.json"
        result = runner.invoke(main, ["morph", str(a), str(b), "--frames", "2", "-q", "-o", str(frames),
                                      "--report", str(report)])
        name = f"{a.parent.name}/{a.name} -> {b.parent.name}/{b.name}"
        if result.exit_code != 0:
            failures.append(f"{name}: {(result.stderr or str(result.exception)).strip()}")
            continue
        first = (tmp_path / "f_0.svg").read_bytes()
        last = in_box((tmp_path / "f_1.svg").read_bytes(), placed_target_box(json.loads(report.read_text())))
        i0 = iou(silhouette(first), silhouette(a.read_bytes()))
        i1 = iou(silhouette(last), silhouette(b.read_bytes()))
        per_family[a.parent.name].append(i0)
        per_family[b.parent.name].append(i1)
        if min(i0, i1) < IOU_MIN:
            failures.append(f"{name}: IoU of frame 0 {i0:.3f}, of the last frame {i1:.3f}")
    rate = 1 - len(failures) / PAIRS
    print(f"\nreal icons: {PAIRS - len(failures)} of {PAIRS} pairs morph with both ends at IoU >= {IOU_MIN}")
    for fam, values in per_family.items():
        if values:
            print(f"  {fam}: {len(values)} ends, IoU min {min(values):.4f}, "
                  f"median {sorted(values)[len(values) // 2]:.4f}")
    for line in failures:
        print("  " + line)
    assert rate >= PASS_RATE_MIN, "\n".join(failures)
