"""Reading whole drawings next to the cost of a frame (issue 11): ``make bench`` section 10.

A 10-layer drawing is put together from ten real Adwaita icons
(tests/data/icons/adwaita), each in its own cell of a 4 x 3 grid with its own
fill colour, so that it reads as ten layers of several subpaths each; it is
morphed into the same icons in another order. The table gives the time to
read both files (walk, styles, outlines, layers), to read and sample them
(what ``morph`` does before the first frame), and the morph's cost per frame.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import numpy as np

from helpers import Table, fmt_time, median_time

ROOT = Path(__file__).resolve().parents[1]
ADWAITA = ROOT / "tests" / "data" / "icons" / "adwaita"
ICONS = ["actions-bookmark-new-symbolic.svg", "actions-edit-clear-symbolic.svg", "actions-edit-redo-symbolic.svg",
         "actions-edit-undo-symbolic.svg", "actions-format-justify-center-symbolic.svg",
         "actions-format-justify-right-symbolic.svg", "actions-insert-image-symbolic.svg",
         "actions-mail-mark-junk-symbolic.svg", "actions-document-revert-rtl-symbolic.svg",
         "places-folder-symbolic.svg"]
COLOURS = ["#e01b24", "#ff7800", "#f6d32d", "#33d17a", "#3584e4", "#9141ac", "#986a44", "#5e5c64",
           "#1c71d8", "#c01c28"]


def _drawing(order: list[int]) -> bytes:
    """ten icons in a grid, icon k painted COLOURS[k] (its own opacities kept)."""
    cells = []
    for slot, k in enumerate(order):
        text = (ADWAITA / ICONS[k]).read_text()
        body = text[text.index(">", text.index("<svg")) + 1:text.rindex("</svg>")]
        body = re.sub(r'fill="#[0-9a-fA-F]{3,6}"', "", body)
        x, y = 20 * (slot % 4), 20 * (slot // 4)
        cells.append(f'<g transform="translate({x} {y})" fill="{COLOURS[k]}">{body}</g>')
    return ('<svg xmlns="http://www.w3.org/2000/svg" width="80" height="60" viewBox="0 0 80 60">'
            + "".join(cells) + "</svg>").encode()


def drawing_table(repeats: int = 5, frames: int = 60) -> Table:
    from regmorph_cli.morph import run_pairs
    from io_svg.inputs import prepare_inputs
    from io_svg.read import read_shape

    a, b = _drawing(list(range(10))), _drawing(list(range(9, -1, -1)))
    shape = read_shape(a)
    times = np.linspace(0.0, 1.0, frames)
    t_read = median_time(lambda: (read_shape(a), read_shape(b)), repeats)
    t_prep = median_time(lambda: prepare_inputs(a, b), repeats)
    inputs = prepare_inputs(a, b)
    t0 = time.perf_counter()
    run_pairs(inputs, times)
    t_morph = time.perf_counter() - t0
    per_frame = t_morph / frames
    n = sum(len(p.P0) for p in inputs.pairs)
    tab = Table(["drawing", "layers", "subpaths", "vertices", "read both", "read + sample",
                 "morph per frame", "read + sample / 60 frames"])
    tab.row("10 Adwaita icons", str(len(shape.layers)), str(len(shape.subpaths)), str(n), fmt_time(t_read),
            fmt_time(t_prep), fmt_time(per_frame), f"{t_prep / t_morph:.1%}")
    return tab
