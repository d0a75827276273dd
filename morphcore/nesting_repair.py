"""Keep the nesting of a compound morph in every frame.

Each part of a compound shape morphs by its own regular homotopy; nothing in
that ties a hole to its contour. Where a frame breaks the nesting
(:func:`morphcore.nesting.nesting_faults`: a hole crossing or leaving its
contour, two holes of one contour crossing), the offending part and its own
holes are shrunk by one homothety,

    p -> a + sigma (p - a),

about a point ``a`` of the free region of its contour (inside the contour,
outside the holes already settled: :func:`morphcore.nesting.free_point`),
with ``MARGIN`` times the largest ``sigma`` in (0, 1] that keeps the nesting
(found by bisection). A homothety keeps every edge-length ratio and every angle, so each
frame stays exactly as regular as the morph made it (its certificate holds
unchanged), and frames that keep their nesting are not touched: the inputs at
t = 0 and t = 1 never change. Parts are settled parents first, so a hole that
was shrunk carries its islands with it.

``free_point`` measures room to the vertices and edge midpoints only, so near a long
straight edge (a stroked icon's outline) its centre may sit on the boundary and no
factor fits. Such a part is settled again about :func:`morphcore.nesting.clear_point`'s
centre, whose room is measured to the edges: ``MARGIN`` times that room over the part's
reach from the centre always fits (the part lies in a disc of the free region), however
small that makes it. Only frames the first pass could not settle take this path, so every
other output stays as it was.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .nesting import clear_point, frame_faults, free_point, part_fits, scaled_fit, scaled_fits

__all__ = ["NestingResult", "keep_nested", "MIN_SIGMA"]

#: The smallest homothety factor taken about free_point's centre; a part that needs
#: less is settled again about clear_point's (:func:`_clearing`, no floor there).
MIN_SIGMA = 1e-3
#: The factor used is this fraction of the largest one found: the part keeps a
#: gap of about 10 % of its distance to the centre of the homothety.
MARGIN = 0.9
#: Bisection steps on sigma (the factor found is within 2^-14 of the largest).
_STEPS = 14


@dataclass
class NestingResult:
    """Per frame: ``ok`` (the nesting holds after repair), ``adjusted`` (some part
    was shrunk to keep it), and for the frames still failing, ``faults[f]``:
    ``(part, other, why)`` triples."""

    ok: np.ndarray
    adjusted: np.ndarray
    faults: dict = field(default_factory=dict)


def _order(parents):
    """Parts, parents before children (breadth first from the outer parts)."""
    kids = {}
    for c, p in enumerate(parents):
        kids.setdefault(int(p), []).append(c)
    out, queue = [], list(kids.get(-1, []))
    while queue:
        c = queue.pop(0)
        out.append(c)
        queue.extend(kids.get(c, []))
    return out, kids


def _subtree(c, kids):
    out, stack = [], [c]
    while stack:
        x = stack.pop()
        out.append(x)
        stack.extend(kids.get(x, []))
    return out


def _settle_frames(frames, parents, order, kids, faulty) -> np.ndarray:
    """Shrink the parts of each frame (``frames[g]``: frame g's parts, changed in place)
    until its nesting holds; returns (G,) bool, the frames in which a part moved.

    ``faulty[g]``: the parts named in frame g's faults. Any other part is fine as it is
    unless a sibling settled before it was shrunk (a homothety of its parent moves it
    with its parent and siblings, which keeps their relations), so only those parts are
    tested. Each frame settles exactly as on its own: the frames that shrink a part
    bisect together, every step testing all of them at once
    (:func:`morphcore.nesting.scaled_fits`)."""
    G = len(frames)
    moved = np.zeros(G, dtype=bool)
    shrunk: list[set[int]] = [set() for _ in range(G)]
    settled: dict[int, list[int]] = {}  # parts settled before, per parent: the same in every frame
    for c in order:
        p = int(parents[c])
        if p < 0:
            continue
        sibs = settled.setdefault(p, [])
        todo, centres, unfit = [], [], []
        for g, polys in enumerate(frames):
            if (c not in faulty[g] and shrunk[g].isdisjoint(sibs)) or part_fits(polys[c], polys[p],
                                                                                [polys[s] for s in sibs]):
                continue
            a = free_point(polys[p], [polys[s] for s in sibs], polys[c].mean(axis=0))
            if a is not None:
                todo.append(g)
                centres.append(a)
            else:
                unfit.append(g)
        if todo:
            a = np.array(centres)
            fits = scaled_fits(np.stack([frames[g][c] for g in todo]), a, np.stack([frames[g][p] for g in todo]),
                               [np.stack([frames[g][s] for g in todo]) for s in sibs])
            lo, hi = np.zeros(len(todo)), np.ones(len(todo))
            for _ in range(_STEPS):
                mid = 0.5 * (lo + hi)
                ok = fits(mid)
                lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
            sigma = MARGIN * lo  # off the touching position, so that rounding in the output cannot cross
            ok = (sigma >= MIN_SIGMA) & fits(sigma)
            done = [(todo[k], a[k], float(sigma[k])) for k in np.flatnonzero(ok).tolist()]
            unfit.extend(todo[k] for k in np.flatnonzero(~ok).tolist())
        else:
            done = []
        for g in sorted(unfit):  # no fit about free_point's centre (its room is to vertices only)
            found = _clearing(frames[g][c], frames[g][p], [frames[g][s] for s in sibs])
            if found is not None:
                done.append((g, *found))
        for g, a_k, s_k in done:
            for x in _subtree(c, kids):
                frames[g][x] = a_k + s_k * (frames[g][x] - a_k)
            moved[g] = True
            shrunk[g].add(c)
        sibs.append(c)
    return moved


def _clearing(P, parent, siblings):
    """``(a, sigma)``: a homothety about a point ``a`` of the free region with room
    measured to the edges (:func:`morphcore.nesting.clear_point`) that makes ``P`` fit,
    or None (no free grid point).

    The largest fitting ``sigma`` is bisected as in :func:`_settle_frames`; should that
    fail (a fit that is not monotone in ``sigma``), ``sigma`` is ``MARGIN`` times the
    clearance over ``P``'s reach from ``a``, which puts ``P`` in a disc that lies in the
    free region: it fits however small that makes it (no :data:`MIN_SIGMA` floor: a hole
    shrunk to a speck inside its contour is what a user accepts, not one drawn outside it).
    """
    found = clear_point(parent, siblings, P.mean(axis=0))
    if found is None:
        return None
    a, room = found
    fits = scaled_fit(P, a, parent, siblings)
    lo, hi = 0.0, 1.0
    for _ in range(_STEPS):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if fits(mid) else (lo, mid)
    reach = float(np.sqrt(np.max(np.sum((P - a) ** 2, axis=1))))
    for sigma in (MARGIN * lo, min(1.0, MARGIN * room / reach) if reach > 0 else 1.0):
        if sigma > 0 and fits(sigma):
            return a, sigma
    return None


def keep_nested(frames: list[np.ndarray], parents) -> NestingResult:
    """Repair and check the nesting of every frame of a compound morph.

    Parameters
    ----------
    frames : list of (T, n_p, 2) arrays
        Part p's frames; changed in place where a frame breaks the nesting.
    parents : sequence of int
        Part index of each part's contour, -1 for an outer part.

    Returns
    -------
    NestingResult

    Examples
    --------
    >>> sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    >>> outer = np.stack([sq, sq])
    >>> hole = np.stack([sq / 5 + 4, sq / 5 + 9])   # frame 1: the hole pokes out
    >>> res = keep_nested([outer, hole], [-1, 0])
    >>> res.ok.tolist(), res.adjusted.tolist()
    ([True, True], [False, True])
    >>> bool(hole[1].max() < 10)
    True
    """
    parents = np.asarray(parents, dtype=np.int64)
    T = len(frames[0]) if frames else 0
    ok = np.ones(T, dtype=bool)
    adjusted = np.zeros(T, dtype=bool)
    result = NestingResult(ok, adjusted)
    if len(frames) < 2 or np.all(parents < 0):
        return result
    order, kids = _order(parents)
    found = frame_faults(frames, parents)  # every frame with a fault, all tested at once
    repaired = list(found)
    if repaired:  # the faulty frames settled together (each as on its own)
        parts = [[F[f] for F in frames] for f in repaired]
        faulty = [{int(x) for fault in found[f] for x in fault[:2]} for f in repaired]
        adjusted[repaired] = _settle_frames(parts, parents, order, kids, faulty)
        for f, polys in zip(repaired, parts):
            for F, P in zip(frames, polys):
                F[f] = P
        # What is left after the repair, the repaired frames again tested at once (each
        # frame's repair touches that frame only).
        for k, left in frame_faults([F[repaired] for F in frames], parents).items():
            ok[repaired[k]] = False
            result.faults[repaired[k]] = left
    return result
