"""Will regmorph's projection be feasible for every t? (SPEC 5, Theorem A.1)

The closing (5.1) at time t needs strictly positive lengths L with
sum L_j e^{i phibar_j(t)} = 0. The cases:

- tau0 = tau1 != 0: always feasible (Theorem 5.1).
- tau0 = tau1 = 0: feasible at t iff spread(t) = max_j phibar_j - min_j phibar_j > pi
  (Theorem A.1 / Lemma 5.3; consecutive ideal angles differ by interpolated
  turns, which stay in (-pi, pi)). With phibar_j(t) = phi^0_j + t (phi^1_j - phi^0_j),
  max_j is a maximum of affine functions of t, hence convex, and -min_j is too:
  spread is convex and piecewise linear in t, so the set where it is <= pi is
  one interval, found here exactly (golden section for the minimum, bisection
  for the ends). A sufficient condition for all t: a pair (i, j) with
  phi^0_i - phi^0_j > pi and phi^1_i - phi^1_j > pi.
  The integer k of (5.6) adds 2 pi k t to *every* ideal angle at time t and so
  cannot change the spread: other k never help. Other correspondences can: a
  cyclic start shift of the target, or traversing it the other way (a
  zero-turning-number curve keeps tau = 0 when reversed).
- tau0 != tau1, both of one sign: |tau1 - tau0| flips are needed
  (:mod:`morphcore.flips`).
- otherwise (opposite signs, or one of them 0): no regular homotopy and no
  guaranteed flip morph.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .align import _corr as _correlate  # c[s] = sum_j x[j] y[(j + s) % n], by FFT
from .errors import RegmorphError
from .ideal import prepare, spread
from .tolerances import ANGLE_MARGIN
from .polygon import edge_angles, edge_lengths

__all__ = [
    "CASES",
    "Alternative",
    "Feasibility",
    "spread",
    "min_spread",
    "infeasible_interval",
    "sufficient_pair",
    "zero_alternatives",
    "check_pair",
]

#: Golden-section steps for the minimum of the spread (shrinks [0, 1] to ~1e-13).
_GOLDEN_STEPS = 64
#: Bisection steps for the ends of the infeasible interval.
_BISECT_STEPS = 60
#: Start shifts scored per numpy block.
_SHIFT_BLOCK = 256
#: Shifts whose minimum spread is searched per block, in order of work.
_GOLDEN_BLOCK = 8
#: Most shifts per direction whose minimum spread is searched (the rest fail at t = 1/2 or cost more work).
_MAX_GOLDEN_SHIFTS = 256
#: Names of the cases of SPEC 5.
CASES = ("equal", "zero", "flips", "opposite")


@dataclass(frozen=True)
class Alternative:
    """A correspondence that makes a zero-turning-number morph feasible.

    ``shift``: target vertex ``shift`` (of the traversal below) corresponds to
    source vertex 0; ``reversed``: the target is traversed backwards (vertex
    order P1[::-1]); ``min_spread``: the smallest spread over t (> pi);
    ``work``: the angle work sum_j w_j (phi^1_{j+shift} + 2 pi k - phi^0_j)^2
    at the best k (lower is closer to the given correspondence's intent).
    """

    shift: int
    reversed: bool
    min_spread: float
    work: float

    def describe(self, n: int) -> str:
        way = "reversed, " if self.reversed else ""
        return (f"{way}start shifted by {self.shift} of {n} vertices "
                f"(s = {self.shift / n:.4f} of the target's length)")


@dataclass
class Feasibility:
    """The verdict of :func:`check_pair`.

    Attributes
    ----------
    case : one of :data:`CASES`
    tau0, tau1 : int
    possible : bool
        A regular homotopy exists (tau0 == tau1).
    feasible : bool
        regmorph's morph, as prepared (with flips when ``allow_flips``), closes
        for every t.
    flips_needed : int
    flips : tuple of :class:`morphcore.flips.Flip` (the plan ``--allow-flips`` would use)
    min_spread, t_min : float or None
        tau = 0: the smallest spread of the ideal angles over t, and where.
    infeasible : (lo, hi) or None
        tau = 0: the closed t-interval where the spread is <= pi.
    sufficient : (i, j) or None
        tau = 0: a pair of edges proving feasibility for every t.
    alternatives : list of :class:`Alternative`
        tau = 0 and infeasible: correspondences that would work, best first.
    reason : str
        One sentence.
    """

    case: str
    tau0: int
    tau1: int
    possible: bool
    feasible: bool
    flips_needed: int = 0
    flips: tuple = ()
    min_spread: float | None = None
    t_min: float | None = None
    infeasible: tuple[float, float] | None = None
    sufficient: tuple[int, int] | None = None
    alternatives: list = field(default_factory=list)
    reason: str = ""
    n: int = 0

    def to_dict(self) -> dict:
        """Plain numbers, for JSON."""
        return {
            "case": self.case,
            "turning_numbers": [self.tau0, self.tau1],
            "regular_homotopy_possible": self.possible,
            "feasible": self.feasible,
            "flips_needed": self.flips_needed,
            "flips": [{"vertex": f.vertex, "t": f.t, "direction": f.direction} for f in self.flips],
            "min_spread": self.min_spread,
            "t_min": self.t_min,
            "infeasible_interval": None if self.infeasible is None else list(self.infeasible),
            "sufficient_pair": None if self.sufficient is None else list(self.sufficient),
            "alternatives": [
                {"shift": a.shift, "reversed": a.reversed, "s": a.shift / self.n if self.n else 0.0,
                 "min_spread": a.min_spread, "work": a.work}
                for a in self.alternatives
            ],
            "reason": self.reason,
        }


def min_spread(phi0: np.ndarray, phi1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum over t in [0, 1] of the (convex) spread, and where; ``phi1`` may be (m, n).

    Golden-section search, vectorised over the rows of ``phi1``.
    """
    phi1 = np.asarray(phi1, dtype=np.float64)
    shape = phi1.shape[:-1]
    g = (np.sqrt(5) - 1) / 2
    a = np.zeros(shape)
    b = np.ones(shape)
    c = b - g * (b - a)
    d = a + g * (b - a)
    fc = spread(phi0, phi1, c)
    fd = spread(phi0, phi1, d)
    for _ in range(_GOLDEN_STEPS):
        left = fc <= fd  # the minimum lies in [a, d]
        a, b = np.where(left, a, c), np.where(left, d, b)
        c_new = b - g * (b - a)
        d_new = a + g * (b - a)
        # Reuse the surviving point; evaluate the new one.
        c, d = np.where(left, c_new, d), np.where(left, c, d_new)
        f_new = spread(phi0, phi1, np.where(left, c, d))
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
    cand = np.stack([np.zeros(shape), (a + b) / 2, np.ones(shape)])
    vals = spread(phi0, phi1, cand)
    best = np.argmin(vals, axis=0)
    return np.take_along_axis(vals, best[None], 0)[0], np.take_along_axis(cand, best[None], 0)[0]


def infeasible_interval(phi0: np.ndarray, phi1: np.ndarray, margin: float = ANGLE_MARGIN):
    """The t-interval where spread(t) <= pi + margin, or None; with the minimum.

    Returns ``(interval or None, min_spread, t_min)``.

    >>> phi = np.array([0.0, 1.0, 2.5, 4.0, 2.0])
    >>> iv, m, t = infeasible_interval(phi, -phi)
    >>> [round(x, 6) for x in iv], round(m, 6), round(t, 6)
    ([0.107301, 0.892699], 0.0, 0.5)
    """
    m, t_min = min_spread(phi0, phi1)
    m, t_min = float(m), float(t_min)
    level = np.pi + margin
    if m > level:
        return None, m, t_min

    def cross(lo: float, hi: float, rising: bool) -> float:
        # spread is monotone on [lo, hi]; find where it crosses `level`.
        for _ in range(_BISECT_STEPS):
            mid = 0.5 * (lo + hi)
            above = spread(phi0, phi1, [mid])[0] > level
            if above != rising:
                lo = mid
            else:
                hi = mid
        return hi if not rising else lo

    lo = 0.0 if spread(phi0, phi1, [0.0])[0] <= level else cross(0.0, t_min, rising=False)
    hi = 1.0 if spread(phi0, phi1, [1.0])[0] <= level else cross(t_min, 1.0, rising=True)
    return (lo, hi), m, t_min


def sufficient_pair(phi0: np.ndarray, phi1: np.ndarray) -> tuple[int, int] | None:
    """A pair (i, j) with phi^0_i - phi^0_j > pi and phi^1_i - phi^1_j > pi, if any.

    Then phibar_i - phibar_j > pi for every t (a convex combination), so the
    zero-turning-number morph is feasible throughout. O(n^2) memory in blocks.
    """
    n = len(phi0)
    for lo in range(0, n, _SHIFT_BLOCK):
        i = np.arange(lo, min(n, lo + _SHIFT_BLOCK))
        ok = ((phi0[i, None] - phi0[None, :]) > np.pi + ANGLE_MARGIN) & (
            (phi1[i, None] - phi1[None, :]) > np.pi + ANGLE_MARGIN)
        hit = np.argwhere(ok)
        if hit.size:
            return int(i[hit[0, 0]]), int(hit[0, 1])
    return None


def _shift_works(phi0, l0, phiq, lq) -> np.ndarray:
    """The angle work (5.6) of every start shift s of the target, in O(n log n).

    With a = l0 / sum l0, b = lq / sum lq, w_j = (a_j + b_{j+s}) / 2 (summing
    to 1) and d_j = psi_{j+s} - phi_j: k = rint(-sum w d / 2 pi) and
    work = sum w (d + 2 pi k)^2 = sum w d^2 + 4 pi k sum w d + 4 pi^2 k^2,
    whose sums are cyclic correlations.
    """
    a, b = l0 / l0.sum(), lq / lq.sum()
    wd = 0.5 * (_correlate(a, phiq) - a @ phi0 + b @ phiq - _correlate(phi0, b))
    wdd = 0.5 * (_correlate(a, phiq ** 2) - 2 * _correlate(a * phi0, phiq) + a @ phi0 ** 2
                 + b @ phiq ** 2 - 2 * _correlate(phi0, b * phiq) + _correlate(phi0 ** 2, b))
    k = np.rint(-wd / (2 * np.pi))
    return wdd + 4 * np.pi * k * wd + 4 * np.pi ** 2 * k ** 2


def zero_alternatives(P0, P1, *, limit: int = 3) -> list[Alternative]:
    """Start shifts (and reversals) of the target that make a tau = 0 morph feasible.

    Every cyclic shift of the target, forwards and reversed, is scored by its
    smallest spread over t; of the feasible ones, the best forward and the best
    reversed come first, then the others, each by increasing angle work; at most
    ``limit`` of them. For tau = 0 the edge angles of a shifted
    target are the rolled ones (no 2 pi wrap), up to a constant that k absorbs.

    Cost: the work of every shift and its spread at t = 1/2 take two passes
    over the n x n shift table (in blocks); the golden-section minimum over t
    (64 passes over n) runs only for shifts that survive the t = 1/2 test
    (a shift whose spread is at most pi there is infeasible), in order of
    increasing work, and stops once ``limit`` feasible ones are found in each
    direction, or after :data:`_MAX_GOLDEN_SHIFTS` of them (then the list may
    miss feasible shifts of larger work). A 10,000-vertex pair takes about a
    second instead of minutes.
    """
    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    n = len(P0)
    phi0 = edge_angles(P0)
    l0 = edge_lengths(P0)
    level = np.pi + ANGLE_MARGIN
    found: list[Alternative] = []
    if limit <= 0:
        return found
    for rev in (False, True):
        Q = P1[::-1] if rev else P1
        phiq = edge_angles(Q)
        lq = edge_lengths(Q)
        works = _shift_works(phi0, l0, phiq, lq)
        mid_ok = np.empty(n, dtype=bool)
        for lo in range(0, n, _SHIFT_BLOCK):
            shifts = np.arange(lo, min(n, lo + _SHIFT_BLOCK))
            mid = phiq[(np.arange(n)[None, :] + shifts[:, None]) % n]
            mid += phi0  # 2 x the angles at t = 1/2
            mid_ok[shifts] = 0.5 * (mid.max(-1) - mid.min(-1)) > level
        candidates = np.flatnonzero(mid_ok)
        candidates = candidates[np.lexsort((candidates, works[candidates]))][:_MAX_GOLDEN_SHIFTS]
        mine = 0
        for lo in range(0, len(candidates), _GOLDEN_BLOCK):
            shifts = candidates[lo:lo + _GOLDEN_BLOCK]
            psi = phiq[(np.arange(n)[None, :] + shifts[:, None]) % n]
            m, _ = min_spread(phi0, psi)
            for d in np.flatnonzero(m > level):
                found.append(Alternative(int(shifts[d]), rev, float(m[d]), float(works[shifts[d]])))
                mine += 1
            if mine >= limit:
                break
    found.sort(key=lambda a: (a.work, a.reversed, a.shift))
    # The best of each direction first (both are useful to know), then by work.
    heads = [next(a for a in found if a.reversed == r) for r in (False, True) if any(a.reversed == r for a in found)]
    heads.sort(key=lambda a: (a.work, a.reversed, a.shift))
    rest = [a for a in found if a not in heads]
    return (heads + rest)[:limit]


def check_pair(P0: ArrayLike, P1: ArrayLike, *, allow_flips: bool = False, alternatives: int = 3) -> Feasibility:
    """Classify a corresponding polygon pair by SPEC 5 and test feasibility.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Corresponding source and target vertices (both regular).
    allow_flips : bool
        Whether the morph would be run with ``--allow-flips``.
    alternatives : int
        How many alternative correspondences to list for an infeasible tau = 0 pair.

    Returns
    -------
    Feasibility

    Examples
    --------
    Equal non-zero turning numbers are always feasible (Theorem 5.1):

    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> r = check_pair(sq, 2 * sq)
    >>> r.case, r.feasible
    ('equal', True)
    """
    setup = prepare(P0, P1, check_turning=False)
    tau0, tau1, n = setup.tau, setup.tau1, setup.n
    if tau0 == tau1 != 0:
        return Feasibility("equal", tau0, tau1, True, True, n=n,
                           reason=f"both turning numbers are {tau0}: the morph is feasible for every t "
                                  f"(Theorem 5.1)")
    if tau0 == tau1 == 0:
        iv, m, t_min = infeasible_interval(setup.phi0, setup.phi1)
        res = Feasibility("zero", 0, 0, True, iv is None, min_spread=m, t_min=t_min, infeasible=iv, n=n)
        if iv is None:
            res.sufficient = sufficient_pair(setup.phi0, setup.phi1)
            res.reason = (f"both turning numbers are 0 and the ideal edge angles spread over more than pi "
                          f"for every t (smallest spread {m:.4f} rad at t = {t_min:.4f}, Theorem A.1)")
            return res
        res.alternatives = zero_alternatives(setup.P0, setup.P1, limit=alternatives) if alternatives else []
        res.reason = (f"both turning numbers are 0 and the ideal edge angles spread over at most pi for t in "
                      f"[{iv[0]:.4f}, {iv[1]:.4f}] (down to {m:.4f} rad at t = {t_min:.4f}), so no closed "
                      f"curve has those angles there (Theorem A.1); another k cannot help (it rotates all "
                      f"angles together)")
        if res.alternatives:
            res.reason += "; another correspondence can: " + res.alternatives[0].describe(n)
        else:
            res.reason += "; no start shift or reversal of the target fixes it"
        return res
    if tau0 * tau1 > 0:
        from .flips import prepare_with_flips

        count = abs(tau1 - tau0)
        try:
            flips = prepare_with_flips(setup.P0, setup.P1).flips
            plan_ok = True
        except RegmorphError as exc:
            flips, plan_ok = (), False
            why = str(exc)
        res = Feasibility("flips", tau0, tau1, False, allow_flips and plan_ok, flips_needed=count,
                          flips=flips, n=n)
        if not plan_ok:
            res.reason = why
        elif allow_flips:
            res.reason = (f"turning numbers {tau0} and {tau1} differ: the morph makes the fewest possible "
                          f"flips, {count}, at vertex "
                          f"{', '.join(str(f.vertex) for f in flips)}")
        else:
            res.reason = (f"turning numbers {tau0} and {tau1} differ, so every morph must pass through "
                          f"{count} cusp{'s' if count > 1 else ''} (Whitney-Graustein); allow_flips=True would "
                          f"make {count} flip{'s' if count > 1 else ''} at vertex "
                          f"{', '.join(str(f.vertex) for f in flips)}")
        return res
    return Feasibility("opposite", tau0, tau1, False, False, n=n,
                       reason=f"turning numbers {tau0} and {tau1} are not of one sign: no regular homotopy "
                              f"exists and flips are guaranteed to close only between turning numbers of "
                              f"one sign (section 8)")
