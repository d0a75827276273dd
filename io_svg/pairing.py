"""Match the parts of two compound shapes as trees (letters with counters, icons with holes).

A compound shape is a forest: every outer contour with the holes inside it,
every hole with the islands inside it (:func:`morphcore.nesting.containment`,
``O(k log k)``). Matching goes down the two trees together:

1. the outer contours of the two shapes are matched by an optimal assignment
   (scipy's ``linear_sum_assignment``, or its sparse counterpart for thousands
   of parts) on position, size and overlap of their boxes, all measured after
   fitting the two shapes' boxes onto each other (so a 16-unit icon matches a
   2048-unit glyph, and list order never matters);
2. the children of every matched pair (its holes) are matched the same way,
   measured in the fit of the two parents' boxes; and so on down.

Parts left over are **born** (target only) or **die** (source only) where they
belong. A hole is born inside the contour it belongs to, from a point of that
contour's region with room around it; an outer part emerges from the part of
the other shape that overlaps it most (a **split**, when that part is matched to
another one) or from its nearest matched neighbour. A part born or dying takes
its own holes with it. :attr:`PartPair.seed` is that point; the caller makes
the part a tiny copy about it (:data:`io_svg.inputs.SHRINK_SCALE`).
Everything is symmetric: swapping source and target swaps births and deaths.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from svgpathtools import Path

from morphcore.distinct import distinct, distinct_rows
from morphcore.errors import InputError
from morphcore.nesting import containment, free_point, points_in_polygon
from morphcore.polygon import turning_numbers

from .sample import Curve, uniform_polygon

__all__ = ["UNPAIRED_MODES", "SubpathInfo", "PartPair", "Matching", "describe", "match_parts",
           "pair_subpaths"]

UNPAIRED_MODES = ("refuse", "shrink")
#: Points per subpath used to measure nesting, position, size and overlap.
_PROBE = 128
#: Points per subpath for its turning number (small loops need more than the probe).
_TURNING_PROBE = 400
#: Cost of pairing parts with different turning numbers: never done (no regular
#: homotopy joins them, Whitney-Graustein); such parts are born and die instead.
_FORBIDDEN = 1e6
#: Weight of (1 - overlap of the fitted boxes) in the matching cost, beside
#: squared centre distance and squared size difference (both in box units).
OVERLAP_WEIGHT = 0.5
#: A part left over whose area lies at least this much inside one part of the
#: other shape (after the fit) splits from it (or merges into it) rather than
#: emerging from its nearest neighbour.
SPLIT_FRACTION = 0.5
#: Levels with more candidate pairs than this are matched on the 8 nearest
#: candidates of every part (sparse assignment) instead of all pairs.
DENSE_PAIRS = 250_000
_NEAREST = 8


@dataclass
class SubpathInfo:
    """One subpath of a shape: ``depth`` (0 outermost), ``parent`` (index or -1),
    ``children``, signed ``area``, ``centroid`` and box (``lo``, ``hi``) in
    document units, the ``polygon`` of :data:`_PROBE` points and ``turning``,
    the absolute turning number (parts are matched only to parts with the same)."""

    index: int
    depth: int
    parent: int
    children: list[int]
    area: float
    centroid: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    polygon: np.ndarray
    turning: int = 1

    @property
    def size(self) -> float:
        return abs(self.area) ** 0.5


@dataclass
class PartPair:
    """One matched, born or dying part.

    ``kind`` is "morph" (both sides), "shrink" (source only: dies) or "grow"
    (target only: born); ``seed`` is the point a dying part shrinks into (in
    the target's coordinates) or a born part grows from (in the source's);
    ``how`` says it in words, for the note.
    """

    source: int | None
    target: int | None
    kind: str
    seed: np.ndarray | None = None
    how: str = ""


@dataclass
class Matching:
    """The result of :func:`match_parts`: the pairs, both trees, the notes."""

    pairs: list[PartPair]
    source: list[SubpathInfo]
    target: list[SubpathInfo]
    notes: list[tuple[int, str]] = field(default_factory=list)  # (0 source / 1 target, text)

    @property
    def nesting_differs(self) -> bool:
        """Whether the trees differ beyond the number of outer contours (holes, islands)."""
        return _profile(self.source)[1:] != _profile(self.target)[1:]


def describe(paths: list[Path]) -> list[SubpathInfo]:
    """Nesting, position and size of every subpath of one shape (``O(k log k)``)."""
    curves = [Curve(p) for p in paths]
    polys = [uniform_polygon(c, _PROBE) for c in curves]
    # Compound layers are oriented for the nonzero rule (io_svg.layers): outer
    # contours enclose positive area, holes negative.
    signs = [1 if _shoelace(P) >= 0 else -1 for P in polys]
    nest = containment(polys, signs)
    out = []
    for i, P in enumerate(polys):
        x, y = P[:, 0], P[:, 1]
        cross = x * np.roll(y, -1) - np.roll(x, -1) * y
        area = 0.5 * float(cross.sum())
        if abs(area) > 0:
            cx = float(((x + np.roll(x, -1)) * cross).sum()) / (6 * area)
            cy = float(((y + np.roll(y, -1)) * cross).sum()) / (6 * area)
            centroid = np.array([cx, cy])
        else:
            centroid = P.mean(axis=0)
        tau = _turning(curves[i])
        out.append(SubpathInfo(i, int(nest.depths[i]), int(nest.parents[i]), [], area, centroid,
                               P.min(axis=0), P.max(axis=0), P, tau))
    for s in out:
        if s.parent >= 0:
            out[s.parent].children.append(s.index)
    return out


def _turning(curve: Curve) -> int:
    """|turning number| of a subpath, from uniform points and its corners (as it is sampled)."""
    u = distinct(np.concatenate([np.arange(_TURNING_PROBE) / _TURNING_PROBE, curve.corners()]))
    P = curve.points(u)
    keep = np.r_[True, np.any(np.abs(np.diff(P, axis=0)) > 0, axis=1)]  # no zero-length edge
    return abs(int(turning_numbers(P[keep])))


def _shoelace(P: np.ndarray) -> float:
    x, y = P[:, 0], P[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _profile(info: list[SubpathInfo]) -> list[int]:
    """Subpaths per depth: [outer contours, holes, islands, ...]."""
    depth = max((s.depth for s in info), default=0)
    return [sum(s.depth == d for s in info) for d in range(depth + 1)]


def _describe_tree(info: list[SubpathInfo]) -> str:
    words = [("outer contour", "outer contours"), ("hole", "holes"), ("island in a hole", "islands in holes")]
    counts = _profile(info)
    parts = []
    for d, c in enumerate(counts):
        if c:
            one, many = words[d] if d < len(words) else (f"part at depth {d}", f"parts at depth {d}")
            parts.append(f"{c} {one if c == 1 else many}")
    return ", ".join(parts[:-1]) + (" and " if len(parts) > 1 else "") + parts[-1]


def _fit(lo, hi):
    """Centre and scale (longest side) of a box: the frame parts are measured in."""
    return (lo + hi) / 2, float(np.max(hi - lo)) or 1.0


def _features(info, idx, frame):
    centre, scale = frame
    c = np.array([(info[i].centroid - centre) / scale for i in idx]).reshape(-1, 2)
    s = np.array([info[i].size / scale for i in idx])
    lo = np.array([(info[i].lo - centre) / scale for i in idx]).reshape(-1, 2)
    hi = np.array([(info[i].hi - centre) / scale for i in idx]).reshape(-1, 2)
    tau = np.array([info[i].turning for i in idx], dtype=np.int64)
    return c, s, lo, hi, tau


def _cost(fa, fb, ia, ib):
    """Matching cost of parts ``ia`` of one side against ``ib`` of the other (arrays)."""
    ca, sa, la, ha, ta = fa
    cb, sb, lb, hb, tb = fb
    d2 = np.sum((ca[ia] - cb[ib]) ** 2, axis=-1) + (sa[ia] - sb[ib]) ** 2
    w = np.clip(np.minimum(ha[ia], hb[ib]) - np.maximum(la[ia], lb[ib]), 0, None)
    inter = w[..., 0] * w[..., 1]
    area = lambda lo, hi: np.prod(hi - lo, axis=-1)
    union = area(la[ia], ha[ia]) + area(lb[ib], hb[ib]) - inter
    iou = np.where(union > 0, inter / np.where(union > 0, union, 1), 0.0)
    return d2 + OVERLAP_WEIGHT * (1 - iou) + _FORBIDDEN * (ta[ia] != tb[ib])


def _assign(fa, fb) -> list[tuple[int, int]]:
    """Optimal one-to-one assignment (as many pairs as the smaller side)."""
    na, nb = len(fa[0]), len(fb[0])
    if na == 0 or nb == 0:
        return []
    if na * nb <= DENSE_PAIRS:
        ia, ib = np.meshgrid(np.arange(na), np.arange(nb), indexing="ij")
        cost = _cost(fa, fb, ia, ib)
        fine = cost < _FORBIDDEN
        if fine.all() and (na == 1 or nb == 1):  # one part on a side (most icons): the cheapest partner
            k = int(np.argmin(cost))
            return [(k // nb, k % nb)]
        # scipy.optimize costs ~0.5 s to import: only when there is a real assignment to solve.
        from scipy.optimize import linear_sum_assignment

        if fine.all():
            rows, cols = linear_sum_assignment(cost)
            return sorted(zip(rows.tolist(), cols.tolist()))
        # Some pairs are impossible: every part may also stay alone (dummy rows and
        # columns), at a cost above any possible pair, so the most possible pairs are made.
        alone = 2.0 * float(cost[fine].max(initial=0.0)) + 10.0
        big = 1e3 * alone
        M = np.full((na + nb, nb + na), big)
        M[:na, :nb] = np.where(fine, cost, big)
        M[np.arange(na), nb + np.arange(na)] = alone
        M[na + np.arange(nb), np.arange(nb)] = alone
        M[na:, nb:] = 0.0
        rows, cols = linear_sum_assignment(M)
        return sorted((r, c) for r, c in zip(rows.tolist(), cols.tolist()) if r < na and c < nb and fine[r, c])
    return _assign_sparse(fa, fb, na, nb)


def _assign_sparse(fa, fb, na, nb):
    """Thousands of parts: candidates are the nearest centres of each part; a part
    may stay unmatched at a cost above any real pair (dummy rows and columns), so
    a full matching always exists."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import min_weight_full_bipartite_matching
    from scipy.spatial import cKDTree

    k = min(_NEAREST, na, nb)
    _, nb_of_a = cKDTree(fb[0]).query(fa[0], k=k)
    _, na_of_b = cKDTree(fa[0]).query(fb[0], k=k)
    ia = np.concatenate([np.repeat(np.arange(na), k), np.asarray(na_of_b).reshape(-1)])
    ib = np.concatenate([np.asarray(nb_of_a).reshape(-1), np.repeat(np.arange(nb), k)])
    cand = distinct_rows(np.stack([ia, ib], axis=1))
    ia, ib = cand[:, 0], cand[:, 1]
    cost = _cost(fa, fb, ia, ib)
    fine = cost < _FORBIDDEN
    ia, ib, cost = ia[fine], ib[fine], cost[fine]
    alone = 2.0 * float(cost.max(initial=0.0)) + 10.0  # leaving a part unmatched: worse than any pair
    base = 1.0  # every full matching has na + nb edges: a constant keeps weights non-zero
    # Rows: a parts, then one dummy per b part; columns: b parts, then one dummy per a part.
    r = np.concatenate([ia, np.arange(na), na + np.arange(nb), na + ib])
    c = np.concatenate([ib, nb + np.arange(na), np.arange(nb), nb + ia])
    w = np.concatenate([cost, np.full(na, alone), np.full(nb, alone), np.zeros(len(ia))]) + base
    graph = coo_matrix((w, (r, c)), shape=(na + nb, na + nb)).tocsr()
    rows, cols = min_weight_full_bipartite_matching(graph)
    return sorted((int(a), int(cols[a])) for a in range(na) if cols[a] < nb)


def _inside_fraction(poly, other, frame_from, frame_to) -> float:
    """Share of ``poly``'s area (its probe grid) that lies inside ``other`` after
    mapping ``poly`` from one fit frame to the other."""
    (c0, s0), (c1, s1) = frame_from, frame_to
    P = (poly - c0) / s0 * s1 + c1
    lo, hi = P.min(axis=0), P.max(axis=0)
    g = np.linspace(0, 1, 12)
    grid = np.stack(np.meshgrid(lo[0] + g * (hi[0] - lo[0]), lo[1] + g * (hi[1] - lo[1])), -1).reshape(-1, 2)
    mine = points_in_polygon(grid, P)
    if not mine.any():
        return 0.0
    return float(np.count_nonzero(points_in_polygon(grid[mine], other))) / np.count_nonzero(mine)


def _seed(region: SubpathInfo, holes: list[SubpathInfo], want: np.ndarray) -> np.ndarray:
    """A point of ``region`` (inside it, outside ``holes``) near ``want`` with room around it."""
    p = free_point(region.polygon, [h.polygon for h in holes], want)
    return region.centroid.copy() if p is None else p


def match_parts(paths0: list[Path], paths1: list[Path]) -> Matching:
    """Match the subpaths of two shapes as trees; births and deaths with their seeds.

    Parameters
    ----------
    paths0, paths1 : list of svgpathtools.Path
        Closed subpaths of source and target.

    Returns
    -------
    Matching
        ``pairs`` sorted by source index, target-only parts last.
    """
    info = (describe(paths0), describe(paths1))
    whole = tuple(_fit(np.min([s.lo for s in inf], axis=0), np.max([s.hi for s in inf], axis=0))
                  for inf in info)
    pairs: list[PartPair] = []
    notes: list[tuple[int, str]] = []
    roots = tuple([s.index for s in inf if s.parent < 0] for inf in info)
    _match_level(info, roots, whole, None, pairs, notes)
    pairs.sort(key=lambda p: (p.source is None, p.source if p.source is not None else p.target))
    return Matching(pairs, info[0], info[1], notes)


def _match_level(info, idx, frames, parents, pairs, notes):
    """Match the parts ``idx[0]`` against ``idx[1]`` (children of the matched
    ``parents``, or the outer parts when None), then recurse into the pairs."""
    feats = tuple(_features(info[s], idx[s], frames[s]) for s in (0, 1))
    matched = [(idx[0][a], idx[1][b]) for a, b in _assign(*feats)]
    for i, j in matched:
        pairs.append(PartPair(i, j, "morph"))
    done = ({i for i, _ in matched}, {j for _, j in matched})
    for side in (0, 1):
        for k in idx[side]:
            if k not in done[side]:
                _leftover(info, side, k, frames, parents, matched, pairs, notes)
    for i, j in matched:
        kids = (info[0][i].children, info[1][j].children)
        if kids[0] or kids[1]:
            local = tuple(_fit(info[s][p].lo, info[s][p].hi) for s, p in ((0, i), (1, j)))
            _match_level(info, kids, local, (i, j), pairs, notes)


def _word(side):
    return "source" if side == 0 else "target"


def _leftover(info, side, k, frames, parents, matched, pairs, notes):
    """A part of one side without partner: where it is born (or dies), and how to say it."""
    other = 1 - side
    me = info[side][k]
    # Where it is wanted in the other shape: its centroid mapped from this side's fit frame.
    (c_me, s_me), (c_ot, s_ot) = frames[side], frames[other]
    want = (me.centroid - c_me) / s_me * s_ot + c_ot
    verb_born, verb_die = "grows", "shrinks away"
    what = f"{_word(side)} subpath {k}"
    if parents is not None:  # a hole (or island) of a matched contour: it stays in that contour
        host = info[other][parents[other]]
        region, holes = host, [info[other][c] for c in host.children]
        mine = info[side][parents[side]]
        rel = f"a hole of subpath {mine.index}" if me.depth % 2 else f"an island in hole {mine.index}"
        where = f"inside {_word(other)} subpath {host.index}"
        text = f"{what} ({rel}) {verb_die if side == 0 else 'is born'} {where}"
    else:
        region, text = _outer_host(info, side, k, frames, matched, want)
        holes = [] if region is None else [info[other][c] for c in region.children]
    seed = want.copy() if region is None else _seed(region, holes, want)
    src, tgt = (k, None) if side == 0 else (None, k)
    kind = "shrink" if side == 0 else "grow"
    pairs.append(PartPair(src, tgt, kind, seed, text))
    notes.append((side, text))
    # Its holes and islands go with it: the same seed, so the subtree stays nested.
    stack = list(me.children)
    while stack:
        c = stack.pop(0)
        stack.extend(info[side][c].children)
        sub = (c, None) if side == 0 else (None, c)
        how = f"{_word(side)} subpath {c} {'shrinks away with' if side == 0 else verb_born + ' with'} subpath {k}"
        pairs.append(PartPair(*sub, kind, seed, how))
        notes.append((side, how))


def _outer_host(info, side, k, frames, matched, want):
    """An outer part without partner: the part of the other shape it splits from
    (overlap says so) or emerges from (nearest matched neighbour)."""
    other = 1 - side
    me = info[side][k]
    what = f"{_word(side)} subpath {k}"
    partner = {(a if side == 0 else b): (b if side == 0 else a) for a, b in matched}
    best, share = None, 0.0
    for j in (b if side == 0 else a for a, b in matched):
        f = _inside_fraction(me.polygon, info[other][j].polygon, frames[side], frames[other])
        if f > share:
            best, share = j, f
    if best is not None and share >= SPLIT_FRACTION:
        mate = next(a if side == 0 else b for a, b in matched if (b if side == 0 else a) == best)
        if side == 1:
            text = f"source subpath {best} splits into target subpaths {mate} and {k}"
        else:
            text = f"source subpaths {mate} and {k} merge into target subpath {best}"
        return info[other][best], text
    # Nearest matched neighbour on this side (by centroid), whose partner it emerges from.
    mine = [m for m in partner]
    if not mine:  # nothing matched at this level: it grows from (shrinks into) its own centre
        verb = "is born from its own centre" if side == 1 else "shrinks away into its own centre"
        return None, f"{what} {verb}"
    near = min(mine, key=lambda m: float(np.sum((info[side][m].centroid - me.centroid) ** 2)))
    host = info[other][partner[near]]
    if side == 1:
        text = f"{what} is born from source subpath {host.index} (the partner of its nearest neighbour)"
    else:
        text = f"{what} shrinks away into target subpath {host.index} (the partner of its nearest neighbour)"
    return host, text


def pair_subpaths(
    paths0: list[Path],
    paths1: list[Path],
    *,
    unpaired: str = "shrink",
) -> list[tuple[int | None, int | None]]:
    """Pairs (source index, target index); None marks a part born or dying.

    Parameters
    ----------
    paths0, paths1 : list of svgpathtools.Path
    unpaired : {"refuse", "shrink"}
        "refuse": raise when some part has no partner.

    Returns
    -------
    list of (int or None, int or None)
        Sorted by source index; target-only subpaths (``(None, j)``) last.

    Raises
    ------
    InputError
        Parts without a partner and ``unpaired="refuse"``: the message names
        them and says how the two trees differ.
    """
    return [(p.source, p.target) for p in matched_parts(paths0, paths1, unpaired=unpaired).pairs]


def matched_parts(paths0: list[Path], paths1: list[Path], *, unpaired: str = "shrink") -> Matching:
    """:func:`match_parts`, refusing leftovers when ``unpaired="refuse"``."""
    if unpaired not in UNPAIRED_MODES:
        raise InputError(f"{unpaired!r} is not a valid unpaired option, must be one of {', '.join(UNPAIRED_MODES)}")
    if len(paths0) == 1 and len(paths1) == 1:
        one = [SubpathInfo(0, 0, -1, [], 0.0, np.zeros(2), np.zeros(2), np.zeros(2), np.zeros((0, 2)))]
        return Matching([PartPair(0, 0, "morph")], one, one)
    m = match_parts(paths0, paths1)
    lonely = [p for p in m.pairs if p.kind != "morph"]
    if lonely and unpaired == "refuse":
        parts = []
        src = [str(p.source) for p in lonely if p.target is None]
        tgt = [str(p.target) for p in lonely if p.source is None]
        if src:
            parts.append(f"source subpath{'s' if len(src) > 1 else ''} {', '.join(src)}")
        if tgt:
            parts.append(f"target subpath{'s' if len(tgt) > 1 else ''} {', '.join(tgt)}")
        differs = "the nesting differs: " if m.nesting_differs else ""
        raise InputError(
            f"{differs}the source has {_describe_tree(m.source)} and the target {_describe_tree(m.target)}; "
            f"{' and '.join(parts)} {'has' if len(lonely) == 1 else 'have'} no partner "
            f"(matched as trees by position, size and overlap). "
            f"Leave out --unpaired refuse to let unmatched parts be born and die inside the "
            f"part they belong to, or use --subpath K to morph one subpath"
        )
    return m
