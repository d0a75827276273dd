"""What a user sees: SVG documents rendered by cairosvg, as alpha silhouettes or colours."""

from __future__ import annotations

import io
import re

import numpy as np

#: Pixels per side of every rendering compared.
SIZE = 128
#: Alpha above this (of 255) counts as drawn.
ALPHA_CUT = 127


def rgba(svg: bytes, size: int = SIZE) -> np.ndarray:
    """(size, size, 4) uint8 rendering of ``svg`` scaled into a size x size square."""
    import cairosvg
    from PIL import Image

    png = cairosvg.svg2png(bytestring=svg, output_width=size, output_height=size)
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def silhouette(svg: bytes, size: int = SIZE) -> np.ndarray:
    return rgba(svg, size)[..., 3] > ALPHA_CUT


def iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.count_nonzero(a | b)
    return np.count_nonzero(a & b) / union if union else 1.0


def over_grey(img: np.ndarray) -> np.ndarray:
    """RGB of an RGBA image composited over mid grey (so white and transparent differ)."""
    a = img[..., 3:4] / 255.0
    return img[..., :3] * a + 128.0 * (1 - a)


def colour_mismatch(a: np.ndarray, b: np.ndarray, tol: float = 64.0) -> float:
    """Fraction of pixels whose composited colours differ by more than ``tol`` (sum over channels)."""
    return float(np.mean(np.abs(over_grey(a) - over_grey(b)).sum(axis=-1) > tol))


def in_box(svg: bytes, box) -> bytes:
    """``svg`` with its root viewBox replaced by ``box`` and its width/height left out."""
    text = svg.decode()
    head, rest = text[:text.index(">")], text[text.index(">"):]
    head = re.sub(r'\sviewBox="[^"]*"', " viewBox=\"%r %r %r %r\"" % tuple(float(v) for v in box), head, count=1)
    head = re.sub(r'\s(width|height)="[^"]*"', "", head)
    return (head + rest).encode()


def placed_target_box(report: dict) -> tuple[float, float, float, float]:
    """Where ``--fit`` put the target's box in the source's coordinates (from the JSON report)."""
    fit = report["fit"]
    s, (tx, ty) = fit["scale"], fit["translate"]
    x, y, w, h = fit["target_box"]
    return (s * x + tx, s * y + ty, s * w, s * h)
