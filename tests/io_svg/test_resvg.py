"""Conformance against resvg's own test files (tests/data/resvg, MIT licence).

Every SVG of the suite is run through the reader and classified:

- **read**: ``read_shape`` returned a shape;
- **refused**: it raised :class:`InputError` (the documented error; any other
  exception fails the test).

For files that draw a single filled shape (exactly one closed shape element with
a fill, that fill green as resvg's tests use for "this must be visible", no
``url(...)`` paint, no opacity), the shape that was read is sampled, rasterised
on the reference PNG's pixel grid (viewBox mapping and preserveAspectRatio
applied) with its own fill rule, and compared with the green pixels of resvg's
reference PNG: intersection-over-union must reach :data:`IOU_MIN`, except for
the files listed in ``tests/data/resvg/DISAGREEMENTS.md`` (read by this test,
so the list and the test cannot drift apart).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from io_svg.read import read_shape, read_shapes
from io_svg.sample import sample_pair
from io_svg.transform import apply
from morphcore.errors import InputError

from .raster import fill_polygons, read_png

SUITE = Path(__file__).resolve().parents[1] / "data" / "resvg"
FILES = sorted(SUITE.rglob("*.svg"))
#: Minimum intersection-over-union of our silhouette and resvg's.
IOU_MIN = 0.9
#: Uniform samples per subpath when rasterising (corners come on top).
RASTER_SAMPLES = 1000


def _known_disagreements() -> dict[str, str]:
    text = (SUITE / "DISAGREEMENTS.md").read_text()
    return {m.group(1): m.group(2).strip() for m in re.finditer(r"^- `([^`]+)`: (.*)$", text, re.M)}


def _listed_refusals() -> set[str]:
    text = (SUITE / "DISAGREEMENTS.md").read_text()
    section = text.split("## Files regmorph refuses", 1)[1]
    return set(re.findall(r"^- `([^`]+)`:", section, re.M))


def _green(img: np.ndarray) -> np.ndarray:
    r, g, b, a = (img[..., i].astype(int) for i in range(4))
    return (a > 127) & (g > 64) & (g > r + 40) & (g > b + 40)


def _single_filled_shape(path: Path):
    """The one filled shape the file draws, or None when the file is not of that kind."""
    text = path.read_text(errors="replace")
    if "url(" in text or "opacity" in text or "<use" in text or "<image" in text or "<text" in text:
        return None
    try:
        shapes = read_shapes(path)
    except InputError:
        return None
    filled = [s for s in shapes if s.style.fill.strip() != "none"]
    if len(filled) != 1 or filled[0].style.fill != "#008000":  # green
        return None
    return filled[0]


def _iou(path: Path, shape) -> float:
    img = read_png(path.with_suffix(".png"))
    h, w = img.shape[:2]
    vw, vh = shape.document.size()
    M = np.diag([w / vw, h / vh, 1.0]) @ shape.document.to_viewport()
    polys = [apply(M, sample_pair(p, p, samples=RASTER_SAMPLES, align="none").P0) for p in shape.subpaths]
    ours = fill_polygons(polys, w, h, shape.style.fill_rule)
    ref = _green(img)
    union = np.count_nonzero(ours | ref)
    return np.count_nonzero(ours & ref) / union if union else 1.0


def test_suite_present():
    assert len(FILES) > 200, f"resvg suite missing under {SUITE}"


def test_every_file_is_read_or_refused_cleanly():
    read, refused = [], []
    for f in FILES:
        try:
            read_shape(f)
            read.append(f)
        except InputError as exc:
            assert str(exc).startswith(str(f)), f"{f}: error does not name the file: {exc}"
            refused.append(f)
        # anything else propagates and fails the test: a crash, not a documented refusal
    print(f"\nresvg: {len(FILES)} files, {len(read)} read, {len(refused)} refused with InputError")
    assert len(read) + len(refused) == len(FILES)
    listed = _listed_refusals()
    got = {str(f.relative_to(SUITE)) for f in refused}
    assert got == listed, f"refused but not listed: {sorted(got - listed)}; listed but read: {sorted(listed - got)}"


def test_single_filled_shapes_match_reference():
    known = _known_disagreements()
    compared, passed, disagree, unexpected = 0, 0, [], []
    for f in FILES:
        shape = _single_filled_shape(f)
        if shape is None:
            continue
        compared += 1
        iou = _iou(f, shape)
        rel = str(f.relative_to(SUITE))
        if iou >= IOU_MIN:
            passed += 1
            if rel in known:
                unexpected.append(f"{rel}: listed as a disagreement but IoU {iou:.3f} passes; update DISAGREEMENTS.md")
        else:
            disagree.append(rel)
            if rel not in known:
                unexpected.append(f"{rel}: IoU {iou:.3f} < {IOU_MIN}")
    print(f"\nresvg: {compared} single filled shapes compared, {passed} IoU >= {IOU_MIN}, "
          f"{len(disagree)} known disagreements")
    assert compared > 50
    assert not unexpected, "\n".join(unexpected)


@pytest.mark.parametrize("name", sorted(_known_disagreements()))
def test_disagreements_list_names_real_files(name):
    assert (SUITE / name).exists()
