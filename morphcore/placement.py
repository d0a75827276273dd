"""Rebuilding frames from lengths and angles, and placing them (5.3)-(5.5).

A closed unit-length frame is rebuilt by summing its edges (5.3); it is then
scaled so that its diameter is the interpolated diameter of the inputs (5.5) and
translated so that its centre of mass (5.4) is the interpolated centre.

The diameter is exact (the largest vertex-vertex distance) and computed for a
whole batch of frames at once, without a Python loop over frames:

0. Support filter: with D_lo <= D the widest pair of the extreme vertices in
   the directions 0, 30, ..., 330 degrees and h(u) the support value in
   direction u, an end p of a diameter satisfies h(u) - p . u >= D cos(pi/2K)
   for one of 2K evenly spaced directions u. Vertices failing that for every
   u of K = 6 axes are dropped; the rest are filtered again with 16 ... 64
   axes (their own support values suffice: both ends of the diameter are
   among them). On curves a few dozen vertices per frame are left, and the
   farthest pair among them is found by brute force; frames keeping more
   (a circle keeps every vertex) go on to the hull below, on what they kept.
1. Radial filter: with c the centre of the bounding box, R the largest
   |p - c| and D_lo <= D the widest pair among the extreme vertices in eight
   directions, an end p of the diameter has |p - c| >= D - R >= D_lo - R;
   vertices closer to c are dropped (on elongated shapes, most of them). So
   are vertices strictly inside the octagon of those extreme vertices
   (Akl-Toussaint).
2. Monotone chain in rounds: the survivors of all frames are sorted by
   (frame, x, y); every vertex that makes a non-left turn with its current
   neighbours in the lower (upper) chain is not a hull vertex and is dropped,
   all at once, until no chain changes. Dropping only such vertices lowers
   (raises) the chain, so the fixed point is the hull.
3. Rotating calipers: on each convex hull the antipodal vertex of every edge
   comes from one ``searchsorted`` on the edges' direction angles.

A frame whose chains still change after many rounds (never seen on curves)
hands the vertices both chains kept, a superset of its hull, to scipy's qhull.
"""

from __future__ import annotations

import numpy as np

from .errors import InputError
from .tolerances import DIAMETER_FILTER_MARGIN

__all__ = ["rebuild", "diameter", "centre_of_mass", "place", "placed_frames"]

#: Rounds of the vectorised monotone chain before the frames left go to qhull.
_MAX_ROUNDS = 400
#: After a round dropping fewer than this fraction, rounds test direct neighbours only.
_STALL = 0.02
#: Offsets at which each round looks for witnesses that a vertex is not on a chain.
_OFFSETS = (1, 8, 64)
#: Frames keeping at most this many vertices after the support filter finish by brute force.
_BRUTE_MAX = 64
#: Axes (over a half turn) of the support filter's first round, on every vertex.
_DENSE_AXES = 6
#: Directions (axes over a half turn) of the support filter's later rounds, on the vertices kept.
_FLAT_AXES = (16, 32, 64)
#: Frames are processed in blocks of at most this many vertices (bounded temporaries).
_BLOCK_VALUES = 1 << 17


def rebuild(E: np.ndarray, out: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Vertices from edge vectors: p_0 = 0, p_{j+1} - p_j = E_j (5.3).

    ``E`` is ``(T, n, 2)``, edge j being L_j (cos phi_j, sin phi_j). Returns
    ``(frames (T, n, 2), closure (T,))`` where ``closure`` is |sum_j E_j|, the
    amount by which the edges fail to close (zero up to rounding for solved
    lengths; relative to the perimeter when that is one). ``out`` optionally
    receives the frames.
    """
    F = np.empty_like(E) if out is None else out
    F[:, 0, :] = 0.0
    np.cumsum(E[:, :-1], axis=1, out=F[:, 1:])
    gap = F[:, -1] + E[:, -1]
    return F, np.hypot(gap[:, 0], gap[:, 1])


def centre_of_mass(P: np.ndarray) -> np.ndarray:
    """Centre of mass (5.4): vertices weighted by half their two edges' lengths.

    This is the centroid of the polygon's boundary as a uniform wire, so it does
    not change when an edge is split. Works on ``(..., n, 2)``.
    """
    P = np.asarray(P, dtype=np.float64)
    lead, n = P.shape[:-2], P.shape[-2]
    F = P.reshape(-1, n, 2)
    x, y = F[:, :, 0], F[:, :, 1]
    # Edge lengths in contiguous x / y planes (sqrt of squares: coordinates are
    # within COORDINATE_LIMIT, so they neither overflow nor underflow).
    ex = np.empty((F.shape[0], n))
    ey = np.empty((F.shape[0], n))
    np.subtract(x[:, 1:], x[:, :-1], out=ex[:, :-1])
    np.subtract(x[:, 0], x[:, -1], out=ex[:, -1])
    np.subtract(y[:, 1:], y[:, :-1], out=ey[:, :-1])
    np.subtract(y[:, 0], y[:, -1], out=ey[:, -1])
    ex *= ex
    ey *= ey
    ex += ey
    L = np.sqrt(ex, out=ex)
    # Vertex j weighs (L_{j-1} + L_j) / 2; the common 1/2 cancels in the ratio.
    w = np.empty_like(L)
    np.add(L[:, 1:], L[:, :-1], out=w[:, 1:])
    np.add(L[:, 0], L[:, -1], out=w[:, 0])
    total = w.sum(axis=-1)
    c = np.stack([np.einsum("tn,tn->t", w, x), np.einsum("tn,tn->t", w, y)], axis=-1) / total[:, None]
    return c.reshape(*lead, 2)


def diameter(P: np.ndarray) -> float | np.ndarray:
    """Largest distance between two vertices. Works on ``(n, 2)`` or ``(T, n, 2)``.

    Exact (up to rounding in the last place): the farthest pair is an antipodal
    pair of the convex hull (see the module notes for the batched hull).
    Frames with a non-finite coordinate have diameter nan.

    Examples
    --------
    >>> diameter(np.array([[0, 0], [3, 0], [3, 4], [1, 1]], float))
    5.0
    """
    P = np.asarray(P, dtype=np.float64)
    if P.ndim not in (2, 3) or P.shape[-1] != 2:
        raise InputError(f"diameter needs points of shape (n, 2) or (T, n, 2), not {P.shape}")
    if P.ndim == 2:
        return float(_diameters(P[None])[0])
    return _diameters(P)


def _diameters(P: np.ndarray) -> np.ndarray:
    """Diameters of frames ``(T, n, 2)`` (see the module notes)."""
    T, n, _ = P.shape
    out = np.full(T, np.nan)
    if T == 0:
        return out
    if n == 0:
        out[:] = 0.0
        return out
    finite = np.isfinite(P).all(axis=(1, 2))
    if not finite.all():
        if finite.any():
            out[finite] = _diameters(P[finite])
        return out
    if T * n > _BLOCK_VALUES and T > 1:
        step = max(1, _BLOCK_VALUES // n)
        for lo in range(0, T, step):
            out[lo:lo + step] = _diameters(P[lo:lo + step])
        return out
    return _filtered_diameters(P[:, :, 0], P[:, :, 1])


def _filtered_diameters(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Diameters of finite frames given as x and y planes ``(T, n)`` (module notes, step 0).

    With D_lo <= D the widest pair among the extreme vertices in the 2K
    directions u_k of :data:`_DENSE_AXES` axes, and h_k the support value in
    direction u_k, a vertex p at distance D from some q satisfies
    h_k - p . u_k >= (q - p) . u_k >= D cos(pi / 2K) for the u_k nearest to
    q - p. Vertices failing that in every direction cannot end a diameter;
    on curves, most vertices fail it. Frames keeping at most
    :data:`_BRUTE_MAX` vertices are finished by brute force over their
    pairs, the others by the hull (steps 1-3) on the vertices they keep.
    """
    T, n = x.shape
    rows = np.arange(T)[:, None]
    # Projections on _DENSE_AXES axes, evenly spaced over a half turn (x first).
    K = _DENSE_AXES
    ang = np.pi * np.arange(K) / K
    P = np.empty((K, T, n))
    P[0] = x
    for k in range(1, K):
        np.multiply(x, np.cos(ang[k]), out=P[k])
        P[k] += y * np.sin(ang[k])
    hi_at, lo_at = P.argmax(axis=2), P.argmin(axis=2)  # (K, T): extreme vertices both ways
    ext = np.concatenate([hi_at, lo_at]).T  # (T, 2K)
    axes, frames = np.arange(K)[:, None], np.arange(T)[None, :]
    hi, lo = P[axes, frames, hi_at], P[axes, frames, lo_at]  # (K, T) support values
    Vx, Vy = x[rows, ext], y[rows, ext]
    # Bounding box centre and a power-of-two scale to size about one (for squares).
    x_hi, x_lo, y_hi, y_lo = Vx.max(axis=1), Vx.min(axis=1), Vy.max(axis=1), Vy.min(axis=1)
    cx, cy = 0.5 * x_hi + 0.5 * x_lo, 0.5 * y_hi + 0.5 * y_lo
    half = np.maximum(0.5 * x_hi - 0.5 * x_lo, 0.5 * y_hi - 0.5 * y_lo)
    scale = np.where(half > 0, np.ldexp(1.0, np.minimum(-np.frexp(half)[1], 1000)), 1.0)
    ux = (Vx - cx[:, None]) * scale[:, None]
    uy = (Vy - cy[:, None]) * scale[:, None]
    wx = ux[:, :, None] - ux[:, None, :]
    wy = uy[:, :, None] - uy[:, None, :]
    d_lo = np.sqrt((wx * wx + wy * wy).max(axis=(1, 2))) / scale
    # Rounding of the projections (relative to the coordinates' size) and of D_lo.
    size = np.abs(cx) + np.abs(cy) + 2.0 * half
    absm = 16.0 * np.finfo(float).eps * size
    thr = d_lo * (np.cos(np.pi / (2 * K)) * (1.0 - DIAMETER_FILTER_MARGIN)) - absm
    keep = np.zeros((T, n), dtype=bool)
    for k in range(K):  # |p . u_k - mid_k| + half_k >= thr
        A = P[k]
        A -= (0.5 * hi[k] + 0.5 * lo[k])[:, None]
        np.abs(A, out=A)
        keep |= A >= (thr - (0.5 * hi[k] - 0.5 * lo[k]))[:, None]
    del P
    keep[rows, ext] = True
    at = np.flatnonzero(keep)
    f_id = at // n
    if x.flags.c_contiguous and y.flags.c_contiguous:
        X, Y = x.reshape(-1)[at], y.reshape(-1)[at]
    else:
        X, Y = x[f_id, at - f_id * n], y[f_id, at - f_id * n]
    for K in _FLAT_AXES:  # finer directions on the vertices kept so far
        counts = np.bincount(f_id, minlength=T)
        if counts.max() <= _BRUTE_MAX:
            break
        starts = np.cumsum(counts) - counts  # every frame keeps at least its diameter's ends
        ang = np.pi * np.arange(K) / K
        pr = np.stack([np.cos(ang), np.sin(ang)], axis=1) @ np.stack([X, Y])  # (K, S): rows contiguous
        h = np.maximum.reduceat(pr, starts, axis=1)  # (K, T)
        g = np.minimum.reduceat(pr, starts, axis=1)
        d_lo = np.maximum(d_lo, (h - g).max(axis=0))  # a width is at most the diameter
        thr = d_lo * (np.cos(np.pi / (2 * K)) * (1.0 - DIAMETER_FILTER_MARGIN)) - absm
        pr -= np.repeat(0.5 * h + 0.5 * g, counts, axis=1)
        np.abs(pr, out=pr)
        ok = (pr >= np.repeat(thr - (0.5 * h - 0.5 * g), counts, axis=1)).any(axis=0)
        f_id, X, Y = f_id[ok], X[ok], Y[ok]
    counts = np.bincount(f_id, minlength=T)
    out = np.empty(T)
    small = counts <= _BRUTE_MAX
    sel = small[f_id]
    if small.any():
        out[small] = _brute_diameters(f_id[sel], X[sel], Y[sel], counts, small, cx, cy, scale)
    if not small.all():  # the hull of what each of those frames kept, all together
        big = ~small
        sel = big[f_id]
        out[big] = _hull_diameters(_padded(f_id[sel], X[sel], Y[sel], counts, big))
    return out


def _padded(f_id, X, Y, counts, which):
    """The kept vertices (flat, frame-sorted) of the frames ``which``, as ``(F, k, 2)``;
    each frame padded with copies of its first kept vertex."""
    frames = np.flatnonzero(which)
    c = counts[frames]
    k = int(c.max())
    start = np.cumsum(c) - c
    row = (np.cumsum(which) - 1)[f_id]
    rank = np.arange(f_id.size) - start[row]
    Q = np.repeat(np.stack([X[start], Y[start]], axis=-1)[:, None, :], k, axis=1)
    Q[row, rank, 0] = X
    Q[row, rank, 1] = Y
    return Q


def _brute_diameters(f_id, X, Y, counts, small, cx, cy, scale):
    """Largest distance among each small frame's kept vertices (flat, frame-sorted), over all pairs."""
    frames = np.flatnonzero(small)
    # In coordinates centred on the box and scaled to about one (squares stay normal).
    sc = scale[frames][:, None]
    Q = _padded(f_id, (X - cx[f_id]) * scale[f_id], (Y - cy[f_id]) * scale[f_id], counts, small)
    qx, qy = Q[:, :, 0], Q[:, :, 1]
    dx = qx[:, :, None] - qx[:, None, :]
    dy = qy[:, :, None] - qy[:, None, :]
    dx *= dx
    dy *= dy
    dx += dy
    return np.sqrt(dx.max(axis=(1, 2))) / sc[:, 0]


def _hull_diameters(P: np.ndarray) -> np.ndarray:
    """Diameters of finite frames ``(T, n, 2)`` by the batched hull (module notes, steps 1-3)."""
    T, n, _ = P.shape
    out = np.full(T, np.nan)
    # Work in coordinates centred on the bounding box and scaled by a power of two
    # to size about one: squares neither underflow nor overflow, and turn tests
    # see the frame's own scale.
    x0, y0 = P[:, :, 0], P[:, :, 1]
    rows = np.arange(T)
    ix_max, ix_min, iy_max, iy_min = x0.argmax(1), x0.argmin(1), y0.argmax(1), y0.argmin(1)
    hx_, lx_ = x0[rows, ix_max], x0[rows, ix_min]
    hy_, ly_ = y0[rows, iy_max], y0[rows, iy_min]
    cx, cy = 0.5 * hx_ + 0.5 * lx_, 0.5 * hy_ + 0.5 * ly_
    half = np.maximum(0.5 * hx_ - 0.5 * lx_, 0.5 * hy_ - 0.5 * ly_)
    # Clipped so that a subnormal extent (below 2^-1022) still gets a finite scale.
    scale = np.where(half > 0, np.ldexp(1.0, np.minimum(-np.frexp(half)[1], 1000)), 1.0)
    x = (x0 - cx[:, None]) * scale[:, None]
    y = (y0 - cy[:, None]) * scale[:, None]
    s, d = x + y, x - y
    # Extreme vertex in the directions 0, 45, ..., 315 degrees (CCW order).
    ext = np.stack([ix_max, s.argmax(1), iy_max, (-d).argmax(1),
                    ix_min, s.argmin(1), iy_min, d.argmax(1)], axis=1)
    del s, d
    V = np.stack([np.take_along_axis(x, ext, axis=1), np.take_along_axis(y, ext, axis=1)], axis=-1)
    # 1a. Radial filter: with c the bounding box centre, R the largest |p - c| and
    # D_lo <= D the widest pair of extreme vertices, an end p of the diameter
    # satisfies D <= |p - c| + R, so |p - c| >= D_lo - R.
    c = 0.5 * (V.max(axis=1) + V.min(axis=1))  # (T, 2)
    dx = x - c[:, 0:1]
    dy = y - c[:, 1:2]
    r2 = dx * dx
    dy *= dy
    r2 += dy
    del dx, dy
    R = np.sqrt(r2.max(axis=1))
    W = V[:, :, None, :] - V[:, None, :, :]
    D_lo = np.sqrt((W * W).sum(axis=-1).max(axis=(1, 2)))
    # A relative margin keeps the test safe from rounding.
    thr = np.maximum(D_lo - R - DIAMETER_FILTER_MARGIN * D_lo, 0.0)
    keep = r2 >= (thr * thr)[:, None]
    del r2
    # 1b. Akl-Toussaint: drop vertices strictly inside the octagon of extreme
    # vertices: strictly left of every edge V_k -> V_{k+1}, that is
    # A_k . p + C_k > 0 with A_k = (-ey, ex) and C_k = ey vx - ex vy.
    Ev = np.roll(V, -1, axis=1) - V
    flat = (Ev[:, :, 0] == 0) & (Ev[:, :, 1] == 0)  # a repeated extreme vertex
    C = Ev[:, :, 1] * V[:, :, 0] - Ev[:, :, 0] * V[:, :, 1]
    C[flat] = np.inf
    inside = np.ones((T, n), dtype=bool)
    side = np.empty((T, n))
    tmp = np.empty((T, n))
    for k in range(8):
        np.multiply(x, -Ev[:, k, 1:2], out=side)
        np.multiply(y, Ev[:, k, 0:1], out=tmp)
        side += tmp
        side += C[:, k:k + 1]
        inside &= side > 0
    keep &= ~inside
    del side, tmp, inside
    np.put_along_axis(keep, ext, True, axis=1)
    f_id, v_id = np.nonzero(keep)
    X = x[f_id, v_id]
    Y = y[f_id, v_id]
    del x, y
    # 2. Monotone chain: sort by (frame, x, y); chains run from each frame's first
    # sorted vertex to its last.
    # One float sort: x scaled into [0, 1] per frame plus 2 * frame (monotone, so
    # the order is right except within exact ties, which then get a full sort).
    lo = np.full(T, np.inf)
    hi = np.full(T, -np.inf)
    np.minimum.at(lo, f_id, X)
    np.maximum.at(hi, f_id, X)
    width = np.where(hi > lo, hi - lo, 1.0)
    key = (X - lo[f_id]) / width[f_id] + 2.0 * f_id
    order = np.argsort(key)
    ks = key[order]
    if np.any(ks[1:] == ks[:-1]):
        order = np.lexsort((Y, X, f_id))
    f_id, X, Y = f_id[order], X[order], Y[order]
    # Exact duplicates would justify dropping each other: keep one of each.
    dup = np.zeros(f_id.size, dtype=bool)
    dup[1:] = (f_id[1:] == f_id[:-1]) & (X[1:] == X[:-1]) & (Y[1:] == Y[:-1])
    if dup.any():
        f_id, X, Y = f_id[~dup], X[~dup], Y[~dup]
    first = np.ones(f_id.size, dtype=bool)
    first[1:] = f_id[1:] != f_id[:-1]
    last = np.ones(f_id.size, dtype=bool)
    last[:-1] = f_id[1:] != f_id[:-1]
    ends = first | last
    lower, lo_ok = _chain(X, Y, ends, f_id, T, +1.0)
    upper, up_ok = _chain(X, Y, ends, f_id, T, -1.0)
    ok = lo_ok & up_ok
    # Hull CCW: lower chain left to right, then upper chain right to left, each
    # without its last vertex (the other chain's first).
    lo_keep = lower[~last[lower]]
    up_keep = upper[~first[upper]]
    # Reverse each frame's upper run: order by (frame, descending position).
    up_keep = up_keep[np.lexsort((-up_keep, f_id[up_keep]))]
    hull = np.concatenate([lo_keep, up_keep])
    hull = hull[np.argsort(f_id[hull], kind="stable")]
    hx, hy, hf = X[hull], Y[hull], f_id[hull]
    out[:] = _calipers(hx, hy, hf, T)
    for f in np.flatnonzero(~ok):
        # Chains still changing: qhull on the points both chains kept so far
        # (every hull vertex of the frame is among them).
        pts = np.concatenate([lower[f_id[lower] == f], upper[f_id[upper] == f]])
        out[f] = _qhull_diameter(np.stack([X[pts], Y[pts]], axis=1))
    return out / scale  # back from the scaled coordinates (exact: a power of two)


def _chain(X, Y, ends, f_id, T, sign):
    """Indices (into the sorted points) of each frame's lower (sign +1) or upper
    (sign -1) chain, and per frame whether it is final.

    A vertex p with points a, b of its frame such that a < p < b in the sort
    order and a non-left turn (a, p, b) is not a vertex of the lower chain
    (for the upper chain: non-right). The first rounds test every alive vertex
    against alive vertices 1, 2, 4, ... places to either side (within its
    frame), so that concave pockets go at once; when a round drops few, cheap
    rounds against the direct neighbours finish the chain. Frames still
    changing after :data:`_MAX_ROUNDS` rounds are marked not final (their
    chains are a superset of the hull's vertices).
    """
    alive = np.arange(X.size)
    ok = np.ones(T, dtype=bool)
    offsets = _OFFSETS
    for _r in range(_MAX_ROUNDS):
        x, y, fa = X[alive], Y[alive], f_id[alive]
        N = alive.size
        pos = np.arange(N)
        if len(offsets) > 1:
            bounds = np.searchsorted(fa, np.arange(T + 1))  # where each frame's run starts
            lo = bounds[fa]  # first alive position of the frame
            hi = bounds[fa + 1] - 1  # last
        else:  # neighbours: ends never drop, so they never come from another frame
            lo, hi = 0, N - 1
        drop = np.zeros(N, dtype=bool)
        for k in offsets:
            ia = np.maximum(pos - k, lo)
            ib = np.minimum(pos + k, hi)
            ax, ay = x[ia], y[ia]
            cross = (x - ax) * (y[ib] - ay) - (y - ay) * (x[ib] - ax)
            drop |= sign * cross <= 0
            if k >= N:
                break
        drop &= ~ends[alive]
        count = int(np.count_nonzero(drop))
        if count == 0:
            return alive, ok
        if count < _STALL * N:
            offsets = (1,)
        alive = alive[~drop]
    ok[f_id[alive]] = False
    return alive, ok


def _calipers(hx, hy, hf, T):
    """Largest vertex distance per frame of convex CCW hulls stored back to back."""
    out = np.zeros(T)
    N = hx.size
    if N == 0:
        return out
    start = np.flatnonzero(np.r_[True, hf[1:] != hf[:-1]])
    size = np.diff(np.r_[start, N])
    base = np.repeat(start, size)
    h = np.repeat(size, size)
    local = np.arange(N) - base
    nxt = np.arange(1, N + 1)
    nxt[start + size - 1] = start  # each hull closes on itself
    H = hx + 1j * hy
    E = H[nxt] - H
    ang = np.angle(E)
    # Edge directions turn CCW by 2 pi around each hull: measure them from the
    # frame's first edge, in [0, 2 pi) (the first edge at exactly 0), offset by
    # 8 pi per frame so that all frames form one increasing sequence.
    rel = np.mod(ang - ang[base], 2 * np.pi)
    rel[start] = 0.0
    offset = 8 * np.pi * hf
    rel += offset
    np.maximum.accumulate(rel, out=rel)  # rounding must not break monotonicity
    # Two turns of each frame side by side: positions 2 base + local and + h.
    doubled = np.empty(2 * N)
    doubled[2 * base + local] = rel
    doubled[2 * base + h + local] = rel + 2 * np.pi
    # For edge i the antipodal vertex starts the first edge turned by >= pi.
    pos = np.searchsorted(doubled, rel + np.pi)
    j = np.clip(pos - 2 * base, 0, 2 * h - 1) % h
    best = np.zeros(N)
    for di in (0, 1):
        Hi = H[base + (local + di) % h]
        for dj in (-1, 0, 1):
            Z = Hi - H[base + (j + dj) % h]
            np.maximum(best, Z.real * Z.real + Z.imag * Z.imag, out=best)
    out[hf[start]] = np.sqrt(np.maximum.reduceat(best, start))
    return out


def _qhull_diameter(F: np.ndarray) -> float:
    """Fallback: qhull's hull (counter-clockwise in 2-D), then rotating calipers."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        H = F[ConvexHull(F).vertices]
    except (QhullError, ValueError):
        # Collinear: the two extreme points along the line are the diameter.
        c = F - F.mean(axis=0)
        _, _, vt = np.linalg.svd(c, full_matrices=False)
        proj = c @ vt[0]
        H = F[[int(np.argmin(proj)), int(np.argmax(proj))]]
    return float(_calipers(H[:, 0].copy(), H[:, 1].copy(), np.zeros(len(H), dtype=np.int64), 1)[0])


def placed_frames(lengths: np.ndarray, ex: np.ndarray, ey: np.ndarray, target_diameter: np.ndarray,
                  target_centre: np.ndarray, out: np.ndarray | None = None):
    """Rebuild (5.3) and place (5.4), (5.5) closed unit frames, fused.

    ``lengths``, ``ex``, ``ey`` are ``(m, n)``: the closed unit edge lengths
    L_j and the edge vectors L_j (cos phi_j, sin phi_j) as x and y planes;
    ``target_diameter`` ``(m,)`` and ``target_centre``
    ``(m, 2)``. The same frames as :func:`rebuild` then :func:`place` up to
    rounding, in fewer passes: the vertices are summed in separate x and y
    planes (contiguous), the diameter is taken on them, and the centre of
    mass weighs vertex j by the lengths L_{j-1} + L_j of (5.4) themselves.

    Returns ``(frames (m, n, 2), x, y, closure (m,))``: the placed frames (in
    ``out`` when given), the rebuilt unit frames as x and y planes (placing
    only scales and moves them, so the certificate can read them:
    :func:`morphcore.certificate.certify`) and |sum_j E_j|, the gap the edges
    leave (relative: the perimeter is one).
    """
    m, n = lengths.shape
    x = np.empty((m, n))
    y = np.empty((m, n))
    x[:, 0] = 0.0
    y[:, 0] = 0.0
    np.cumsum(ex[:, :-1], axis=1, out=x[:, 1:])
    np.cumsum(ey[:, :-1], axis=1, out=y[:, 1:])
    gap = np.hypot(x[:, -1] + ex[:, -1], y[:, -1] + ey[:, -1])
    finite = np.isfinite(gap)  # a non-finite edge leaves a non-finite sum
    if finite.all():
        d = _planes_diameters(x, y)
    else:
        d = diameter(np.stack([x, y], axis=-1))
    # (5.4): vertex j weighs (L_{j-1} + L_j) / 2; the common 1/2 cancels.
    w = np.empty_like(lengths)
    np.add(lengths[:, 1:], lengths[:, :-1], out=w[:, 1:])
    np.add(lengths[:, 0], lengths[:, -1], out=w[:, 0])
    total = w.sum(axis=1)
    cx = np.einsum("tn,tn->t", w, x) / total
    cy = np.einsum("tn,tn->t", w, y) / total
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.asarray(target_diameter, dtype=np.float64) / d
    F = np.empty((m, n, 2)) if out is None else out
    target_centre = np.asarray(target_centre, dtype=np.float64)
    for plane, c, k in ((x, cx, 0), (y, cy, 1)):
        np.multiply(plane, s[:, None], out=F[:, :, k])
        F[:, :, k] += (target_centre[:, k] - s * c)[:, None]
    return F, x, y, gap


def _planes_diameters(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """:func:`diameter` of finite frames given as x and y planes, in blocks of bounded size."""
    T, n = x.shape
    if T * n <= _BLOCK_VALUES or T == 1:
        return _filtered_diameters(x, y)
    step = max(1, _BLOCK_VALUES // n)
    return np.concatenate([_filtered_diameters(x[lo:lo + step], y[lo:lo + step]) for lo in range(0, T, step)])


def place(
    unit_frames: np.ndarray,
    target_diameter: np.ndarray,
    target_centre: np.ndarray,
    *,
    inplace: bool = False,
) -> np.ndarray:
    """Scale each frame to ``target_diameter`` and move its centre to ``target_centre``.

    ``unit_frames`` (T, n, 2); ``target_diameter`` (T,); ``target_centre`` (T, 2).
    With ``inplace`` the frames are moved in their own array (no copy).
    """
    F = unit_frames if inplace else unit_frames.copy()
    F *= (target_diameter / diameter(F))[:, None, None]
    F += (target_centre - centre_of_mass(F))[:, None, :]
    return F
