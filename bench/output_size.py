"""Size of the default animated SVG of the bundled sample pairs, and what it costs in fidelity.

For every pair of the README's sample commands (and the batch Makefile's), this
morphs with the default options and with ``--samples 4000 --precision 8`` (the
dense reference), renders every keyframe of both animations at 512 px with
cairosvg, thresholds the alpha channel into a silhouette and reports the
largest 1 - IoU over the frames. ``python bench/output_size.py`` (part of
``make bench``); it needs the raster extra (cairosvg, Pillow).
"""

from __future__ import annotations

import gzip
import io
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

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


def silhouette(box: str, paths: list[tuple[str, str]]) -> np.ndarray:
    import cairosvg
    from PIL import Image

    x, y, w, h = (float(v) for v in box.split())
    k = RASTER_PX / max(w, h)
    body = "".join(f'<path d="{d}" fill="#000" fill-rule="{r}"/>' for d, r in paths)
    doc = (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{box}" width="{w * k:.0f}" '
           f'height="{h * k:.0f}">{body}</svg>')
    png = cairosvg.svg2png(bytestring=doc.encode())
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))[:, :, 3] > 127


def worst_iou_loss(svg: str, ref: str) -> float:
    box, fa = frames(svg)
    _, fb = frames(ref)
    worst = 0.0
    for a, b in zip(fa, fb):
        A, B = silhouette(box, a), silhouette(box, b)
        union = np.logical_or(A, B).sum()
        if union:
            worst = max(worst, 1 - np.logical_and(A, B).sum() / union)
    return worst


def main() -> None:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, src, tgt, extra in PAIRS:
            out = morph(src, tgt, extra, Path(tmp) / f"{name}.svg")
            ref = morph(src, tgt, [*extra, "--samples", "4000", "--precision", "8"], Path(tmp) / f"{name}-ref.svg")
            loss = worst_iou_loss(out.decode(), ref.decode())
            rows.append((name, BEFORE[name], len(out), len(gzip.compress(out)), loss))
    print(f"{'pair':<17}{'before':>10}{'after':>10}{'ratio':>8}{'gzipped':>10}{'max 1-IoU':>11}")
    for name, before, after, gz, loss in rows:
        print(f"{name:<17}{before:>10}{after:>10}{after / before:>8.3f}{gz:>10}{loss:>11.4f}")


if __name__ == "__main__":
    main()
