"""``--fit`` places the target in the source's box with ``--diagonal`` and ``--bspline`` too.

The target is drawn again at twice its size (a ``scale(2)`` group and a viewBox
twice as large): fitted by its viewBox (the default) the morph is the one of the
original target to the byte (a power of two scales exactly); with ``--fit
none`` the target is taken in its own, doubled coordinates and the morph differs.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from regmorph_cli.main import main

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
MODES = {
    "diagonal": ("snake-a.svg", "snake-b.svg", ["--diagonal", "belly:back"]),
    "bspline": ("bspline-plus.svg", "bspline-trefoil.svg", ["--bspline", "3"]),
}


def doubled(src: Path, dst: Path) -> Path:
    text = src.read_text()
    box = re.search(r'viewBox="([^"]+)"', text)
    text = text.replace(box.group(0), 'viewBox="' + " ".join(f"{2 * float(v):g}" for v in box.group(1).split()) + '"')
    text = re.sub(r"(<svg[^>]*>)", r'\1<g transform="scale(2)">', text, count=1).replace("</svg>", "</g></svg>")
    dst.write_text(text)
    return dst


def run(tmp_path, source, target, mode_args, out, *more):
    r = CliRunner().invoke(main, ["morph", str(source), str(target), *mode_args, "--frames", "5", "-q",
                                  "-o", str(out), *more])
    assert r.exit_code == 0, r.output
    return out.read_text()


@pytest.mark.parametrize("mode", sorted(MODES))
def test_fit_places_the_target_in_every_mode(tmp_path, mode):
    source, target, args = MODES[mode]
    big = doubled(SAMPLES / target, tmp_path / f"big-{target}")
    original = run(tmp_path, SAMPLES / source, SAMPLES / target, args, tmp_path / "original.svg")
    fitted = run(tmp_path, SAMPLES / source, big, args, tmp_path / "fitted.svg")
    assert fitted == original
    as_is = run(tmp_path, SAMPLES / source, big, args, tmp_path / "as-is.svg", "--fit", "none")
    assert as_is != original
