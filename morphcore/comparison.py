"""regmorph against the baselines on one correspondence (SPEC 4, ``regmorph compare``).

For every method the same polygons and times are used, and each frame is
judged from its vertices (plus, for angle-length, the signed lengths that
built it):

- *irregular*: a cusp (a turn within CUSP_MARGIN of pi), an edge of length
  <= MIN_EDGE_RATIO of the perimeter or drawn backwards (negative angle-length
  L_j), or a turning number other than the one the frame should have (the
  inputs'; with flips, the one before or after each flip; for a baseline
  between different turning numbers, any value between the two);
- *turning-number changes*: how often the frames' turning number changes
  between consecutive frames (a morph with flips makes exactly |tau1 - tau0|);
- *minimum edge ratio*: min over frames and edges of L_j(t) / ((1-t) L^0_j +
  t L^1_j), unit lengths, signed: 1 means an edge is as long as its ideal
  length, <= 0 that it vanished or reversed;
- *new self-intersections*: frames with more meeting pairs of non-adjacent
  edges than either input has;
- *minimum width ratio*: min over frames of the narrowest width over the
  width interpolated between the ends (:mod:`morphcore.width`): near 0 when a
  thin part collapses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .baselines import METHODS, baseline
from .certificate import certify
from .errors import InputError, RegmorphError
from .intersections import self_intersections
from .ideal import prepare
from .pipeline import morph
from .polygon import MIN_EDGE_RATIO, edge_lengths
from .width import width_ratio

__all__ = ["MethodStats", "compare_methods", "combine", "CROSSING_FREE", "COMPARED"]

#: regmorph's crossing-free mode (:mod:`morphcore.crossing_free`) as a row of the comparison.
CROSSING_FREE = "regmorph-avoid"
#: Every row compare can show: regmorph, its crossing-free mode, the baselines.
COMPARED = ("regmorph", CROSSING_FREE) + METHODS[1:]


@dataclass
class MethodStats:
    """Per-frame results of one method on one pair (arrays over frames).

    ``error`` is set (and the arrays are empty) when the method could not run,
    e.g. regmorph on a pair whose closing is infeasible. ``seconds`` is the
    method's time when the caller measured it (``compare_methods(timed=...)``),
    else None: morphcore itself keeps no clock.
    """

    method: str
    times: np.ndarray
    frames: np.ndarray | None
    irregular: np.ndarray
    turning: np.ndarray
    min_ratio: np.ndarray
    intersections: np.ndarray
    new_intersections: np.ndarray
    seconds: float | None
    error: str | None = None
    width: np.ndarray | None = None

    @property
    def n_irregular(self) -> int:
        return int(self.irregular.sum())

    @property
    def tau_changes(self) -> int:
        return int(np.count_nonzero(np.diff(self.turning)))

    @property
    def min_edge_ratio(self) -> float:
        return float(self.min_ratio.min()) if self.min_ratio.size else float("nan")

    @property
    def n_new_intersections(self) -> int:
        return int(self.new_intersections.sum())

    @property
    def min_width_ratio(self) -> float:
        """Smallest narrowest-width ratio over the frames (:mod:`morphcore.width`)."""
        if self.width is None or not np.isfinite(self.width).any():
            return float("nan")
        return float(np.nanmin(np.where(np.isfinite(self.width), self.width, np.nan)))

    def to_dict(self) -> dict:
        """Summary numbers, for JSON."""
        return {
            "method": self.method,
            "frames": int(len(self.times)),
            "irregular_frames": self.n_irregular,
            "turning_number_changes": self.tau_changes,
            "turning_numbers": sorted(set(int(x) for x in self.turning)),
            "min_edge_ratio": self.min_edge_ratio,
            "frames_with_new_self_intersections": self.n_new_intersections,
            "min_width_ratio": self.min_width_ratio,
            "seconds": self.seconds,
            "error": self.error,
        }


def _stats(method, times, frames, lengths, expected, ideal, base_cross, seconds) -> MethodStats:
    if isinstance(expected, tuple):
        # A baseline between different turning numbers must change it somewhere; any
        # value between the two is accepted (its cusps are caught by the other tests).
        lo, hi = expected
        tau = certify(frames, lo).turning_number
        expected = np.where((tau >= lo) & (tau <= hi), tau, lo)
    cert = certify(frames, expected)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = (lengths / ideal).min(axis=-1)
    ratio = np.nan_to_num(ratio, nan=-np.inf)
    irregular = ~cert.regular | (lengths <= MIN_EDGE_RATIO).any(axis=-1)
    cross = self_intersections(frames)
    with np.errstate(invalid="ignore"):
        width = width_ratio(frames, times)
    return MethodStats(method, times, frames, irregular, cert.turning_number, ratio, cross,
                       cross > base_cross, seconds, width=width)


def _untimed(work):
    return work(), None


def compare_methods(P0, P1, times, methods=COMPARED, *, allow_flips: bool = False,
                    timed=_untimed) -> list[MethodStats]:
    """Run each method on one corresponding pair and judge every frame.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Corresponding source and target vertices.
    times : array_like of floats in [0, 1]
    methods : sequence of str
        Names from :data:`COMPARED`: regmorph, ``regmorph-avoid`` (the
        crossing-free mode; as regmorph with flips) and the baselines.
    allow_flips : bool
        regmorph morphs different turning numbers of one sign with flips
        (the baselines always get the plain ideal curve, as in Figure 12).
    timed : callable, optional
        ``timed(work) -> (work(), seconds)``: how to time each method (the
        CLI passes a clock; by default nothing is timed and ``seconds`` is None).

    Returns
    -------
    list of :class:`MethodStats`, in the order of ``methods``.

    Examples
    --------
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> [(s.method, s.n_irregular) for s in compare_methods(sq, 2 * sq, np.linspace(0, 1, 5))]
    [('regmorph', 0), ('regmorph-avoid', 0), ('angle-length', 0), ('angle-length-uniform', 0), ('linear', 0)]
    """
    for m in methods:
        if m not in COMPARED:
            raise InputError(f"{m!r} is not a valid method, must be one of {', '.join(repr(x) for x in COMPARED)}")
    times = np.atleast_1d(np.asarray(times, dtype=np.float64))
    plain = prepare(P0, P1, check_turning=False)
    t = times[:, None]
    ideal = (1 - t) * plain.L0 + t * plain.L1
    base_cross = int(max(self_intersections(plain.P0)[0], self_intersections(plain.P1)[0]))
    out: list[MethodStats] = []
    for m in methods:
        frames, seconds = timed(lambda m=m: _frames_of(m, plain, times, allow_flips))
        if isinstance(frames, RegmorphError):
            empty = np.zeros(0)
            out.append(MethodStats(m, times, None, empty.astype(bool), empty.astype(np.int64), empty,
                                   empty.astype(np.int64), empty.astype(bool), seconds,
                                   error=" ".join(str(frames).split())))
            continue
        if m in ("regmorph", CROSSING_FREE):
            res = frames
            ell = edge_lengths(res.frames)
            frames, lengths = res.frames, ell / ell.sum(axis=-1, keepdims=True)
            expected = res.certificates.expected_turning_number
        else:
            frames, lengths = frames.frames, frames.lengths
            # The baselines should keep the inputs' turning number; between different
            # ones, any value between the two.
            expected = plain.tau if plain.tau == plain.tau1 else (
                min(plain.tau, plain.tau1), max(plain.tau, plain.tau1))
        out.append(_stats(m, times, frames, lengths, expected, ideal, base_cross, seconds))
    return out


def _frames_of(method: str, plain, times, allow_flips: bool):
    """What a method computes (the part ``compare`` times): a Morph, a Baseline, or
    the RegmorphError that stopped it (returned, so that its time is measured too)."""
    try:
        if method in ("regmorph", CROSSING_FREE):
            res = morph(plain.P0, plain.P1, times, allow_flips=allow_flips)
            if method == CROSSING_FREE and not res.setup.flips:
                from .crossing_free import avoid_crossings

                res, _ = avoid_crossings(plain.P0, plain.P1, times, first=res)
            return res
        return baseline(method, None, None, times, setup=plain)
    except RegmorphError as exc:
        return exc


def combine(per_pair: list[list[MethodStats]]) -> list[MethodStats]:
    """Merge the stats of several pairs (a compound shape) method by method.

    A frame is irregular if it is irregular in any pair; turning numbers add
    up; the minimum ratio is the minimum; times add up.
    """
    if len(per_pair) == 1:
        return per_pair[0]
    merged = []
    for rows in zip(*per_pair):
        first = rows[0]
        err = next((r.error for r in rows if r.error), None)
        if err:
            merged.append(MethodStats(first.method, first.times, None, np.zeros(0, bool), np.zeros(0, np.int64),
                                      np.zeros(0), np.zeros(0, np.int64), np.zeros(0, bool),
                                      _total(r.seconds for r in rows), error=err))
            continue
        merged.append(MethodStats(
            first.method, first.times, None,
            np.any([r.irregular for r in rows], axis=0),
            np.sum([r.turning for r in rows], axis=0),
            np.min([r.min_ratio for r in rows], axis=0),
            np.sum([r.intersections for r in rows], axis=0),
            np.any([r.new_intersections for r in rows], axis=0),
            _total(r.seconds for r in rows),
            width=np.min([r.width for r in rows], axis=0),
        ))
    return merged


def _total(seconds) -> float | None:
    """Sum of the pairs' times, or None when any was not measured."""
    seconds = list(seconds)
    return None if any(s is None for s in seconds) else sum(seconds)
