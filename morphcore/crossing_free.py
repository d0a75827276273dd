"""The crossing-free mode: no frame crosses itself unless an end does (docs/crossings.md).

The paper guarantees regular frames (no cusp, one turning number), not simple
ones. This mode keeps every guarantee (each frame it returns is the frame of a
certified regular homotopy: Algorithm 1, or the network morph of section 8.1)
and, when the plain morph has frames with *new* self-crossings (more meeting
edge pairs than either end has) or squeezes a thin part shut (narrowest width
below :data:`WAIST_RATIO` of the ends' on one of :data:`WIDTH_FRAMES` frames,
:mod:`morphcore.width`), searches, cheapest first:

1. the **correspondence**: the target's start shifts whose angle work (5.6)
   is within :data:`SHIFT_COST_FACTOR` of the best one (local minima of the
   work over shifts, at most :data:`MAX_SHIFTS`), nearest to optimal first;
   not when the correspondence is the user's (anchors, nodes: ``shifts=False``);
2. **automatic diagonals** (:mod:`morphcore.auto_diagonals`): the network
   morph (8.1) with diagonals across the thin parts of both shapes, at the
   aligned start and then at the other candidate shifts; then the same with
   the relaxed choice (:data:`morphcore.auto_diagonals.RELAXED`).

The first candidate without a new crossing is taken (candidates are judged
on at most :data:`PROBE_FRAMES` of the frames asked for plus the plain
morph's crossing ones; the one taken is then computed, and counted, at every
time); when none has, the one with the fewest crossing frames is, and
the frames that still cross are reported with the reason. When the plain
morph does not cross, the cost of the mode is one detection pass
(:func:`new_crossings`: GEOS's simplicity test, then counting the frames it
finds not simple) and the width of WIDTH_FRAMES frames.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .distinct import distinct
from .errors import RegmorphError
from .intersections import self_intersections, simple_frames
from .width import least_ratio, narrowest_width

__all__ = ["CROSSING_MODES", "SHIFT_COST_FACTOR", "MAX_SHIFTS", "PROBE_FRAMES", "WAIST_RATIO", "ACCEPT_WIDTH", "WIDTH_FRAMES", "CrossingReport", "new_crossings",
           "candidate_shifts", "avoid_crossings", "morph_as_planned", "not_searched"]

#: ``avoid`` searches for a crossing-free morph; ``allow`` is the paper's plain morph.
CROSSING_MODES = ("avoid", "allow")
#: Start shifts whose angle work is at most this multiple of the best one are tried.
SHIFT_COST_FACTOR = 1.25
#: Most start shifts tried (besides the best one).
MAX_SHIFTS = 6
#: A morph whose narrowest width (morphcore.width) falls below this fraction of
#: the ends' on any of WIDTH_FRAMES frames counts as collapsing a thin part and is
#: searched like a crossing one (the Font Awesome arrows' waist: 0.036).
WAIST_RATIO = 0.25
#: Once the search runs (the plain morph crosses or narrows below WAIST_RATIO), a
#: candidate ends it only when it is also at least this wide on the checked frames;
#: else the search goes on and the best candidate (fewest crossing frames, then the
#: widest up to this) is taken.
ACCEPT_WIDTH = 0.5
#: Interior frames, evenly spread, whose width is checked (a collapse is slow: it
#: spans many frames).
WIDTH_FRAMES = 7
#: Points per frame the width check measures to (morphcore.width's ``targets``).
WIDTH_TARGETS = 128
#: Frames with at least this many vertices are first tested by GEOS (shapely, whose
#: import, about 20 ms, then pays off: counting costs 0.4 ms a frame at n = 2000);
#: smaller ones, e.g. a typical icon's parts, are counted without importing it.
QUICK_TEST_VERTICES = 500
#: Candidates are judged on at most about this many frames (plus as many of the
#: plain morph's crossing ones); the one chosen is then computed at every time.
PROBE_FRAMES = 64


@dataclass(frozen=True)
class CrossingReport:
    """What the crossing-free mode did for one pair.

    Attributes
    ----------
    method : str
        ``"plain"`` (the morph did not cross), ``"shift"``, ``"diagonals"`` or
        ``"shift+diagonals"`` (what removed the crossings, or reduced them most);
        ``"not searched"`` for a morph the mode does not apply to (:func:`not_searched`).
    shift : int
        Target vertices were rolled by this many places (0: the usual start).
    diagonals : tuple of (i, j)
        Automatic diagonals of the network morph (empty for Algorithm 1).
    end_crossings : int
        Meeting edge pairs of the ends (the larger of the two): frames are
        compared with it.
    frames : tuple of int
        Frames that still have new self-crossings.
    plain_frames : int
        Frames with new self-crossings in the plain morph.
    tried : tuple of (str, int)
        Each candidate tried and its number of crossing frames.
    reason : str or None
        Why frames still cross, or a part still narrows below WAIST_RATIO, when so.
    width, plain_width : float
        Smallest narrowest-width ratio on the WIDTH_FRAMES checked frames, of the
        morph taken and of the plain morph.
    """

    method: str
    shift: int
    diagonals: tuple
    end_crossings: int
    frames: tuple
    plain_frames: int
    tried: tuple = ()
    reason: str | None = None
    width: float = 1.0
    plain_width: float = 1.0

    def to_dict(self) -> dict:
        out = {"method": self.method, "shift": int(self.shift),
               "diagonals": [[int(i), int(j)] for i, j in self.diagonals],
               "end_crossings": int(self.end_crossings), "frames_with_new_crossings": list(self.frames),
               "plain_frames_with_new_crossings": int(self.plain_frames),
               "tried": [{"candidate": c, "frames_with_new_crossings": int(k)} for c, k in self.tried],
               "reason": self.reason}
        if self.method != "not searched":  # the width check ran
            out.update(checked_width_ratio=float(self.width), plain_checked_width_ratio=float(self.plain_width))
        return out


def new_crossings(frames: np.ndarray, end_crossings: int) -> np.ndarray:
    """(T,) bool: frames with more meeting edge pairs than ``end_crossings``.

    When the ends are simple (``end_crossings`` 0, the usual case) and the frames
    have at least :data:`QUICK_TEST_VERTICES` vertices, GEOS's quick simplicity test
    goes first (:func:`morphcore.intersections.simple_frames`) and only the frames it
    finds not simple are counted."""
    frames = np.asarray(frames, dtype=np.float64)
    if end_crossings == 0 and frames.ndim == 3 and frames.shape[1] >= QUICK_TEST_VERTICES:
        bad = ~simple_frames(frames)
        if bad.any():
            bad[bad] = self_intersections(frames[bad]) != 0  # -1: not finite
        return bad
    counts = self_intersections(frames)
    return (counts > end_crossings) | (counts < 0)


def _shift_costs(P0: np.ndarray, P1: np.ndarray) -> np.ndarray:
    """Angle work (5.6) of every cyclic shift d of the target (its vertex d to vertex 0),
    with the best 2 pi multiple for each, weighted as the alignment weighs it; by FFT."""
    from .align import shift_costs
    from .ideal import prepare
    from .polygon import edge_angles

    s = prepare(P0, P1, check_turning=False)  # with flips the turning numbers differ
    return shift_costs(edge_angles(P0), edge_angles(P1), s.tau1, 0.5 * (s.L0 + s.L1))[0]


def candidate_shifts(P0, P1, *, factor: float = SHIFT_COST_FACTOR, limit: int = MAX_SHIFTS) -> list[int]:
    """Start shifts other than 0 whose angle work is within ``factor`` of shift 0's
    (the aligned start), local minima over shifts, cheapest first."""
    cost = _shift_costs(np.asarray(P0, float), np.asarray(P1, float))
    best = max(float(cost[0]), 1e-300)
    local = (cost <= np.roll(cost, 1)) & (cost <= np.roll(cost, -1))
    local[0] = False
    picks = np.flatnonzero(local & (cost <= factor * best))
    return [int(d) for d in picks[np.argsort(cost[picks], kind="stable")][:limit]]


def _run(P0, P1, times, diagonals, solver, allow_flips=False, setup=None):
    """A certified morph (Algorithm 1, or the network morph with ``diagonals``) as a Morph;
    ``setup``: the network's :func:`morphcore.network.prepare_network`, when known."""
    from .ideal import prepare
    from .pipeline import Morph, morph

    if not diagonals:
        return morph(P0, P1, times, solver=solver, allow_flips=allow_flips)
    from .network import morph_network

    nm = morph_network(P0, P1, diagonals, times, solver=solver, setup=setup)
    return Morph(frames=nm.frames, times=nm.times, certificates=nm.certificates, iterations=nm.iterations,
                 setup=prepare(P0, P1), solver=solver, notes=list(nm.notes), fallback=nm.fallback,
                 rungs=nm.rungs)


def _probe(bad: np.ndarray) -> np.ndarray:
    """Indices of the frames candidates are judged on: all of them up to
    PROBE_FRAMES, else PROBE_FRAMES evenly spread plus up to as many crossing ones."""
    T = len(bad)
    if T <= PROBE_FRAMES:
        return np.arange(T)
    even = distinct(np.linspace(0, T - 1, PROBE_FRAMES).round().astype(np.int64))
    crossing = np.flatnonzero(bad)
    crossing = crossing[np.linspace(0, len(crossing) - 1, min(len(crossing), PROBE_FRAMES)).astype(np.int64)]
    return np.union1d(even, crossing)


def avoid_crossings(P0, P1, times, *, first=None, solver: str = "newton", allow_flips: bool = False,
                    shifts: bool = True):
    """The crossing-free morph of one corresponding pair (module docstring).

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Corresponding regular polygons with one turning number.
    times : array_like of floats in [0, 1]
    first : Morph, optional
        The plain morph of this pair at ``times``, when already computed.
    solver : {"newton", "ecos"}
    allow_flips : bool
        Turning numbers may differ (:func:`morphcore.pipeline.morph`'s flips): then
        only start shifts are searched (the network morph carries no flips).
    shifts : bool
        Search start shifts. False when the correspondence is the user's (by
        anchors or by nodes): a shift would give it up, so only diagonals are
        searched (which keep every vertex's partner).

    Returns
    -------
    (Morph, CrossingReport)
        Every frame of the Morph is certified regular.

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> m, rep = avoid_crossings(sq, 2 * sq, [0, 0.5, 1])
    >>> rep.method, rep.frames, bool(m.certificates.all_regular)
    ('plain', (), True)
    """
    from .auto_diagonals import RELAXED, DiagonalSearch
    from .pipeline import morph

    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    times = np.atleast_1d(np.asarray(times, dtype=np.float64))
    plain = first if first is not None else morph(P0, P1, times, solver=solver, allow_flips=allow_flips)
    flips = bool(plain.setup.flips)
    P0, P1 = plain.setup.P0, plain.setup.P1  # repeated points removed
    # Detection first (GEOS's simplicity test of every frame, counting only those it
    # finds not simple): when nothing crosses (and no part thins) it is, with the width
    # of WIDTH_FRAMES frames, all the mode costs.
    ends = int(self_intersections(np.stack([P0, P1])).max())
    bad = new_crossings(plain.frames, ends)
    # With flips a loop is born or dies: the width across it must go to zero, so only
    # crossings are searched for.
    waist = _width_frames(times) if not flips else np.arange(0)
    widths = narrowest_width(np.concatenate([P0[None], P1[None], plain.frames[waist]]), targets=WIDTH_TARGETS)
    end_widths = widths[:2]
    width0 = least_ratio(widths[2:], times[waist], end_widths)
    if not bad.any() and width0 >= WAIST_RATIO:
        rep = CrossingReport("plain", 0, (), ends, (), 0, width=width0, plain_width=width0)
        return replace(plain, crossings=rep), rep
    # Candidates are judged on at most PROBE_FRAMES of the frames (evenly spread, the
    # plain morph's crossing ones, the width frames); the one taken is then computed
    # at every time. Better = fewer crossing frames, then wider (up to WAIST_RATIO).
    probe = np.union1d(_probe(bad), waist)
    at_waist = np.searchsorted(probe, waist)

    def key(crossing, width):
        return (int(crossing), -min(width, ACCEPT_WIDTH))

    best = (key(bad[probe].sum(), width0), "plain", 0, (), plain, bad, width0)
    tried = [("plain", int(bad.sum()))]

    judged: dict = {}  # (shift, diagonals) -> (morph, crossing frames, width) or None

    search = DiagonalSearch(P0, P1)  # each chord's insideness tested once for every shift and tier

    def judge(shift, diagonals):
        try:
            m = _run(P0, np.roll(P1, -shift, axis=0), times[probe], diagonals, solver, flips,
                     search.setup(shift, diagonals))
        except RegmorphError:
            return None
        if not m.certificates.all_regular:
            return None
        return m, new_crossings(m.frames, ends), _min_width(m.frames[at_waist], times[waist], end_widths)

    def consider(label, shift, diagonals):
        nonlocal best
        got = judged.get((shift, tuple(diagonals)), False)
        if got is False:  # a candidate met again (the relaxed choice can be the default one) is not run again
            got = judged[(shift, tuple(diagonals))] = judge(shift, diagonals)
        if got is None:
            tried.append((label, -1))
            return False
        m, b, w = got
        tried.append((label, int(b.sum())))
        if key(b.sum(), w) < best[0]:
            best = (key(b.sum(), w), label, shift, tuple(diagonals), m, b, w)
        return best[0] == key(0, ACCEPT_WIDTH)

    shifts = candidate_shifts(P0, P1) if shifts else []
    done = any(consider(f"shift {d}", d, ()) for d in shifts)
    tiers = () if flips else ({}, dict(zip(("max_thinness", "fat_face"), RELAXED)))
    for tier, d in ((tier, d) for tier in tiers for d in [0, *shifts]):
        if done:
            break
        diags = search.choose(d, **tier)
        label = f"{len(diags)} {'relaxed ' if tier else ''}diagonals"
        done = bool(diags) and consider(f"shift {d} + {label}" if d else label, d, diags)
    _, label, shift, diags, m, b, width = best
    if label != "plain" and len(probe) < len(times):
        m = _run(P0, np.roll(P1, -shift, axis=0), times, diags, solver, flips, search.setup(shift, diags))
        b = new_crossings(m.frames, ends)
        if not m.certificates.all_regular or b.sum() > bad.sum():  # worse at the other times
            label, shift, diags, m, b, width = "plain", 0, (), plain, bad, width0
        tried.append((f"{label} at all {len(times)} times", int(b.sum())))
    method = "plain" if label == "plain" else ("shift+diagonals" if shift and diags else
                                                "diagonals" if diags else "shift")
    reasons = []
    if b.any():
        what = ("start shifts only: the network morph of the automatic diagonals carries no flips" if flips
                else "automatic diagonals")
        reasons.append(f"none of {len(tried)} candidates (start shifts within {SHIFT_COST_FACTOR:g} x the "
                       f"best angle work, {what}) morphs without crossing")
        if ends:
            reasons.append(f"the ends themselves cross ({ends} meeting edge pairs)")
    if width < WAIST_RATIO:
        reasons.append(f"a part narrows to {width:.2f} of its width at the ends (no candidate keeps it "
                       f"above {WAIST_RATIO:g})")
    notes = list(m.notes)
    why = "self-crossings" if bad.any() else "a thin part closing up"
    if shift:
        notes.append(f"to avoid {why} the target's start point moved by {shift} of {len(P0)} points")
    if diags:
        notes.append(f"to avoid {why} the shape morphs as a network with {len(diags)} automatic "
                     f"diagonal(s) (section 8.1)")
    rep = CrossingReport(method, shift, diags, ends, tuple(int(f) for f in np.flatnonzero(b)),
                         int(bad.sum()), tuple(tried), "; ".join(reasons) or None, width=width,
                         plain_width=width0)
    return replace(m, notes=notes, crossings=rep), rep


def not_searched(m, reason: str):
    """``m`` with a CrossingReport (method ``"not searched"``, ``reason``) of its frames
    with new self-crossings: for morphs the mode does not apply to (a baseline), so that
    the report and the warning say why the frames were not searched."""
    ends = int(self_intersections(np.stack([m.setup.P0, m.setup.P1])).max())
    frames = tuple(int(f) for f in np.flatnonzero(new_crossings(m.frames, ends)))
    rep = CrossingReport("not searched", 0, (), ends, frames, len(frames), reason=reason)
    return replace(m, crossings=rep)


def _width_frames(times: np.ndarray) -> np.ndarray:
    """Indices of the WIDTH_FRAMES interior frames whose narrowest width is checked."""
    T = len(times)
    if T <= 2:
        return np.arange(T)
    return distinct(np.linspace(0, T - 1, WIDTH_FRAMES + 2).round().astype(np.int64)[1:-1])


def _min_width(frames: np.ndarray, times: np.ndarray, end_widths: np.ndarray) -> float:
    """Smallest narrowest width of ``frames`` over the width interpolated between the ends."""
    if len(frames) == 0:
        return 1.0
    return least_ratio(narrowest_width(frames, targets=WIDTH_TARGETS), times, end_widths)


def morph_as_planned(P0, P1, times, report: CrossingReport, *, solver: str = "newton",
                     allow_flips: bool = False):
    """The morph :func:`avoid_crossings` chose (its start shift and diagonals), at
    other ``times`` (e.g. a filmstrip's): the same homotopy, evaluated elsewhere."""
    from .ideal import prepare

    setup = prepare(P0, P1, check_turning=not allow_flips)
    m = _run(setup.P0, np.roll(setup.P1, -report.shift, axis=0), np.atleast_1d(np.asarray(times, float)),
             report.diagonals, solver, allow_flips)
    return replace(m, crossings=report)
