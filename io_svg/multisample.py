"""Sample several closed curves together into corresponding polygons (for blends).

A blend of m curves needs one correspondence shared by all of them: vertex j of
every polygon is the point at the same common parameter u_j. This generalises
:func:`io_svg.sample.sample_pair` from two curves to m, with curve 0 as the
reference: every other curve is reversed when drawn the other way round, and
(with ``align="angle"`` or ``"position"``) its start point is the cyclic shift
that best matches curve 0. The parameters are every corner of every curve, N
uniform values of u (``samples``) or a few, and the refinement of
:func:`io_svg.sample.refine`, so each polygon keeps its corners, its turning
number and (by default) stays within the tolerance of its curve.

Compound shapes are handled by pairing every input's subpaths with those of
input 0 (:func:`io_svg.pairing.pair_subpaths`); each group of paired subpaths is
sampled together.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from svgpathtools import Path

from morphcore.align import best_cyclic_shift, best_cyclic_shift_position
from morphcore.errors import InputError, RegmorphError
from morphcore.polygon import edge_angles

from .pairing import pair_subpaths
from .sample import (ALIGN_SAMPLES, Curve, Track, _tolerances, base_samples, initial_parameters, refine,
                     uniform_polygon)

__all__ = ["MULTI_CORRESPONDENCE_MODES", "SampledGroup", "sample_many", "sample_shapes", "sample_curve"]

MULTI_CORRESPONDENCE_MODES = ("arclength", "nodes")


@dataclass
class SampledGroup:
    """Corresponding polygons of m curves: ``polygons`` (m, n, 2), common parameter
    ``s`` (n,), per-curve start ``shifts`` and ``reversed`` flags, ``notes``."""

    polygons: np.ndarray
    s: np.ndarray
    shifts: list
    reversed: list
    notes: list


def sample_many(paths: list[Path], *, samples: int | None = None, correspondence: str = "arclength",
                align: str = "angle", labels: list[str] | None = None) -> SampledGroup:
    """Corresponding polygons for m >= 2 closed paths.

    Parameters
    ----------
    paths : list of svgpathtools.Path
        Closed paths; path 0 is the reference.
    samples : int, optional
        Uniform samples N (default :data:`io_svg.sample.DEFAULT_SAMPLES`).
    correspondence : {"arclength", "nodes"}
    align : {"angle", "position", "none"}
    labels : list of str, optional
        Names of the curves in notes and errors.
    """
    m = len(paths)
    labels = labels or [f"input {l}" for l in range(m)]
    N = base_samples(samples, align)
    if correspondence not in MULTI_CORRESPONDENCE_MODES:
        raise InputError(f"{correspondence!r} is not a valid correspondence for a blend, must be one of "
                         f"{', '.join(MULTI_CORRESPONDENCE_MODES)}")
    notes: list[str] = []
    curves = [Curve(p) for p in paths]
    n_pre = ALIGN_SAMPLES
    tau0 = curves[0].turning.turning_number
    rev = [False] * m
    for l in range(1, m):
        if tau0 * curves[l].turning.turning_number < 0:
            curves[l] = Curve(paths[l].reversed())
            rev[l] = True
            notes.append(f"{labels[l]} is drawn in the opposite direction to {labels[0]}; reversed it to match")
    offs = [0.0] * m
    if correspondence == "arclength":
        Q = [uniform_polygon(c, n_pre) for c in curves]
        phi0 = edge_angles(Q[0])
        for l in range(1, m):
            if align == "angle":
                d, _, _ = best_cyclic_shift(phi0, edge_angles(Q[l]), curves[l].turning.turning_number)
                offs[l] = d / n_pre
            elif align == "position":
                d, _ = best_cyclic_shift_position(Q[0], Q[l])
                offs[l] = d / n_pre
        knots_u = np.array([0.0])
        knots = [np.array([0.0]) for _ in range(m)]
    else:
        segs = [c.m for c in curves]
        if len(set(segs)) != 1:
            l = next(l for l in range(m) if segs[l] != segs[0])
            raise InputError(f"nodes correspondence needs the same number of segments; {labels[0]} has "
                             f"{segs[0]} and {labels[l]} has {segs[l]}. Use --correspondence arclength")
        knots = [c.joint_s for c in curves]
        knots_u = np.mean(knots, axis=0)
    polys, u = _sampled(curves, knots_u, knots, offs, samples, N)
    return SampledGroup(polys, u, offs, rev, notes)


def sample_curve(curve: Curve, *, samples: int | None = None) -> np.ndarray:
    """The polygon of one closed curve, from its own start, as :func:`io_svg.sample.sample_pair`
    samples it (``samples``: a fixed count, else adaptive); what ``regmorph turning`` counts."""
    return _sampled([curve], np.array([0.0]), [np.array([0.0])], [0.0], samples, base_samples(samples, "none"))[0][0]


def _sampled(curves, knots_u, knots, offs, samples, N) -> tuple[np.ndarray, np.ndarray]:
    """Polygons (m, n, 2) of ``curves`` at one common parameter u, and u: ``knots_u`` map
    to each curve's ``knots`` (arc length from its start ``offs``), refined from N samples."""
    ku = np.append(knots_u, 1.0)
    eps = _tolerances(curves, samples, None, None)
    tracks = [Track(c, ku, np.append(knots[l], 1.0), offs[l], eps[l]) for l, c in enumerate(curves)]
    u = refine(tracks, initial_parameters(tracks, N))
    return np.stack([tr.curve.points(tr.s(u)) for tr in tracks]), u


def sample_shapes(shapes, *, samples: int | None = None, correspondence: str = "arclength",
                  align: str = "angle") -> list[SampledGroup]:
    """Pair the subpaths of m shapes with those of shape 0 and sample each group together.

    ``shapes`` are :class:`io_svg.read.Shape` objects; every shape must have a
    partner for each subpath of shape 0 (and no extra subpaths).
    """
    names = [s.source for s in shapes]
    base = shapes[0]
    partner: list[list[int]] = [list(range(len(base.subpaths)))]
    for l in range(1, len(shapes)):
        try:
            pairs = pair_subpaths(base.subpaths, shapes[l].subpaths, unpaired="refuse")
        except RegmorphError as exc:
            raise exc.with_source(names[l])
        order = [0] * len(base.subpaths)
        for i, j in pairs:
            order[i] = j
        partner.append(order)
    groups = []
    compound = len(base.subpaths) > 1
    for i in range(len(base.subpaths)):
        paths = [shapes[l].subpaths[partner[l][i]] for l in range(len(shapes))]
        labels = [f"{names[l]} subpath {partner[l][i]}" if compound else names[l] for l in range(len(shapes))]
        try:
            groups.append(sample_many(paths, samples=samples, correspondence=correspondence, align=align,
                                      labels=labels))
        except RegmorphError as exc:
            raise exc.with_source(names[0])
    return groups
