"""Adaptive sampling next to the old fixed 400 samples and the frames' cost (issue 13): ``make bench``.

For a few real icons (tests/data/icons: MDI, Font Awesome, Material, Adwaita)
and glyphs (samples/: DejaVu), each morphed into another of its family, the
table gives the vertices and the time of sampling both drawings adaptively
(the default: each polygon within 1/1600 of the drawing's size of its curve,
exact turning numbers and corner signs kept) and with ``--samples 400`` (the
fixed count that was the default before), next to the time of closing all
60 frames of the default morph (Newton, morphcore.closing) and of the whole
60-frame morph (closing, placement, certificates). Sampling is timed as
``prepare_inputs`` (read, pair, sample) minus reading both files.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from helpers import Table, fmt_time, median_time

ROOT = Path(__file__).resolve().parents[1]
ICONS = ROOT / "tests" / "data" / "icons"
SAMPLES = ROOT / "samples"
FRAMES = 60
#: name, source, target.
PAIRS = [
    ("mdi bell -> bell-off", ICONS / "mdi" / "bell.svg", ICONS / "mdi" / "bell-off.svg"),
    ("mdi battery-20 -> 80", ICONS / "mdi" / "battery-20.svg", ICONS / "mdi" / "battery-80.svg"),
    ("fa bell -> cloud", ICONS / "fontawesome" / "regular-bell.svg", ICONS / "fontawesome" / "regular-cloud.svg"),
    ("fa chess-rook -> eye-slash", ICONS / "fontawesome" / "regular-chess-rook.svg",
     ICONS / "fontawesome" / "regular-eye-slash.svg"),
    ("adwaita bookmark -> undo", ICONS / "adwaita" / "actions-bookmark-new-symbolic.svg",
     ICONS / "adwaita" / "actions-edit-undo-symbolic.svg"),
    ("glyph S sans -> serif", SAMPLES / "dejavusans-S.svg", SAMPLES / "dejavuserif-S.svg"),
    ("glyph a sans -> serif", SAMPLES / "glyph-dejavusans-a.svg", SAMPLES / "glyph-dejavuserif-a.svg"),
    ("glyph a bold -> mono", SAMPLES / "glyph-dejavusans-bold-a.svg", SAMPLES / "glyph-dejavusansmono-a.svg"),
]


def _material_pair():
    """Two Material icons (the family's files differ between checkouts: the first two, sorted)."""
    files = sorted((ICONS / "material").glob("*.svg"))[:2]
    return [(f"material {files[0].stem} -> {files[1].stem}", *files)] if len(files) == 2 else []


def sampling_table(repeats: int = 3) -> Table:
    from io_svg.inputs import prepare_inputs
    from io_svg.read import read_shape
    from morphcore.closing import close_interpolated
    from morphcore.ideal import prepare
    from regmorph_cli.morph import run_pairs

    times = np.linspace(0.0, 1.0, FRAMES)
    tab = Table(["pair", "subpaths", "vertices adaptive", "vertices 400", "sample adaptive", "sample 400",
                 f"close {FRAMES} frames", f"morph {FRAMES} frames", "sample / close"])
    for name, src, tgt in PAIRS[:5] + _material_pair() + PAIRS[5:]:
        a, b = src.read_bytes(), tgt.read_bytes()
        t_read = median_time(lambda: (read_shape(a), read_shape(b)), repeats)
        t_adapt = median_time(lambda: prepare_inputs(a, b), repeats) - t_read
        t_fixed = median_time(lambda: prepare_inputs(a, b, samples=400), repeats) - t_read
        adaptive = prepare_inputs(a, b)
        fixed = prepare_inputs(a, b, samples=400)
        setups = [prepare(p.P0, p.P1) for p in adaptive.pairs]
        t_close = median_time(lambda: [close_interpolated(s.L0, s.L1, s.phi0, s.phi1, times) for s in setups],
                              repeats)
        t0 = time.perf_counter()
        run_pairs(adaptive, times)
        t_morph = time.perf_counter() - t0
        tab.row(name, len(adaptive.pairs), sum(len(p.P0) for p in adaptive.pairs),
                sum(len(p.P0) for p in fixed.pairs), fmt_time(max(t_adapt, 0.0)), fmt_time(max(t_fixed, 0.0)),
                fmt_time(t_close), fmt_time(t_morph), f"{max(t_adapt, 0.0) / t_close:.2f}")
    return tab
