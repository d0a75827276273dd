"""Sample several closed curves together into corresponding polygons (for blends).

A blend of m curves needs one correspondence shared by all of them: vertex j of
every polygon is the point at the same common parameter u_j. This generalises
:func:`io_svg.sample.sample_pair` from two curves to m, with curve 0 as the
reference: every other curve is reversed when drawn the other way round, and
(with ``align="angle"`` or ``"position"``) its start point is the cyclic shift
that best matches curve 0. The parameters are N uniform values of u plus every
corner of every curve, so each polygon keeps its own corners.

Compound shapes are handled by pairing every input's subpaths with those of
input 0 (:func:`io_svg.pairing.pair_subpaths`); each group of paired subpaths is
sampled together.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from svgpathtools import Path

from morphcore.align import start_shift
from morphcore.errors import InputError, RegmorphError
from morphcore.polygon import turning_numbers

from .pairing import pair_subpaths
from .sample import Curve, _merge, sample_count, uniform_polygon

__all__ = ["MULTI_CORRESPONDENCE_MODES", "SampledGroup", "sample_many", "sample_shapes"]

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
    N = sample_count(samples, align)
    if correspondence not in MULTI_CORRESPONDENCE_MODES:
        raise InputError(f"{correspondence!r} is not a valid correspondence for a blend, must be one of "
                         f"{', '.join(MULTI_CORRESPONDENCE_MODES)}")
    notes: list[str] = []
    curves = [Curve(p) for p in paths]
    n_pre = max(N, 64)
    Q = [uniform_polygon(c, n_pre) for c in curves]
    tau0 = int(turning_numbers(Q[0]))
    rev = [False] * m
    for l in range(1, m):
        if tau0 * int(turning_numbers(Q[l])) < 0:
            curves[l] = Curve(paths[l].reversed())
            Q[l] = uniform_polygon(curves[l], n_pre)
            rev[l] = True
            notes.append(f"{labels[l]} is drawn in the opposite direction to {labels[0]}; reversed it to match")
    offs = [0.0] * m
    if correspondence == "arclength":
        for l in range(1, m):
            offs[l] = start_shift(Q[0], Q[l], align) / n_pre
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
    ku = np.append(knots_u, 1.0)
    kr = [np.append(k, 1.0) for k in knots]
    # Every curve's corners, expressed in the common parameter u.
    corners = [np.interp(np.mod(c.corners() - offs[l], 1.0), kr[l], ku) for l, c in enumerate(curves)]
    uni = np.arange(N) / N
    u = np.concatenate([ku[:-1], *corners, uni])
    prio = np.concatenate([np.zeros(len(ku) - 1), np.ones(sum(len(c) for c in corners)), np.full(N, 2)])
    u = _merge(u, prio.astype(np.int64))
    polys = np.stack([c.points(offs[l] + np.interp(u, ku, kr[l])) for l, c in enumerate(curves)])
    return SampledGroup(polys, u, offs, rev, notes)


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
