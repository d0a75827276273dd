"""A vertex of both curves where each flip goes (``--allow-flips``, morphcore.flips).

The morph between different turning numbers flips at vertices, and it is
sensitive to where: on the bundled limacon a flip one default-sampling vertex
away (0.6 % of the drawing's size) changes every middle frame by 1 % of its
area. :func:`morphcore.flips.flip_places` places the flips by the curves (the
smoothed turn difference), and this module puts a vertex there on both curves,
at the same value of the common parameter, so that the flip lands at the same
place at every sampling. The new vertices are points of the curves (not of the
polygons' edges, whose turn there would be zero and put the flip's cusp at
exactly t = 1/2, a frame time of every odd --frames count).

For the arc-length and nodes correspondences (whose maps from the common
parameter to each curve's arc length are known here); with anchors the flip
stays at the vertex nearest to its place.
"""

from __future__ import annotations

import numpy as np

from morphcore.flips import flip_edges, off_half
from morphcore.polygon import external_angles, turning_numbers

from .sample import Curve

__all__ = ["with_flip_vertices"]


def with_flip_vertices(path0, path1, smp, correspondence: str):
    """``(P0, P1, s)`` of the Sampled ``smp`` (of ``path0`` and ``path1``), with a vertex
    where each flip goes when the turning numbers differ; ``smp``'s own arrays otherwise."""
    P0, P1, u = smp.P0, smp.P1, smp.s
    if correspondence not in ("arclength", "nodes"):
        return P0, P1, u
    edge, t = flip_edges(P0, P1)
    if edge.size == 0:
        return P0, P1, u
    order = np.lexsort((t, edge))  # along the curve: np.insert's positions below
    edge, t = edge[order], t[order]
    c0 = Curve(path0)
    c1 = Curve(path1.reversed() if smp.reversed else path1)
    n = len(P0)
    u_next = np.where(edge + 1 < n, u[(edge + 1) % n], 1.0)
    new_u = u[edge] + t * (u_next - u[edge])
    if correspondence == "arclength":
        s0, s1 = new_u, new_u + smp.shift
    else:  # nodes: segment joint i <-> joint i, linear in u between (io_svg.sample)
        ku = np.append((c0.joint_s + c1.joint_s) / 2, 1.0)
        s0 = np.interp(new_u, ku, np.append(c0.joint_s, 1.0))
        s1 = np.interp(new_u, ku, np.append(c1.joint_s, 1.0))
    at = edge + 1
    new0, new1 = c0.points(s0), c1.points(s1)
    Q0, Q1 = np.insert(P0, at, new0, axis=0), np.insert(P1, at, new1, axis=0)
    # A vertex whose flip would have its cusp at t = 1/2 (a point of straight runs of both
    # curves) is left out: the flip then goes to the nearest vertex there is.
    taus = (turning_numbers(P0), turning_numbers(P1))
    sigma = 1 if taus[1] > taus[0] else -1
    here = at + np.arange(len(at))  # the new vertices' indices in Q0, Q1
    keep = off_half(external_angles(Q0)[here], external_angles(Q1)[here], sigma)
    if not keep.all():
        at, new0, new1, new_u = at[keep], new0[keep], new1[keep], new_u[keep]
        Q0, Q1 = np.insert(P0, at, new0, axis=0), np.insert(P1, at, new1, axis=0)
    if (turning_numbers(Q0), turning_numbers(Q1)) != taus:
        return P0, P1, u  # pragma: no cover - a point of the curve between two close samples
    return Q0, Q1, np.insert(u, at, new_u)
