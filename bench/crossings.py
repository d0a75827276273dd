"""Section 7 of ``make bench``: the crossing-free mode's cost per frame next to the plain morph's.

For n = 512 and 2000 samples and T = 60 frames, on a pair whose plain morph
does not cross itself (star -> pentagon: the mode costs one detection pass)
and on one whose plain morph does (Adwaita undo -> redo: the mode searches
start shifts and automatic diagonals). Medians of a few runs.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from helpers import Table, fmt_time, median_time

ROOT = Path(__file__).resolve().parent.parent
PAIRS = {
    "star -> pentagon": (ROOT / "samples" / "bootstrap-star-fill.svg", ROOT / "samples" / "bootstrap-pentagon-fill.svg"),
    "undo -> redo": (ROOT / "tests/data/icons/adwaita/actions-edit-undo-symbolic.svg",
                     ROOT / "tests/data/icons/adwaita/actions-edit-redo-symbolic.svg"),
}


def crossings_table(sizes=(512, 2000), T: int = 60, repeats: int = 3) -> Table:
    from io_svg.inputs import prepare_inputs
    from morphcore.crossing_free import avoid_crossings
    from morphcore.intersections import self_intersections
    from morphcore.pipeline import morph

    tab = Table(["pair", "n", "T", "plain / frame", "detect / frame", "avoid / frame", "avoid / plain",
                 "method", "crossing frames plain -> avoid"])
    times = np.linspace(0.0, 1.0, T)
    for label, (a, b) in PAIRS.items():
        for n in sizes:
            pair = prepare_inputs(a, b, samples=n).pairs[0]
            P0, P1 = pair.P0, pair.P1
            plain = median_time(lambda: morph(P0, P1, times), repeats)
            m = morph(P0, P1, times)
            detect = median_time(lambda: self_intersections(m.frames), repeats)
            avoid = median_time(lambda: avoid_crossings(P0, P1, times), 1 if label != "star -> pentagon" else repeats)
            _, rep = avoid_crossings(P0, P1, times)
            tab.row(label, len(P0), T, fmt_time(plain / T), fmt_time(detect / T), fmt_time(avoid / T),
                    f"{avoid / plain:.2f}x", rep.method, f"{rep.plain_frames} -> {len(rep.frames)}")
    return tab
