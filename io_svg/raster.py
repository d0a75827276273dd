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
import struct

from morphcore.errors import InputError

__all__ = ["RASTER_HINT", "LOOP_MODES", "DEFAULT_WIDTH", "MAX_PIXELS", "require_raster",
           "png_bytes", "gif_bytes", "write_gif", "gif_delays", "fitted_width", "MAX_SIDE",
           "MAX_RASTER_PIXELS", "check_raster_job"]

RASTER_HINT = "raster output needs the raster extra: pip install 'regmorph[raster]'"
#: ``--loop`` values; ``pingpong`` plays the frames forward, then back.
LOOP_MODES = ("once", "repeat", "pingpong")
#: Default width of raster output in pixels (the height follows the aspect ratio).
DEFAULT_WIDTH = 480
#: Largest raster image accepted (pixels per frame).
MAX_PIXELS = 16_000_000
#: Longest side cairo can draw (pixels).
MAX_SIDE = 32_767
#: Most pixels one run may render (frames x pixels per frame): rendering, quantising
#: and encoding run at about 8 million pixels per CPU second on the project's machine
#: (bench/limits.py: 240 million took 29 s), so this keeps a raster job near 15 s.
MAX_RASTER_PIXELS = 125_000_000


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


def check_raster_job(svg: str, width: int, count: int, what: str, source: str | None = None) -> None:
    """Refuse ``count`` raster frames of ``svg``'s size at ``width`` above :data:`MAX_RASTER_PIXELS`."""
    w, h = _size(svg, width)
    total = count * w * h
    if total > MAX_RASTER_PIXELS:
        from morphcore.errors import LimitError

        raise LimitError(f"{what} of {count} frames of {w} x {h} pixels is {total} pixels, above the limit "
                         f"of {MAX_RASTER_PIXELS}; use fewer --frames or a smaller --width", source=source)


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
    """An animated GIF of the SVG documents ``svgs`` (one per frame), as bytes.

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
    svgs = list(svgs)
    buf = io.BytesIO()
    write_gif(buf, svgs, count=len(svgs), frame_ms=frame_ms, loop=loop, width=width, background=background,
              source=source, progress=progress)
    return buf.getvalue()


def write_gif(fh, svgs, *, count: int, frame_ms: float, loop: str = "repeat", width: int = DEFAULT_WIDTH,
              background: str = "white", source: str | None = None, progress=None) -> None:
    """Stream an animated GIF of ``count`` SVG frames to the binary file ``fh``.

    One frame at a time is rendered (cairosvg), quantised to its own 255-colour
    palette (median cut, no dithering) and LZW-encoded (Pillow, as a one-frame
    GIF whose image block is copied here with its palette as the frame's local
    colour table), so memory stays that of one frame whatever the count: 100
    frames at 4000 px no longer hold 3.6 GB. ``pingpong`` keeps the encoded
    (compressed) frames to play them back. The delays are
    :func:`gif_delays`: whole centiseconds whose running total follows the
    exact times, so the frames from the first to the last take exactly
    ``(count - 1) x frame_ms`` to the centisecond.
    """
    if loop not in LOOP_MODES:
        raise ValueError(f"{loop!r} is not a valid loop option, must be one of {', '.join(LOOP_MODES)}")
    cairosvg, Image = require_raster(source)
    total = count + (count - 2 if loop == "pingpong" and count > 2 else 0)
    delays = [d // 10 for d in gif_delays(total, frame_ms)]  # centiseconds
    size = None
    kept: list[bytes] = []
    shown = 0
    for i, svg in enumerate(svgs):
        if size is None:
            check_raster_job(svg, width, total, "a GIF", source)
            size = _size(svg, width)
            fh.write(_gif_head(*size, loop != "once"))
        png = cairosvg.svg2png(bytestring=svg.encode("utf-8"), output_width=size[0], output_height=size[1],
                               background_color=background)
        with Image.open(io.BytesIO(png)) as im:
            frame = im.convert("RGB").quantize(colors=255, method=Image.Quantize.MEDIANCUT,
                                               dither=Image.Dither.NONE)
        one = io.BytesIO()
        frame.save(one, format="GIF", optimize=False)
        block = _image_block(one.getvalue())
        fh.write(_control(delays[shown]) + block)
        shown += 1
        if loop == "pingpong" and 0 < i < count - 1:
            kept.append(block)
        if progress is not None:
            progress(i + 1)
    if size is None:
        raise ValueError("a GIF needs at least one frame")
    if loop == "pingpong" and count > 2:
        for block in reversed(kept):
            fh.write(_control(delays[shown]) + block)
            shown += 1
    fh.write(b"\x3b")  # trailer


def _gif_head(width: int, height: int, looping: bool) -> bytes:
    """GIF89a header and logical screen (no global colour table), and the NETSCAPE loop extension."""
    head = b"GIF89a" + struct.pack("<HHBBB", width, height, 0, 0, 0)
    if looping:
        head += b"\x21\xff\x0bNETSCAPE2.0\x03\x01" + struct.pack("<H", 0) + b"\x00"
    return head


def _control(centiseconds: int) -> bytes:
    """Graphic control extension: the frame's delay, disposal 1 (leave it in place), no transparency."""
    return b"\x21\xf9\x04" + struct.pack("<BHB", 1 << 2, centiseconds, 0) + b"\x00"


def _image_block(gif: bytes) -> bytes:
    """The image of a one-frame GIF, its global colour table moved in as the local one."""
    packed = gif[10]
    pos = 13
    table = b""
    if packed & 0x80:
        n = 3 * (2 << (packed & 0x07))
        table, pos = gif[pos:pos + n], pos + n
    while gif[pos] == 0x21:  # extensions before the image: skip them
        pos += 2
        while gif[pos]:
            pos += gif[pos] + 1
        pos += 1
    if gif[pos] != 0x2C:  # pragma: no cover - Pillow always writes one image
        raise ValueError("unexpected GIF block from the encoder")
    desc = bytearray(gif[pos:pos + 10])
    pos += 10
    if desc[9] & 0x80:  # the encoder wrote a local table already
        n = 3 * (2 << (desc[9] & 0x07))
        table, pos = gif[pos:pos + n], pos + n
    elif table:
        desc[9] = (desc[9] & 0x40) | 0x80 | (packed & 0x07)
    end = pos + 1  # LZW minimum code size, then data sub-blocks up to a zero-length one
    while gif[end]:
        end += gif[end] + 1
    return bytes(desc) + table + gif[pos:end + 1]
