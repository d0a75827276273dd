"""Real icons, as a user morphs them (issue 11): random pairs within and across four families.

For each pair, ``regmorph morph`` runs with default options (two frames); frame 0
rendered by cairosvg at 128 px must match the source rendered in its own viewBox
(alpha silhouettes, IoU), and the last frame, seen through the box the target was
fitted into, must match the target rendered in its own viewBox. Pairs that do not
morph, or do not match, are listed with the reason in the test's output.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from .pairs import morph_pairs, summary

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
    failures, ends = morph_pairs(_pairs(), tmp_path, IOU_MIN)
    rate = 1 - len(failures) / PAIRS
    print(summary("real icons", PAIRS, failures, ends, IOU_MIN))
    assert rate >= PASS_RATE_MIN, "\n".join(failures)
