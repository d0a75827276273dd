"""How far a polygon's edges stray from the curve they replace: rigorous bounds per edge.

An edge (a *chord*) joins the points at global parameters g_a < g_b of a curve
(g = segment index + local t, unwrapped past the end of a closed curve). Let c
be its direction and D the largest angle between c and any tangent of the curve
between g_a and g_b. When D < pi/2:

- the curve's projection onto the chord runs monotonically, so the piece and
  the chord are within (|c| / 2) tan D of each other (Hausdorff): the offset from
  the chord's line grows at most like sin D per unit length from the nearer end,
  over at most |c| / (2 cos D) of length;
- the polygon's turn at a vertex differs from the curve's (lifted) tangent turn
  there by at most D_left + D_right; if that is below pi - |theta| for every corner
  theta and below pi overall, every polygon turn is the curve's turn between the
  two chords, so the polygon's turning number is the curve's, and if it is below
  |theta| the corner keeps its sign.

D is bounded without sampling: a Bezier piece's tangents lie in the convex hull
of its direction hodograph restricted to the piece (three control points), so
the largest angle from c to those points bounds D when they all lie within
pi/2 of c (the cone of half-angle D around c is convex); an arc piece's tangent
turns monotonically, so its extreme deviations are at the piece's ends. Both
bounds shrink when a piece is split, so refinement always makes progress.
"""

from __future__ import annotations

import numpy as np

from .curve_turning import KIND_ARC, Segments, arc_direction, arc_sweep, restrict

__all__ = ["bezier_bounds", "chord_deviation", "hausdorff_bound", "phase", "sub_pieces", "tent_bound", "tent_tests"]


def sub_pieces(m, ga: np.ndarray, gb: np.ndarray, base=0):
    """Split each piece [ga, gb] at the joints: (piece index, segment, ta, tb) per sub-piece.

    ``m`` is the number of segments of the piece's curve (an int, or one per piece, for
    pieces of several curves whose segments are concatenated); ``base`` (likewise) the
    index of the curve's first segment: the segment returned is ``base + k mod m``.
    """
    ka = np.floor(ga).astype(np.int64)
    kb = np.maximum(np.ceil(gb).astype(np.int64) - 1, ka)
    if (kb == ka).all():  # every piece inside one segment
        piece = np.arange(len(ga))
        ta = np.clip(ga - ka, 0.0, 1.0)
        tb = np.clip(gb - ka, 0.0, 1.0)
        return piece, base + np.mod(ka, m), ta, tb
    counts = kb - ka + 1
    piece = np.repeat(np.arange(len(ga)), counts)
    first = np.repeat(np.cumsum(counts) - counts, counts)
    k = ka[piece] + (np.arange(len(piece)) - first)
    ta = np.clip(ga[piece] - k, 0.0, 1.0)
    tb = np.clip(gb[piece] - k, 0.0, 1.0)
    if np.ndim(m):
        return piece, base[piece] + np.mod(k, m[piece]), ta, tb
    return piece, base + np.mod(k, m), ta, tb


def _cubic_restrict(P: np.ndarray, ta: np.ndarray, tb: np.ndarray) -> np.ndarray:
    """(k, 4) control points of cubics ``P`` restricted to [ta, tb] (blossoms).

    The four blossoms B(ta, ta, ta), B(ta, ta, tb), B(ta, tb, tb), B(tb, tb, tb) are
    computed side by side as the columns of (k, 4) arrays.
    """
    x, y, z = np.empty((3, len(ta), 4))
    x[:, :3], x[:, 3] = ta[:, None], tb
    y[:, :2], y[:, 2:] = ta[:, None], tb[:, None]
    z[:, 0], z[:, 1:] = ta, tb[:, None]
    u = (1 - x, x)
    v = (1 - y, y)
    w = (1 - z, z)
    out = 0
    # B(x, y, z) = sum over choices of the products; the control index counts the "t" factors
    for i in (0, 1):
        for j in (0, 1):
            uv = u[i] * v[j]
            for k in (0, 1):
                out = out + uv * w[k] * P[:, i + j + k, None]
    return out


def chord_deviation(S: Segments, G: np.ndarray, ga: np.ndarray, gb: np.ndarray,
                    chord: np.ndarray, pieces=None) -> np.ndarray:
    """Upper bound of the angle between each chord and the curve's tangents under it.

    Parameters
    ----------
    S : Segments
        The curve's segments; ``G`` its direction hodograph
        (:func:`io_svg.curve_turning.direction_hodograph`).
    ga, gb : (k,) arrays
        Unwrapped global parameters of each chord's ends, ``ga < gb``.
    chord : (k,) complex array
        The chord vectors (end point minus start point).
    pieces : tuple, optional
        :func:`sub_pieces` of the chords, when the caller has them (chords of several
        curves whose segments ``S`` concatenates).

    Returns
    -------
    (k,) array
        D per chord, in [0, pi/2), or ``inf`` where no bound below pi/2 holds
        (the piece must be split).
    """
    ga = np.asarray(ga, dtype=np.float64)
    gb = np.asarray(gb, dtype=np.float64)
    piece, seg, ta, tb = sub_pieces(S.m, ga, gb) if pieces is None else pieces
    c = chord[piece]
    arc = S.kind[seg] == KIND_ARC
    if not arc.any():  # Bezier pieces only
        C = restrict(G[seg], ta, tb)
        with np.errstate(invalid="ignore", divide="ignore"):
            ang = np.abs(phase(C / c[:, None]))
        dev = np.where((C != 0).all(axis=1) & (c != 0), ang.max(axis=1), np.inf)
        return _right_angle(_per_chord(dev, piece, len(ga)))
    dev = np.full(len(piece), np.inf)
    cub = ~arc
    if cub.any():
        C = restrict(G[seg[cub]], ta[cub], tb[cub])
        with np.errstate(invalid="ignore", divide="ignore"):
            ang = np.abs(np.angle(C / c[cub, None]))
        ok = np.all(C != 0, axis=1) & (c[cub] != 0)
        dev[cub] = np.where(ok, ang.max(axis=1), np.inf)
    if np.any(arc):
        s = seg[arc]
        with np.errstate(invalid="ignore", divide="ignore"):
            d0 = np.angle(arc_direction(S, s, ta[arc]) / c[arc])
        d1 = d0 + arc_sweep(S, s, ta[arc], tb[arc])
        dev[arc] = np.where(c[arc] != 0, np.maximum(np.abs(d0), np.abs(d1)), np.inf)
    return _right_angle(_per_chord(dev, piece, len(ga)))


def phase(z: np.ndarray) -> np.ndarray:
    """np.angle(z) for complex arrays, without its Python wrapper."""
    return np.arctan2(z.imag, z.real)


def _per_chord(values: np.ndarray, piece: np.ndarray, n: int) -> np.ndarray:
    """The largest of ``values`` over each of ``n`` chords' sub-pieces (``piece``: the chord of
    each; every chord has one at least), at least 0; inf where one is not finite. A maximum
    is exact: the same numbers in whatever order (``maximum.at``: faster than
    ``maximum.reduceat`` and the search for each chord's first sub-piece)."""
    values = np.where(np.isfinite(values), values, np.inf)
    if len(piece) == n:  # one sub-piece per chord (piece is arange(n))
        return np.maximum(0.0, values)
    out = np.zeros(n)
    np.maximum.at(out, piece, values)
    return out


def _right_angle(D: np.ndarray) -> np.ndarray:
    """D where it is below pi/2, else inf (no bound)."""
    return np.where(D < np.pi / 2, D, np.inf)


def _capped(dist: np.ndarray, tent: np.ndarray, D: np.ndarray, norm: np.ndarray) -> np.ndarray:
    """The Hausdorff bound of chords: their pieces' largest distance ``dist`` capped by the
    tent bound; inf where D has no bound or the chord has no length."""
    return np.where(np.isfinite(D) & (norm > 0), np.minimum(dist, tent), np.inf)


def tent_tests(D: np.ndarray, norm: np.ndarray, tent: np.ndarray, eps: np.ndarray, max_angle: float):
    """``(bad, test)``: the chords whose D is above ``max_angle`` (they miss a bound), and of
    the others those with a tolerance (finite ``eps``) that the tent bound ``tent``
    (:func:`tent_bound` of chord lengths ``norm`` and D) does not settle: the chords whose
    Hausdorff bound is to be computed. H <= tent, so where the tent is within the tolerance
    (most short edges), the chord passes without its control points' distances."""
    bad = D > max_angle
    return bad, ~bad & np.isfinite(eps) & ~((tent <= eps) & (norm > 0))


def _arc_offset(S: Segments, seg, ta, tb, a, c) -> np.ndarray:
    """Largest distance from the line through ``a`` along ``c`` of each arc sub-piece.

    In the ellipse's own frame (rotation removed) the tangent (-rx sin th, ry cos th)
    is parallel to c' = (cx, cy) where tan th = -ry cx / (rx cy): the extremes of the
    offset are there (every pi) or at the sub-piece's ends.
    """
    e = S.arc[seg]
    cx, cy, rx, ry, rot, th0 = e.T
    d = S.arc_delta[seg]
    cr = c * np.exp(-1j * rot)
    star = np.arctan2(-ry * cr.real, rx * cr.imag)
    lo = np.minimum(th0 + ta * d, th0 + tb * d)
    hi = np.maximum(th0 + ta * d, th0 + tb * d)
    k = np.ceil((lo - star) / np.pi)
    centre = cx + 1j * cy
    turn = np.exp(1j * rot)
    out = np.zeros(len(seg))
    for extra in (0, 1, 2):
        th = star + (k + extra) * np.pi
        inside = th <= hi
        th = np.where(inside, th, lo)
        z = centre + turn * (rx * np.cos(th) + 1j * ry * np.sin(th))
        off = np.abs(((z - a) * np.conj(c)).imag) / np.abs(c)
        out = np.maximum(out, np.where(inside, off, 0.0))
    for th in (lo, hi):
        z = centre + turn * (rx * np.cos(th) + 1j * ry * np.sin(th))
        out = np.maximum(out, np.abs(((z - a) * np.conj(c)).imag) / np.abs(c))
    return out


def tent_bound(norm: np.ndarray, D: np.ndarray) -> np.ndarray:
    """(|c| / 2) tan D for chords of length ``norm``: the Hausdorff bound from D alone
    (:func:`hausdorff_bound` is at most this, for D < pi/2 and norm > 0)."""
    with np.errstate(invalid="ignore"):
        return norm / 2 * np.tan(np.minimum(D, np.pi / 2 - 1e-12))


def hausdorff_bound(S: Segments, ga: np.ndarray, gb: np.ndarray, start: np.ndarray, chord: np.ndarray,
                    D: np.ndarray, pieces=None) -> np.ndarray:
    """How far each chord and its piece of curve can be apart (Hausdorff), for D < pi/2.

    The projection onto the chord is monotone, so the distance is the largest
    distance from the chord's line: for a Bezier sub-piece at most that of its
    control points (convex hull), for an arc sub-piece that of its point whose
    tangent is parallel to the chord (or of its ends).
    ``start`` are the chords' start points (complex); ``pieces`` as for :func:`chord_deviation`.
    """
    if pieces is None:
        pieces = sub_pieces(S.m, np.asarray(ga, float), np.asarray(gb, float))
    piece, seg, ta, tb = pieces
    c = chord[piece]
    norm = np.abs(chord)
    with np.errstate(invalid="ignore", divide="ignore"):
        tent = tent_bound(norm, D)
        arc = S.kind[seg] == KIND_ARC
        if not arc.any():  # Bezier pieces only
            C = _cubic_restrict(S.ctrl[seg], ta, tb)
            off = np.abs(((C - start[piece, None]) * np.conj(c[:, None])).imag) / norm[piece, None]
            dist = off.max(axis=1)
        else:
            dist = np.zeros(len(piece))
            arc = np.flatnonzero(arc)
            dist[arc] = _arc_offset(S, seg[arc], ta[arc], tb[arc], start[piece[arc]], c[arc])
            cub = np.flatnonzero(S.kind[seg] != KIND_ARC)
            C = _cubic_restrict(S.ctrl[seg[cub]], ta[cub], tb[cub])
            off = np.abs(((C - start[piece[cub], None]) * np.conj(c[cub, None])).imag) / norm[piece[cub], None]
            dist[cub] = off.max(axis=1)
    return _capped(_per_chord(dist, piece, len(chord)), tent, D, norm)


def bezier_bounds(S: Segments, G: np.ndarray, pieces, start: np.ndarray, chord: np.ndarray, eps: np.ndarray,
                  max_angle: float) -> tuple[np.ndarray, np.ndarray]:
    """For chords of Bezier segments only (no arcs): D (:func:`chord_deviation`) and whether
    each chord misses a bound, D above ``max_angle`` or a Hausdorff bound
    (:func:`hausdorff_bound`) above its ``eps``, tested only where the tent bound
    (:func:`tent_bound`) does not settle it. ``pieces``: :func:`sub_pieces` of the chords.

    The same operations on the same numbers as those functions, in fewer calls.
    """
    piece, seg, ta, tb = pieces
    one = len(piece) == len(chord)  # one sub-piece per chord (piece is arange(n))
    with np.errstate(invalid="ignore", divide="ignore"):
        c = chord if one else chord[piece]
        C = restrict(G[seg], ta, tb)
        ang = np.abs(phase(C / c[:, None]))
        dev = np.where((C != 0).all(axis=1) & (c != 0), ang.max(axis=1), np.inf)
        D = _right_angle(_per_chord(dev, piece, len(chord)))
        norm = np.abs(chord)
        tent = tent_bound(norm, D)
        bad, test = tent_tests(D, norm, tent, eps, max_angle)
        near = np.flatnonzero(test)
        if near.size:
            if one:
                sub, at = near, near
            else:
                sub = np.flatnonzero(test[piece])  # the sub-pieces of the chords tested
                at = piece[sub]
            Q = _cubic_restrict(S.ctrl[seg[sub]], ta[sub], tb[sub])
            off = np.abs(((Q - start[at, None]) * np.conj(chord[at, None])).imag) / norm[at, None]
            dist = _per_chord(off.max(axis=1), at if one else (np.cumsum(test) - 1)[at], near.size)
            bad[near] = _capped(dist, tent[near], D[near], norm[near]) > eps[near]
    return D, bad
