"""Test-only helpers: a small PNG decoder and a scanline polygon filler.

Pillow is not a dependency of regmorph, so the resvg conformance test reads the
reference PNGs with this decoder (zlib + struct; colour types 0, 2, 3, 4, 6,
bit depths 1-8 and 16, no interlace) and rasterises what the reader read with
an even-odd or nonzero scanline fill sampled at pixel centres.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

_CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}


def _unfilter(raw: bytes, h: int, stride: int, bpp: int) -> np.ndarray:
    out = np.zeros((h, stride), dtype=np.uint8)
    pos = 0
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(h):
        ftype = raw[pos]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=pos + 1).astype(np.int32)
        pos += 1 + stride
        if ftype == 0:
            cur = line
        elif ftype == 2:
            cur = (line + prev) & 0xFF
        else:  # 1 sub, 3 average, 4 paeth: depend on the left neighbour, so go bytewise
            cur = line.copy()
            for i in range(stride):
                a = cur[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                if ftype == 1:
                    cur[i] = (cur[i] + a) & 0xFF
                elif ftype == 3:
                    cur[i] = (cur[i] + ((a + b) >> 1)) & 0xFF
                elif ftype == 4:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if (pa <= pb and pa <= pc) else (b if pb <= pc else c)
                    cur[i] = (cur[i] + pred) & 0xFF
                else:
                    raise ValueError(f"bad PNG filter type {ftype}")
        out[y] = cur
        prev = cur
    return out


def read_png(path) -> np.ndarray:
    """Decode a PNG into an (h, w, 4) uint8 RGBA array."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path} is not a PNG")
    pos, idat, palette, trns = 8, [], None, None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if interlace:
                raise ValueError("interlaced PNGs are not supported")
        elif kind == b"PLTE":
            palette = np.frombuffer(body, dtype=np.uint8).reshape(-1, 3)
        elif kind == b"tRNS":
            trns = np.frombuffer(body, dtype=np.uint8)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    ch = _CHANNELS[ctype]
    bits = ch * depth
    stride = (w * bits + 7) // 8
    rows = _unfilter(zlib.decompress(b"".join(idat)), h, stride, max(1, bits // 8))
    if depth < 8:
        bitsarr = np.unpackbits(rows, axis=1)[:, : w * depth].reshape(h, w, depth)
        weights = 1 << np.arange(depth - 1, -1, -1)
        samples = (bitsarr * weights).sum(axis=2).astype(np.uint16)[..., None]
    elif depth == 16:
        samples = rows.reshape(h, w, ch, 2)[..., 0].astype(np.uint16)  # keep the high byte
    else:
        samples = rows.reshape(h, w, ch).astype(np.uint16)
    if ctype == 3:
        idx = samples[..., 0]
        rgb = palette[idx]
        alpha = np.full((h, w), 255, np.uint8)
        if trns is not None:
            table = np.full(256, 255, np.uint8)
            table[: len(trns)] = trns
            alpha = table[idx]
        return np.dstack([rgb, alpha]).astype(np.uint8)
    if depth < 8 and ctype == 0:
        samples = samples * (255 // ((1 << depth) - 1))
    s = samples.astype(np.uint8)
    if ctype == 0:
        return np.dstack([s, s, s, np.full((h, w, 1), 255, np.uint8)])
    if ctype == 4:
        return np.dstack([s[..., :1]] * 3 + [s[..., 1:2]])
    if ctype == 2:
        return np.dstack([s, np.full((h, w, 1), 255, np.uint8)])
    return s


def fill_polygons(polys: list[np.ndarray], w: int, h: int, rule: str = "nonzero") -> np.ndarray:
    """Boolean (h, w) mask of pixel centres inside the polygons (pixel coordinates)."""
    mask = np.zeros((h, w), dtype=bool)
    edges = []
    for P in polys:
        Q = np.roll(P, -1, axis=0)
        edges.append(np.column_stack([P, Q]))
    E = np.concatenate(edges)
    x0, y0, x1, y1 = E.T
    xc = np.arange(w) + 0.5
    for row in range(h):
        y = row + 0.5
        hit = (y0 <= y) != (y1 <= y)
        if not np.any(hit):
            continue
        t = (y - y0[hit]) / (y1[hit] - y0[hit])
        xs = x0[hit] + t * (x1[hit] - x0[hit])
        dirs = np.where(y1[hit] > y0[hit], 1, -1)
        order = np.argsort(xs)
        xs, dirs = xs[order], dirs[order]
        k = np.searchsorted(xs, xc)  # crossings left of each pixel centre
        if rule == "evenodd":
            mask[row] = (k % 2) == 1
        else:
            wind = np.concatenate([[0], np.cumsum(dirs)])
            mask[row] = wind[k] != 0
    return mask
