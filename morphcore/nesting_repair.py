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
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .nesting import frame_faults, free_point, part_fits, scaled_fits

__all__ = ["NestingResult", "keep_nested", "MIN_SIGMA"]

#: The smallest homothety factor tried; a part that needs less is left as it is
#: and its frame is reported as failing.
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
        todo, centres = [], []
        for g, polys in enumerate(frames):
            if (c not in faulty[g] and shrunk[g].isdisjoint(sibs)) or part_fits(polys[c], polys[p],
                                                                                [polys[s] for s in sibs]):
                continue
            a = free_point(polys[p], [polys[s] for s in sibs], polys[c].mean(axis=0))
            if a is not None:
                todo.append(g)
                centres.append(a)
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
            for k in np.flatnonzero(ok).tolist():
                g, s_k, a_k = todo[k], float(sigma[k]), a[k]
                for x in _subtree(c, kids):
                    frames[g][x] = a_k + s_k * (frames[g][x] - a_k)
                moved[g] = True
                shrunk[g].add(c)
        sibs.append(c)
    return moved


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
