"""Morphing curves with different turning numbers of the same sign (section 8).

No regular homotopy joins curves with different turning numbers
(Whitney-Graustein): with d = tau1 - tau0 and sigma = sign(d), at least |d|
times some vertex must pass through a cusp, where its turn goes through +-pi
and the turning number steps by sigma. regmorph makes exactly |d| such *flips*,
each once, at its own vertex, chosen by minimal work in external-angle space.

Work. Interpolating external angles theta^0 -> theta^1 costs
W = sum_j w_j (theta^1_j - theta^0_j)^2, with w_j the vertex's average
adjacent unit edge length, averaged over source and target. A flip at vertex j
replaces the target's turn theta^1_j by theta^1_j - 2 pi sigma (the same edge
directions, one turn the other way round), which changes W by

    (theta^1_j - 2 pi sigma - theta^0_j)^2 - (theta^1_j - theta^0_j)^2
        = 4 pi^2 - 4 pi sigma (theta^1_j - theta^0_j).

Where. With evenly spaced vertices (w_j the same) the cheapest flip is where
sigma (theta^1_j - theta^0_j) is largest: where the target turns most against
the source. A sampling that places vertices where the curves need them
(io_svg's adaptive one) has uneven w_j and per-vertex turns that jitter by
the sampling tolerance, and the morph is sensitive to the flip's place (a
flip one vertex away, 0.6 % of the size of the bundled limacon, changes
every middle frame by 1 % of its area). So the places come from the curves,
not from the vertices (:func:`flip_places`): the turn difference, as a mass
at each vertex's arc-length position, smoothed along the curve over
:data:`FLIP_WINDOW` of its length; its |d| highest peaks are the places, the
same (up to the sampling tolerance) however densely the curves are sampled.
:func:`flip_edges` says which edges the places fall in, and io_svg puts a
vertex of both curves there (at the same value of the common parameter) for
every pair whose turning numbers differ; the first flip set F is the
vertices nearest to the places. Only when that
set leaves the closing infeasible at some t are other sets tried, the |d|
vertices with the smallest extra cost first (a partial sort), then in order
of increasing total cost (a best-first walk over the sets that swap a few of
the cheapest vertices for the next ones), at most :data:`MAX_PLANS`. With the replaced turns theta', sum theta' =
2 pi tau0, and the target's edge angles are rebuilt from them,
phi'_0 = atan2(edge 0) + 2 pi k*, phi'_j = phi'_{j-1} + theta'_j (k* of (5.6)).
The frames then come from the same projection (5.1).

When does a flip happen. Every frame's edge j points exactly along
phibar_j(t) = (1-t) phi^0_j + t phi'_j (the closing only changes lengths, and
they stay positive), so the frame's turn at vertex j is phibar_j - phibar_{j-1}
= (1-t) theta^0_j + t theta'_j, reduced to (-pi, pi]. At a flip vertex that
straight line in t leaves (-pi, pi) exactly once, at

    t* = (pi + sigma theta^0_j) / (sigma (theta^0_j - theta'_j))   (a value in (0, 1)),

where the frame has a cusp at vertex j; just before t* the vertex turns by
almost -sigma pi, just after by almost +sigma pi, and the frame's turning
number has stepped by sigma. Every other frame is regular. This is exact, not
an estimate; :func:`observed_flips` finds the same events from frames alone.

Vertex 0 is special only in that its turn does not enter phi'_1..phi'_{n-1};
flipping it leaves phi' as it is (which is why the plain algorithm, and the
angle-length method, always flip at the first vertex).
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass

import numpy as np

from .angles import aligned_angles
from .distinct import distinct
from .errors import InfeasibleError, TurningNumberError
from .ideal import MorphSetup, prepare
from .polygon import arc_places, edge_vectors, external_angles, mean_arc_fractions, nearest_vertices, turning_numbers
from .tolerances import ANGLE_MARGIN, FLIP_FEASIBILITY_SAMPLES, STREAM_VALUES

__all__ = [
    "MAX_PLANS",
    "Flip",
    "vertex_weights",
    "flip_costs",
    "flip_time",
    "max_direction_gap",
    "flipped_angles",
    "prepare_with_flips",
    "observed_flips",
    "describe_flips",
    "FLIP_WINDOW",
    "flip_places",
    "flip_edges",
    "HALF_TIME_MARGIN",
    "off_half",
]

#: Candidate vertex sets tried (cheapest first) when the cheapest is infeasible.
MAX_PLANS = 200
#: Vertices beyond the |d| cheapest that the other candidate sets may use.
_SPARE = 4
#: Standard deviation of the window (a Gaussian, as a fraction of the curves' mean
#: length) over which the turn difference is smoothed to place the flips: several
#: vertices of the default sampling wide, so that the per-vertex jitter averages out.
FLIP_WINDOW = 1 / 128
#: A flip vertex whose cusp would come within this of t = 1/2 is not taken for a place
#: (a frame of every odd frame count; a vertex turning by the same amount the other way
#: on both curves, e.g. a point of two straight runs, has its cusp there exactly).
HALF_TIME_MARGIN = 1e-4
#: Cells of the grid along the curve on which the smoothed turn difference is computed
#: (its peaks are then refined between cells).
_PLACE_GRID = 4096
#: A place within this fraction of an edge's length of one of its ends is that vertex
#: (a vertex put at a place is then the one nearest to it, even once it has moved the
#: place a little: it is a point of the curve, with a turn of its own).
_SNAP = 0.15


@dataclass(frozen=True)
class Flip:
    """One flip of a morph between different turning numbers.

    ``vertex``: the vertex (of the prepared polygons) whose turn passes through
    +-pi; ``t``: the instant of the cusp; ``direction``: +1 when the turning
    number goes up there, -1 when it goes down; ``cost``: its extra work.
    """

    vertex: int
    t: float
    direction: int
    cost: float


def vertex_weights(L0: np.ndarray, L1: np.ndarray) -> np.ndarray:
    """w_j: mean of the two edges at vertex j (j-1 and j), averaged over both curves."""
    return 0.25 * (L0 + np.roll(L0, 1) + L1 + np.roll(L1, 1))


def flip_costs(theta0: np.ndarray, theta1: np.ndarray, w: np.ndarray, sigma: int) -> np.ndarray:
    """Extra work w_j (4 pi^2 - 4 pi sigma (theta^1_j - theta^0_j)) of a flip at each vertex.

    >>> flip_costs(np.zeros(2), np.array([0.0, 3.0]), np.ones(2), 1).round(3).tolist()
    [39.478, 1.779]
    """
    return w * (4 * np.pi**2 - 4 * np.pi * sigma * (theta1 - theta0))


def flip_time(theta0_j: float, theta1p_j: float, sigma: int) -> float:
    """The t at which (1-t) theta0_j + t theta1p_j reaches -sigma pi (the cusp).

    >>> flip_time(0.0, -2 * np.pi, 1)
    0.5
    """
    return float((np.pi + sigma * theta0_j) / (sigma * (theta0_j - theta1p_j)))


def off_half(theta0: np.ndarray, theta1: np.ndarray, sigma: int) -> np.ndarray:
    """True where a flip at a vertex turning by ``theta0`` and ``theta1`` has its cusp at
    least :data:`HALF_TIME_MARGIN` away from t = 1/2 (the cusp is at 1/2 exactly when
    theta0 = -theta1)."""
    t = (np.pi + sigma * theta0) / (sigma * (theta0 - theta1) + 2 * np.pi)
    return np.abs(t - 0.5) >= HALF_TIME_MARGIN


def max_direction_gap(phi: np.ndarray) -> np.ndarray:
    """Largest angular gap between the directions e^{i phi_j}, per row of ``phi``.

    Lengths L > 0 with sum L_j e^{i phi_j} = 0 exist iff this is < pi (no
    closed half-plane holds every direction). Works on ``(..., n)``.

    >>> float(max_direction_gap(np.array([0, np.pi / 2, np.pi, 3 * np.pi / 2])))
    1.5707963267948966
    """
    a = np.sort(np.mod(phi, 2 * np.pi), axis=-1)
    gaps = np.diff(a, axis=-1)
    wrap = a[..., :1] + 2 * np.pi - a[..., -1:]  # from the largest direction round to the smallest
    return np.maximum(gaps.max(axis=-1, initial=0.0), wrap[..., 0])


def flipped_angles(setup: MorphSetup, vertices) -> tuple[np.ndarray, np.ndarray, int]:
    """Target turns with flips at ``vertices``, and the edge angles rebuilt from them.

    Returns ``(theta', phi', k)`` where phi' is aligned to ``setup.phi0`` by k* (5.6).
    """
    sigma = int(np.sign(setup.tau1 - setup.tau))
    theta1 = external_angles(setup.P1)
    theta_p = theta1.copy()
    theta_p[list(vertices)] -= 2 * np.pi * sigma
    E = edge_vectors(setup.P1)
    start = np.arctan2(E[0, 1], E[0, 0])  # principal value of edge 0, as edge_angles does
    run = theta_p.copy()
    run[0] = 0.0  # theta'_0 turns into edge 0: not part of the run from edge 0
    phi_p = start + np.cumsum(run)
    phi_p, k = aligned_angles(setup.phi0, phi_p, 0.5 * (setup.L0 + setup.L1))
    return theta_p, phi_p, k


def _feasible(setup: MorphSetup, phi_p: np.ndarray) -> bool:
    """The closing (5.1) has a strictly positive solution iff the edge directions
    leave no empty closed half-plane: their largest angular gap must stay below
    pi (by ANGLE_MARGIN) at every sampled t. Checked in blocks of times so that
    memory stays bounded whatever n is."""
    times = np.linspace(0.0, 1.0, FLIP_FEASIBILITY_SAMPLES)
    step = max(1, STREAM_VALUES // 8 // max(1, setup.n))
    for lo in range(0, len(times), step):
        t = times[lo:lo + step, None]
        phi = (1 - t) * setup.phi0 + t * phi_p
        if not np.all(max_direction_gap(phi) < np.pi - ANGLE_MARGIN):
            return False
    return True


def flip_places(P0, P1, count: int, sigma: int) -> np.ndarray:
    """Where ``count`` flips of direction ``sigma`` go: mean normalised arc lengths in [0, 1).

    The turn difference sigma (theta^1_j - theta^0_j) of every vertex, placed at the
    vertex's mean arc length and smoothed by a Gaussian of :data:`FLIP_WINDOW` along
    the curve (by FFT on :data:`_PLACE_GRID` cells), has its ``count`` highest peaks
    there (refined by a parabola through each peak's cell and its neighbours; equal
    peaks in order along the curve). A function of the curves: a denser sampling of
    them gives the same places up to the sampling tolerance. Fewer peaks than
    ``count``: as many places as there are peaks.

    >>> s = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    >>> P0 = np.c_[np.cos(s) * (1.5 + np.cos(s)), np.sin(s) * (1.5 + np.cos(s))]
    >>> P1 = np.c_[np.cos(s) * (0.5 + np.cos(s)), np.sin(s) * (0.5 + np.cos(s))]
    >>> flip_places(P0, P1, 1, 1).round(3).tolist()  # half way round, where P1's loop is
    [0.5]
    """
    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    G = _PLACE_GRID
    turn = sigma * (external_angles(P1) - external_angles(P0))
    g = mean_arc_fractions(P0, P1) * G
    lo = np.floor(g).astype(np.int64)
    frac = g - lo
    mass = np.zeros(G)
    np.add.at(mass, lo % G, turn * (1 - frac))  # each vertex's turn shared by its two cells
    np.add.at(mass, (lo + 1) % G, turn * frac)
    f = np.fft.rfftfreq(G)  # cycles per cell
    D = np.fft.irfft(np.fft.rfft(mass) * np.exp(-2 * (np.pi * FLIP_WINDOW * G * f) ** 2), G)
    left, right = np.roll(D, 1), np.roll(D, -1)
    peak = np.flatnonzero((D > left) & (D >= right))
    scale = max(float(np.abs(D).max()), 1e-300)
    peak = peak[np.lexsort((peak, -np.round(D[peak] / scale, 9)))][:count]
    curv = left[peak] - 2 * D[peak] + right[peak]
    step = np.where(curv < 0, 0.5 * (left[peak] - right[peak]) / np.where(curv < 0, curv, -1.0), 0.0)
    return np.mod((peak + np.clip(step, -0.5, 0.5)) / G, 1.0)


def flip_edges(P0, P1) -> tuple[np.ndarray, np.ndarray]:
    """Where the flips of ``P0`` -> ``P1`` go (:func:`flip_places`), as ``(edge, t)``: the
    edges (and the fraction along each) whose inside they fall in, leaving out places
    within :data:`_SNAP` of a vertex (that vertex is the place). Empty when the turning
    numbers agree or differ in sign. A sampler puts a vertex of both curves there
    (io_svg does), so that the flip lands at its place whatever the sampling."""
    P0 = np.asarray(P0, dtype=np.float64)
    P1 = np.asarray(P1, dtype=np.float64)
    tau0, tau1 = int(turning_numbers(P0)), int(turning_numbers(P1))
    if tau0 == tau1 or tau0 * tau1 <= 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0)
    sigma = 1 if tau1 > tau0 else -1
    edge, t = arc_places(P0, P1, flip_places(P0, P1, abs(tau1 - tau0), sigma))
    inside = (t > _SNAP) & (t < 1 - _SNAP)
    return edge[inside], t[inside]


def flip_plans(costs: np.ndarray, count: int, limit: int = MAX_PLANS):
    """Sets of ``count`` distinct vertices by increasing total cost, at most ``limit``.

    The first is the ``count`` cheapest vertices (a partial sort, O(n)). The
    others use the ``count + 4`` cheapest: each leaves out a few of them, and a
    set's cost is the pool's total minus what it leaves out, so walking the
    left-out sets by decreasing cost (best first, from leaving out the dearest)
    yields the sets by increasing cost. Memory and work are O(limit x count).

    >>> [p.tolist() for p in flip_plans(np.array([3.0, 1.0, 2.0, 5.0]), 2, 3)]
    [[1, 2], [0, 1], [0, 2]]
    """
    n = len(costs)
    size = min(n, count + _SPARE)
    pool = np.argpartition(costs, size - 1)[:size] if size < n else np.arange(n)
    pool = pool[np.lexsort((pool, costs[pool]))]  # by cost, ties to the lower index
    c = costs[pool]
    start = tuple(range(count, size))  # leave out the dearest
    heap = [(-float(c[list(start)].sum()), start)]
    seen = {start}
    for _ in range(limit):
        if not heap:
            return
        _, out = heapq.heappop(heap)
        yield np.sort(np.delete(pool, list(out)))
        for i, p in enumerate(out):
            # Leave out a cheaper vertex instead (the set gets no cheaper).
            if p > 0 and p - 1 not in out:
                nxt = tuple(sorted(out[:i] + (p - 1,) + out[i + 1:]))
                if nxt not in seen:
                    seen.add(nxt)
                    heapq.heappush(heap, (-float(c[list(nxt)].sum()), nxt))


def prepare_with_flips(P0, P1) -> MorphSetup:
    """Like :func:`morphcore.ideal.prepare`, allowing different turning numbers of one sign.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Corresponding source and target vertices, both regular.

    Returns
    -------
    MorphSetup
        With ``phi1`` rebuilt from the flipped turns, ``tau`` = tau0, ``tau1``
        the target's, and ``flips`` a tuple of :class:`Flip` sorted by time
        (empty when the turning numbers agree: the setup is then ``prepare``'s).

    Raises
    ------
    TurningNumberError
        If the turning numbers differ and are not both positive or both negative.
    InfeasibleError
        If no choice of flip vertices keeps the closing feasible for every t.

    Examples
    --------
    >>> s = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    >>> P0 = np.c_[np.cos(s) * (1.5 + np.cos(s)), np.sin(s) * (1.5 + np.cos(s))]
    >>> P1 = np.c_[np.cos(s) * (0.5 + np.cos(s)), np.sin(s) * (0.5 + np.cos(s))]
    >>> [f.vertex for f in prepare_with_flips(P0, P1).flips]
    [12]
    """
    setup = prepare(P0, P1, check_turning=False)
    tau0, tau1 = setup.tau, setup.tau1
    if tau0 == tau1:
        return setup
    if tau0 * tau1 <= 0:
        raise TurningNumberError(
            f"source has turning number {tau0} and target {tau1}: flips can join different turning "
            f"numbers only when both are positive or both negative (otherwise the closing of section 8 "
            f"is not guaranteed to exist); redraw one of the shapes"
        )
    sigma = 1 if tau1 > tau0 else -1
    count = abs(tau1 - tau0)
    theta0 = external_angles(setup.P0)
    theta1 = external_angles(setup.P1)
    costs = flip_costs(theta0, theta1, vertex_weights(setup.L0, setup.L1), sigma)
    if count > setup.n:
        raise InfeasibleError(
            f"{count} flips need {count} distinct vertices but the polygons have {setup.n}; "
            f"use more samples"
        )
    places = flip_places(setup.P0, setup.P1, count, sigma)
    placed = distinct(nearest_vertices(*arc_places(setup.P0, setup.P1, places), setup.n))
    good = len(placed) == count and bool(off_half(theta0[placed], theta1[placed], sigma).all())
    plans = [placed] if good else []
    for F in itertools.chain(plans, flip_plans(costs, count)):
        theta_p, phi_p, k = flipped_angles(setup, F)
        if _feasible(setup, phi_p):
            break
    else:
        raise InfeasibleError(
            f"no choice of {count} flip vertices among the {min(setup.n, count + _SPARE)} cheapest keeps "
            f"the closing feasible for every t; try another correspondence or more samples"
        )
    flips = tuple(sorted(
        (Flip(int(j), flip_time(theta0[j], theta_p[j], sigma), sigma, float(costs[j])) for j in F),
        key=lambda f: (f.t, f.vertex),
    ))
    return MorphSetup(
        P0=setup.P0, P1=setup.P1, L0=setup.L0, L1=setup.L1, phi0=setup.phi0, phi1=phi_p, k=k,
        tau=tau0, tau1=tau1, diam0=setup.diam0, diam1=setup.diam1,
        centre0=setup.centre0, centre1=setup.centre1, flips=flips,
    )


def observed_flips(frames: np.ndarray, times) -> list[tuple[float, float, int, int]]:
    """Flips seen in a sequence of frames, without knowing the plan.

    Between consecutive frames, a vertex whose turn jumps by more than pi has
    passed through +-pi (a cusp in between). Returns ``(t_before, t_after,
    vertex, direction)`` for each such jump, ``direction`` being the sign of the
    turning-number step.
    """
    times = np.asarray(times, dtype=np.float64)
    theta = external_angles(np.asarray(frames, dtype=np.float64))
    out = []
    jump = np.diff(theta, axis=0)
    for f, j in zip(*np.nonzero(np.abs(jump) > np.pi)):
        out.append((float(times[f]), float(times[f + 1]), int(j), int(np.sign(jump[f, j]))))
    return out


def describe_flips(setup: MorphSetup) -> list[str]:
    """One sentence per flip, for reports and stderr."""
    lines = []
    for f in setup.flips:
        x, y = setup.P0[f.vertex]
        way = "up" if f.direction > 0 else "down"
        lines.append(
            f"flip at vertex {f.vertex} (source point ({x:.6g}, {y:.6g})) at t = {f.t:.4f}: "
            f"the turn there passes through {'-' if f.direction > 0 else '+'}pi and the turning "
            f"number steps {way} to {setup.tau + f.direction * (1 + sum(g.t < f.t for g in setup.flips))}"
        )
    return lines
