"""Narrowest width of each frame, relative to the ends (the section-8 snake's measure).

A frame's *narrowest width* is the smallest distance between two of its
points that are far apart along the curve: the shorter boundary arc between
them is at least :data:`NECK_ARC` of the perimeter. Across a thin part (an
arrow's shaft, a glyph's stem) it is that part's width; when a morph squeezes
a part shut it goes to zero even though no edge gets short (Figure 11).

Measured from :data:`WIDTH_POINTS` points spread over the curve to every
vertex (the width is exact to within one spacing of those points), so a frame
costs O(n * WIDTH_POINTS); ``targets`` measures to fewer vertices, for a
cheaper check.

:func:`width_ratio` divides each frame's width by the width interpolated
between the ends, ``(1 - t) w(P0) + t w(P1)``: 1 means the frame is as wide
as the ends would have it, near 0 that a part collapsed.
"""

from __future__ import annotations

import numpy as np

from .distinct import distinct

__all__ = ["NECK_ARC", "WIDTH_POINTS", "narrowest_width", "width_ratio", "ratio_to_ends", "least_ratio"]

#: Two points count as across the shape when the shorter arc between them is
#: at least this fraction of the perimeter.
NECK_ARC = 0.1
#: Points per frame the distances are measured to.
WIDTH_POINTS = 128
#: Entries of the (frames x points x targets) distance block per step, to bound memory.
_BLOCK = 1 << 21


def _spread(n: int, k: int) -> np.ndarray:
    return distinct(np.linspace(0, n, min(k, n), endpoint=False).astype(np.int64))


def narrowest_width(frames: np.ndarray, *, targets: int | None = None) -> np.ndarray:
    """(T,) narrowest width of each frame ``(T, n, 2)`` (or one polygon), in its units.

    ``targets`` limits the points measured to (default: every vertex); with
    fewer, the width is exact to within their spacing (a cheap check).

    Examples
    --------
    >>> u = np.linspace(-10, 10, 200, endpoint=False)
    >>> bar = np.concatenate([np.c_[u, -np.ones(200)], np.c_[np.full(20, 10), np.linspace(-1, 1, 20, endpoint=False)],
    ...                       np.c_[-u, np.ones(200)], np.c_[np.full(20, -10), np.linspace(1, -1, 20, endpoint=False)]])
    >>> round(float(narrowest_width(bar)[0]), 2)  # a 20 x 2 bar
    2.0
    """
    frames = np.asarray(frames, dtype=np.float64)
    if frames.ndim == 2:
        frames = frames[None]
    T, n = frames.shape[:2]
    out = np.full(T, np.inf)
    probe = _spread(n, WIDTH_POINTS)
    tgt = np.arange(n) if targets is None or targets >= n else _spread(n, targets)
    e = np.hypot(*(np.roll(frames, -1, axis=1) - frames).transpose(2, 0, 1))
    s = np.cumsum(e, axis=1) - e  # arc length at each vertex
    per = e.sum(axis=1)
    rows = max(1, _BLOCK // (len(probe) * len(tgt)))
    for lo in range(0, T, rows):
        f = slice(lo, lo + rows)
        arc = np.abs(s[f][:, probe, None] - s[f][:, None, tgt])
        p = per[f][:, None, None]
        # shorter arc >= NECK_ARC * p  <=>  NECK_ARC * p <= arc <= (1 - NECK_ARC) * p
        near = (arc < NECK_ARC * p) | (arc > (1 - NECK_ARC) * p)
        Pp, Pt = frames[f][:, probe], frames[f][:, tgt]
        dx = Pp[:, :, None, 0] - Pt[:, None, :, 0]
        dy = Pp[:, :, None, 1] - Pt[:, None, :, 1]
        d2 = dx * dx
        d2 += dy * dy
        d2[near] = np.inf
        out[f] = np.sqrt(d2.reshape(d2.shape[0], -1).min(axis=1))
    return out


def width_ratio(frames: np.ndarray, times: np.ndarray) -> np.ndarray:
    """(T,) narrowest width of each frame over the width interpolated between
    the first and last frame (taken as the ends, at ``times[0]``, ``times[-1]``)."""
    w = narrowest_width(frames)
    times = np.asarray(times, dtype=np.float64)
    t0, t1 = times[0], times[-1]
    u = (times - t0) / (t1 - t0) if t1 > t0 else np.zeros_like(times)
    return ratio_to_ends(w, u, (w[0], w[-1]))


def ratio_to_ends(widths: np.ndarray, times: np.ndarray, end_widths) -> np.ndarray:
    """``widths`` of frames at ``times`` in [0, 1] over ``(1 - t) w0 + t w1``, the width
    interpolated between the ends' ``end_widths`` (w0, w1); 1 where that is 0."""
    ref = (1 - times) * end_widths[0] + times * end_widths[1]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ref > 0, widths / ref, 1.0)


def least_ratio(widths: np.ndarray, times: np.ndarray, end_widths) -> float:
    """The smallest :func:`ratio_to_ends` (NaN counted as 0); 1.0 for no frames."""
    if len(widths) == 0:
        return 1.0
    return float(np.nan_to_num(ratio_to_ends(widths, times, end_widths), nan=0.0).min())
