"""Size of the default animated SVG of the bundled sample pairs, and what it costs in fidelity.

For every pair of the README's sample commands (and the batch Makefile's), this
morphs with the default options and with ``--samples 4000 --precision 8`` (the
dense reference), renders every keyframe of both animations at 512 px with
cairosvg (each frame as a static SVG) and reports the smallest IoU over the
frames of the pixels' coverage (the criterion, >= 0.995) and of the
thresholded silhouettes, next to the size the same command gave before issue
13. ``python bench/output_size.py``, and section 14 of ``make bench``; it needs
the raster extra (cairosvg, Pillow). tests/cli/test_output_size.py asserts the
sizes (a third of before at most) and the coverage IoU on five pairs.
"""

from __future__ import annotations

import functools
import gzip
import io
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from helpers import Table  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
REGMORPH = str(Path(sys.executable).parent / "regmorph")
RASTER_PX = 512

#: name, source, target, extra options: the README's and samples/batch's pairs.
PAIRS = [
    ("star-pentagon", "bootstrap-star-fill.svg", "bootstrap-pentagon-fill.svg", []),
    ("S", "dejavusans-S.svg", "dejavuserif-S.svg", []),
    ("O", "dejavusans-O.svg", "dejavuserif-O.svg", []),
    ("bars", "si-elevenlabs.svg", "si-simpleanalytics.svg", ["--unpaired", "shrink"]),
    ("anchors-S", "anchors-dejavusans-S.svg", "anchors-dejavuserif-S.svg", ["--correspondence", "anchors"]),
    ("snake-plain", "snake-a.svg", "snake-b.svg", ["--correspondence", "anchors"]),
    ("snake-diagonals", "snake-a.svg", "snake-b.svg", ["--diagonal", "belly:back", "--show-diagonals"]),
    ("bspline", "bspline-plus.svg", "bspline-trefoil.svg", ["--bspline", "3"]),
    ("limacon", "fig12-limacon-a.svg", "fig12-limacon-b.svg", ["--allow-flips"]),
    ("caret-lightning", "bootstrap-caret-up-fill.svg", "bootstrap-lightning-charge-fill.svg", []),
    ("a", "glyph-dejavusans-a.svg", "glyph-dejavuserif-a.svg", []),
    ("bold-mono-a", "glyph-dejavusans-bold-a.svg", "glyph-dejavusansmono-a.svg", []),
]

#: Bytes of the same outputs before issue 13 (main at 6c458cf, default options).
BEFORE = {"star-pentagon": 373842, "S": 377318, "O": 733532, "bars": 1138349, "anchors-S": 374504,
          "snake-plain": 364182, "snake-diagonals": 367736, "bspline": 65414, "limacon": 371129,
          "caret-lightning": 365654, "a": 746585, "bold-mono-a": 746738}


def morph(src: str, tgt: str, extra: list[str], out: Path) -> bytes:
    subprocess.run([REGMORPH, "morph", str(ROOT / "samples" / src), str(ROOT / "samples" / tgt), *extra,
                    "-q", "-o", str(out)], check=True)
    return out.read_bytes()


def frames(svg: str) -> tuple[str, list[list[tuple[str, str]]]]:
    """The viewBox and, per keyframe, (d, fill-rule) of every animated or static path."""
    box = re.search(r'viewBox="([^"]+)"', svg).group(1)
    per_path = []
    for m in re.finditer(r"<path\b([^>]*?)(/>|>(.*?)</path>)", svg, re.S):
        attrs, body = m.group(1), m.group(3) or ""
        if 'fill="none"' in attrs:
            continue  # diagonals drawn as strokes: not part of the silhouette
        rule = re.search(r'fill-rule="([^"]+)"', attrs)
        rule = rule.group(1) if rule else "nonzero"
        anim = re.search(r'<animate[^>]*attributeName="d"[^>]*values="([^"]+)"', body)
        ds = anim.group(1).split(";") if anim else [re.search(r'\bd="([^"]+)"', attrs).group(1)]
        per_path.append([(d, rule) for d in ds])
    T = max(len(p) for p in per_path)
    return box, [[p[min(f, len(p) - 1)] for p in per_path] for f in range(T)]


def coverage(box: str, paths: list[tuple[str, str]]) -> np.ndarray:
    """Alpha in [0, 1] of ``paths`` filled black, drawn in ``box`` at RASTER_PX on the longer side."""
    return _coverage(box, tuple(paths), RASTER_PX)


@functools.lru_cache(maxsize=128)  # each frame is compared twice: thresholded and by coverage
def _coverage(box: str, paths: tuple, px: int) -> np.ndarray:
    import cairosvg
    from PIL import Image

    x, y, w, h = (float(v) for v in box.split())
    k = px / max(w, h)
    body = "".join(f'<path d="{d}" fill="#000" fill-rule="{r}"/>' for d, r in paths)
    doc = (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{box}" width="{w * k:.0f}" '
           f'height="{h * k:.0f}">{body}</svg>')
    png = cairosvg.svg2png(bytestring=doc.encode())
    return (np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))[:, :, 3] / 255.0).astype(np.float32)


def silhouette(box: str, paths: list[tuple[str, str]]) -> np.ndarray:
    """The pixels more than half covered."""
    return coverage(box, paths) > 127 / 255


def frame_ious(svg: str, ref: str, soft: bool = False) -> list[float]:
    """IoU of the silhouettes of every keyframe of ``svg`` and of ``ref`` (each in its own viewBox).

    ``soft``: of the pixels' coverage instead (sum of min over sum of max), which a
    sub-pixel move changes in proportion; a thresholded silhouette loses a whole column
    of pixels when a straight edge crosses their centres, whatever little it moves.
    """
    box, fa = frames(svg)
    ref_box, fb = frames(ref)
    out = []
    for a, b in zip(fa, fb):
        A, B = coverage(box, a), coverage(ref_box, b)
        if not soft:
            A, B = A > 127 / 255, B > 127 / 255
        union = np.maximum(A, B).sum()
        out.append(float(np.minimum(A, B).sum() / union) if union else 1.0)
    return out


def output_size_table() -> Table:
    """Before and after bytes, their ratio, the gzipped size and the smallest IoUs per pair.

    "min coverage IoU" is against ``--samples 4000 --precision 8`` (``--precision 8`` alone for
    ``--bspline``, which is not sampled; the issue's criterion:
    sampling and rounding together, on the pixels' coverage, see :func:`frame_ious`);
    "rounding only" against ``--precision 8`` with the default sampling, which separates
    what the lean number format costs from what the sampling does to the morph itself.
    The last two columns are the same for thresholded silhouettes.
    """
    tab = Table(["pair", "before", "after", "ratio", "gzipped", "min coverage IoU", "rounding only (coverage)",
                 "min silhouette IoU", "rounding only (silhouette)"])
    with tempfile.TemporaryDirectory() as tmp:
        for name, src, tgt, extra in PAIRS:
            out = morph(src, tgt, extra, Path(tmp) / f"{name}.svg")
            dense = [] if "--bspline" in extra else ["--samples", "4000"]  # B-splines are not sampled
            ref = morph(src, tgt, [*extra, *dense, "--precision", "8"], Path(tmp) / f"{name}-ref.svg")
            fine = morph(src, tgt, [*extra, "--precision", "8"], Path(tmp) / f"{name}-fine.svg")
            ious = [min(frame_ious(out.decode(), other.decode(), soft)) for soft in (True, False)
                    for other in (ref, fine)]
            tab.row(name, f"{BEFORE[name]:,}", f"{len(out):,}", f"{len(out) / BEFORE[name]:.3f}",
                    f"{len(gzip.compress(out)):,}", *(f"{v:.4f}" for v in ious))
    return tab


def main() -> None:
    print(output_size_table())


if __name__ == "__main__":
    main()
