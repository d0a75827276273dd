"""io_svg.raster: PNG and GIF from SVG, deterministic, and a clear error without the extra."""

from __future__ import annotations

import io
import sys

import numpy as np
import pytest

from io_svg.raster import RASTER_HINT, gif_bytes, gif_delays, png_bytes, require_raster
from morphcore.errors import InputError

try:
    from PIL import Image
    import cairosvg  # noqa: F401

    HAVE = True
except (ImportError, OSError):
    HAVE = False
needs_raster = pytest.mark.skipif(not HAVE, reason="needs the raster extra (cairosvg, Pillow)")


def square_svg(size: float, colour="black") -> str:
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50" viewBox="0 0 20 10">'
            f'<rect x="0" y="0" width="{size}" height="{size}" fill="{colour}"/></svg>')


@pytest.mark.parametrize("count,ms,expected", [
    (6, 1000 / 30, [30, 40, 30, 30, 40, 30]),
    (3, 50, [50, 50, 50]),
    (2, 1, [10, 10]),  # GIF's shortest delay is one centisecond
    (4, 125, [120, 130, 130, 120]),  # halves round to even; the total stays 500
])
def test_gif_delays_keep_the_total(count, ms, expected):
    assert gif_delays(count, ms) == expected


@pytest.mark.parametrize("module", ["cairosvg", "PIL"])
def test_missing_extra_names_it(monkeypatch, module):
    monkeypatch.setitem(sys.modules, module, None)
    with pytest.raises(InputError, match=r"raster output needs the raster extra: pip install 'regmorph\[raster\]'") as err:
        require_raster(source="out.gif")
    assert str(err.value) == f"out.gif: {RASTER_HINT}"


@needs_raster
def test_png_size_follows_the_viewbox_and_is_deterministic():
    png = png_bytes(square_svg(10), width=80)
    im = Image.open(io.BytesIO(png))
    assert im.size == (80, 40)
    grey = np.asarray(im.convert("L"))
    assert (grey < 128).mean() == pytest.approx(0.5, abs=0.02)  # 10 x 10 of 20 x 10
    assert png_bytes(square_svg(10), width=80) == png


@needs_raster
def test_png_too_large():
    with pytest.raises(InputError, match="too large"):
        png_bytes(square_svg(1), width=8000 * 2)


@needs_raster
@pytest.mark.parametrize("loop,frames,has_loop", [("repeat", 3, True), ("once", 3, False),
                                                   ("pingpong", 4, True)])
def test_gif(loop, frames, has_loop):
    svgs = [square_svg(s, c) for s, c in [(2, "red"), (5, "black"), (9, "blue")]]
    data = gif_bytes(svgs, frame_ms=100, loop=loop, width=40)
    im = Image.open(io.BytesIO(data))
    assert im.n_frames == frames and im.size == (40, 20)
    assert ("loop" in im.info) is has_loop
    filled = []
    for k in range(im.n_frames):
        im.seek(k)
        filled.append(int((np.asarray(im.convert("L")) < 200).sum()))
    assert filled[0] < filled[1] < filled[2]
    if loop == "pingpong":
        assert filled[3] == filled[1]
    assert gif_bytes(svgs, frame_ms=100, loop=loop, width=40) == data


def test_gif_bad_loop():
    with pytest.raises(ValueError, match="'twice' is not a valid loop option"):
        gif_bytes([square_svg(1)], frame_ms=10, loop="twice")
