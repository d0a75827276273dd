"""Raster output: PNG images and animated GIFs rendered from the SVG frames.

cairosvg renders each frame's SVG and Pillow encodes GIFs. Both are an
optional extra (``pip install 'regmorph[raster]'``) imported only when raster
output is asked for; without them :func:`require_raster` raises an
:class:`~morphcore.errors.InputError` that names the extra.

Output is deterministic: cairo's PNG encoder and Pillow's GIF encoder write
no timestamps, frames are quantised with the median-cut palette without
dithering, and the GIF is written without Pillow's frame optimisation.
Frames are drawn on an opaque background (white by default): GIF has only
one-bit transparency, which turns anti-aliased edges into fringes.
"""

from __future__ import annotations

import io

from morphcore.errors import InputError

__all__ = ["RASTER_HINT", "LOOP_MODES", "DEFAULT_WIDTH", "MAX_PIXELS", "require_raster",
           "png_bytes", "gif_bytes", "gif_delays"]

RASTER_HINT = "raster output needs the raster extra: pip install 'regmorph[raster]'"
#: ``--loop`` values; ``pingpong`` plays the frames forward, then back.
LOOP_MODES = ("once", "repeat", "pingpong")
#: Default width of raster output in pixels (the height follows the aspect ratio).
DEFAULT_WIDTH = 480
#: Largest raster image accepted (pixels per frame).
MAX_PIXELS = 16_000_000
#: Longest side cairo can draw (pixels).
MAX_SIDE = 32_767


def require_raster(source: str | None = None):
    """Import cairosvg and Pillow, or raise InputError naming the extra to install.

    Returns the ``(cairosvg, PIL.Image)`` modules.
    """
    try:
        import cairosvg
        from PIL import Image
    except (ImportError, OSError):  # OSError: cairosvg installed but libcairo missing
        raise InputError(RASTER_HINT, source=source) from None
    return cairosvg, Image


def _aspect(svg: str) -> float:
    """Height / width of ``svg``'s viewBox (1 when it has none)."""
    import re

    m = re.search(r'viewBox="([^"]+)"', svg)
    w = h = 1.0
    if m:
        vals = [float(v) for v in m.group(1).replace(",", " ").split()]
        if len(vals) == 4 and vals[2] > 0 and vals[3] > 0:
            w, h = vals[2], vals[3]
    return h / w


def fitted_width(svg: str, width: int) -> int:
    """``width``, or less so that the image fits :data:`MAX_SIDE` and :data:`MAX_PIXELS` (a filmstrip's PNG)."""
    a = _aspect(svg)
    limit = min(MAX_SIDE, MAX_SIDE / a, (MAX_PIXELS / a) ** 0.5)
    return max(1, min(int(width), int(limit)))


def _size(svg: str, width: int) -> tuple[int, int]:
    """Pixel size for ``svg`` at ``width`` pixels, keeping its viewBox aspect ratio."""
    height = max(1, int(round(width * _aspect(svg))))
    if max(width, height) > MAX_SIDE:
        raise InputError(f"a raster frame of {width} x {height} pixels is too large "
                         f"(the limit is {MAX_SIDE} pixels a side); use a smaller --width")
    if width * height > MAX_PIXELS:
        raise InputError(f"a raster frame of {width} x {height} pixels is too large "
                         f"(the limit is {MAX_PIXELS} pixels); use a smaller --width")
    return width, height


def png_bytes(svg: str, *, width: int = DEFAULT_WIDTH, background: str | None = "white",
              source: str | None = None) -> bytes:
    """Render one SVG document to PNG bytes, ``width`` pixels wide.

    ``background`` None keeps the transparent background.
    """
    cairosvg, _ = require_raster(source)
    w, h = _size(svg, width)
    return cairosvg.svg2png(bytestring=svg.encode("utf-8"), output_width=w, output_height=h,
                            background_color=background)


def gif_delays(count: int, frame_ms: float) -> list[int]:
    """Per-frame GIF delays in milliseconds, in whole centiseconds without drift.

    GIF stores delays in hundredths of a second; rounding each frame alone
    would make 30 fps (33.3 ms) play at 33 or 30 fps. Rounding the running
    total instead keeps the overall duration exact.

    Examples
    --------
    >>> gif_delays(6, 1000 / 30)
    [30, 40, 30, 30, 40, 30]
    """
    out, done = [], 0
    for i in range(1, count + 1):
        total = int(round(i * frame_ms / 10.0)) * 10
        out.append(max(10, total - done))
        done += out[-1]
    return out


def gif_bytes(svgs, *, frame_ms: float, loop: str = "repeat", width: int = DEFAULT_WIDTH,
              background: str = "white", source: str | None = None, progress=None) -> bytes:
    """An animated GIF of the SVG documents ``svgs`` (one per frame).

    Parameters
    ----------
    svgs : sequence of str
        Frames in playing order (for ``pingpong`` the caller passes them once:
        the return trip is added here, without repeating the end frames).
    frame_ms : float
        Time per frame in milliseconds.
    loop : {"once", "repeat", "pingpong"}
    width : int
        Pixel width; the height follows the aspect ratio of the first frame.
    progress : callable, optional
        Called with the number of frames rendered so far.
    """
    if loop not in LOOP_MODES:
        raise ValueError(f"{loop!r} is not a valid loop option, must be one of {', '.join(LOOP_MODES)}")
    cairosvg, Image = require_raster(source)
    svgs = list(svgs)
    w, h = _size(svgs[0], width)
    images = []
    for i, svg in enumerate(svgs):
        png = cairosvg.svg2png(bytestring=svg.encode("utf-8"), output_width=w, output_height=h,
                               background_color=background)
        with Image.open(io.BytesIO(png)) as im:
            rgb = im.convert("RGB")
        images.append(rgb.quantize(colors=255, method=Image.Quantize.MEDIANCUT,
                                   dither=Image.Dither.NONE))
        if progress is not None:
            progress(i + 1)
    if loop == "pingpong" and len(images) > 2:
        images = images + images[-2:0:-1]
    buf = io.BytesIO()
    extra = {} if loop == "once" else {"loop": 0}
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:],
                   duration=gif_delays(len(images), frame_ms), disposal=1, optimize=False, **extra)
    return buf.getvalue()
