"""Networks of curves: polygons cut by diagonals into faces (section 8, eq. 8.1).

The user joins pairs of corresponding vertices by diagonals. Non-crossing
diagonals cut the polygon into F = D + 1 faces whose dual graph is a tree. The
mesh has M = n + D edges: boundary edge e (vertex e to e + 1) and diagonal d.
The morph solves (8.1) jointly: one length per mesh edge (a diagonal is one
unknown shared by its two faces), closure of every face, and
sum over (face, edge) incidences of L = 1, so a diagonal counts twice
(multiplicity c_e = 2) in the objective and the unit-length constraint.

Angles. Every face has its own cumulative edge angles (unwrapped along the
face, like the edge angles of a polygon). They are defined up to 2 pi per face
and per input, so the faces are tied together on the dual tree: a child face's
target angles get the multiple of 2 pi that makes its copy of the shared
diagonal point exactly opposite to the parent's copy at every t (its ideal
direction is the parent's plus pi, not plus pi plus a fraction of 2 pi); one
global multiple K then minimises the work (5.6) summed over all faces. A
boundary edge's ideal direction must also turn with its neighbours by the
interpolated external angle; when the diagonals sit differently in source and
target this fails (the outer boundary would need a cusp) and the input is
refused.

Newton. In the ratio x_e = L_e / a_e the problem is
minimise sum c_e a_e g(x_e) subject to Q (a x) = b, with Q the (2F+1) x M
matrix of rows sigma cos(phi), sigma sin(phi) per face (sigma = -1 where the
face runs a diagonal backwards) and the multiplicities c; each Newton step
solves the (2F+1) x (2F+1) Schur complement Q diag(a / (c g'')) Q^T. The
iteration itself is the polygons' (:mod:`morphcore.newton`).

Rebuild: every face is integrated from its own edges; the faces are glued
breadth-first on the dual tree by the rigid motion taking the child's copy of
the shared diagonal onto the parent's. The output is the outer boundary.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .certificate import Certificate, certify
from .errors import InputError, NotRegularError, TurningNumberError
from .placement import centre_of_mass, diameter, place
from .ideal import check_times
from .polygon import as_polygon, check_regular, edge_angles, edge_lengths, turning_numbers
from .ladder import ECOS, NEWTON, FrameProblem, climb, fallback_note
from .newton import newton_iterate
from .tolerances import FLAT_FACE_TOL, KKT_TOL, MAX_NEWTON_ITER, NETWORK_CHUNK_VALUES

__all__ = [
    "Network",
    "NetworkPair",
    "NetworkSetup",
    "NetworkClosing",
    "NetworkMorph",
    "build_network",
    "network_pair",
    "prepare_network",
    "network_ideal",
    "constraint_matrix",
    "newton_network",
    "close_network",
    "rebuild_network",
    "morph_network",
]



@dataclass(frozen=True)
class Network:
    """The combinatorics of a polygon with n vertices and D diagonals.

    Attributes
    ----------
    n : int
    diagonals : (D, 2) int array
        Endpoints (i, j) of every diagonal, as given.
    labels : list of str
        A name per diagonal for messages (e.g. ``"a:b"``).
    faces : list of (k,) int arrays
        Vertex cycles of the faces, each in the boundary's direction.
    face_edges : list of (k,) int arrays
        Mesh edge of each face side: e < n boundary edge e, n + d diagonal d.
    face_signs : list of (k,) float arrays
        +1 where the face runs the mesh edge in its reference direction, else -1.
    multiplicity : (M,) float array
        1 for boundary edges, 2 for diagonals.
    order : list of int
        Faces in breadth-first order from the root (face 0).
    parent : list of (parent face, diagonal) or None per face
    """

    n: int
    diagonals: np.ndarray
    labels: list
    faces: list
    face_edges: list
    face_signs: list
    multiplicity: np.ndarray
    order: list
    parent: list

    @property
    def D(self) -> int:
        return len(self.diagonals)

    @property
    def F(self) -> int:
        return len(self.faces)

    @property
    def M(self) -> int:
        return self.n + self.D

    def face_label(self, f: int) -> str:
        """Name of face f for messages: the diagonals bounding it."""
        ds = sorted({int(e) - self.n for e in self.face_edges[f] if e >= self.n})
        return f"the face bounded by diagonal{'s' if len(ds) > 1 else ''} " + ", ".join(self.labels[d] for d in ds)


def _interleaved(a: tuple[int, int], b: tuple[int, int]) -> bool:
    """True when chords a and b of a polygon cross (endpoints strictly interleave)."""
    (i, j), (k, l) = sorted(a), sorted(b)
    return (i < k < j < l) or (k < i < l < j)


def build_network(n: int, diagonals, labels=None) -> Network:
    """Faces and dual tree of an n-gon cut by diagonals, with combinatorial checks.

    Parameters
    ----------
    n : int
        Number of boundary vertices.
    diagonals : sequence of (i, j) vertex index pairs
    labels : sequence of str, optional
        Names of the diagonals for messages (default ``"i:j"``).

    Raises
    ------
    InputError
        An endpoint out of range, a diagonal from a vertex to itself or along a
        boundary edge, a repeated diagonal, two crossing diagonals, or (never for
        non-crossing chords, but checked) faces whose dual graph is not a tree.

    Examples
    --------
    >>> net = build_network(6, [(0, 3)])
    >>> [f.tolist() for f in net.faces]
    [[0, 1, 2, 3], [3, 4, 5, 0]]
    """
    n = int(n)
    diags = [tuple(int(v) for v in d) for d in diagonals]
    labels = list(labels) if labels is not None else [f"{i}:{j}" for i, j in diags]
    if len(labels) != len(diags):
        raise InputError(f"expected one label per diagonal, not {len(labels)} for {len(diags)}")
    seen: dict[tuple[int, int], int] = {}
    for d, (i, j) in enumerate(diags):
        if not (0 <= i < n and 0 <= j < n):
            raise InputError(f"diagonal {labels[d]} has an endpoint outside the polygon's vertices 0..{n - 1}")
        if i == j:
            raise InputError(f"diagonal {labels[d]} joins a point to itself; a diagonal needs two different points")
        if (j - i) % n in (1, n - 1):
            raise InputError(f"diagonal {labels[d]} coincides with a boundary edge; a diagonal must cut across the shape")
        key = (min(i, j), max(i, j))
        if key in seen:
            raise InputError(f"diagonals {labels[seen[key]]} and {labels[d]} are the same; give each diagonal once")
        seen[key] = d
    for d1 in range(len(diags)):
        for d2 in range(d1 + 1, len(diags)):
            if _interleaved(diags[d1], diags[d2]):
                raise InputError(f"diagonals {labels[d1]} and {labels[d2]} cross; diagonals must not cross each other")
    key_of = {(min(i, j), max(i, j)): d for d, (i, j) in enumerate(diags)}
    faces = [list(range(n))]
    for i, j in diags:
        for f, cyc in enumerate(faces):
            if i in cyc and j in cyc:
                pi, pj = sorted((cyc.index(i), cyc.index(j)))
                faces[f] = cyc[pi:pj + 1]
                faces.append(cyc[pj:] + cyc[:pi + 1])
                break
        else:  # pragma: no cover - impossible for non-crossing chords
            raise InputError(f"diagonal {i}:{j} does not lie in one face")
    face_edges, face_signs = [], []
    where: list[list[int]] = [[] for _ in diags]
    for f, cyc in enumerate(faces):
        es, ss = [], []
        for r, u in enumerate(cyc):
            v = cyc[(r + 1) % len(cyc)]
            if v == (u + 1) % n:
                es.append(u)  # boundary edge u, run forwards
                ss.append(1.0)
            else:
                d = key_of[(min(u, v), max(u, v))]
                es.append(n + d)
                ss.append(1.0 if (u, v) == diags[d] else -1.0)
                where[d].append(f)
        face_edges.append(np.array(es, dtype=np.int64))
        face_signs.append(np.array(ss))
    # Root the dual tree at the face holding boundary edge 0 and walk it breadth first.
    root = next(f for f, es in enumerate(face_edges) if 0 in es)
    parent: list = [None] * len(faces)
    order = [root]
    visited = {root}
    queue = deque([root])
    while queue:
        f = queue.popleft()
        for d, fs in enumerate(where):
            if f in fs:
                g = fs[0] if fs[1] == f else fs[1]
                if g not in visited:
                    visited.add(g)
                    parent[g] = (f, d)
                    order.append(g)
                    queue.append(g)
    if len(visited) != len(faces) or any(len(fs) != 2 for fs in where):  # pragma: no cover
        raise InputError("the diagonals do not cut the shape into faces whose dual graph is a tree")
    # Reference direction of diagonal d: as run by its parent-side face.
    for g, link in enumerate(parent):
        if link is None:
            continue
        f, d = link
        pos_f = int(np.flatnonzero(face_edges[f] == n + d)[0])
        if face_signs[f][pos_f] < 0:  # flip diagonal d's reference so the parent runs it forwards
            for h in (f, g):
                face_signs[h][face_edges[h] == n + d] *= -1.0
    mult = np.concatenate([np.ones(n), np.full(len(diags), 2.0)])
    return Network(n, np.array(diags, dtype=np.int64).reshape(-1, 2), labels,
                   [np.array(c, dtype=np.int64) for c in faces], face_edges, face_signs, mult, order, parent)


@dataclass(frozen=True)
class NetworkSetup:
    """The t-independent data of a source/target pair cut by diagonals.

    ``a0``, ``a1`` (M,) ideal unit lengths (sum of c_e a_e = 1); ``phi0``,
    ``phi1`` (M,) edge angles in each edge's reference direction, ``phi1``
    tied to ``phi0`` as the module doc describes; ``face_k`` the 2 pi multiple
    added to each face's target angles.
    """

    network: Network
    P0: np.ndarray
    P1: np.ndarray
    a0: np.ndarray
    a1: np.ndarray
    phi0: np.ndarray
    phi1: np.ndarray
    face_k: np.ndarray
    tau: int
    face_tau: np.ndarray
    diam0: float
    diam1: float
    centre0: np.ndarray
    centre1: np.ndarray


def _segments_cross(p, q, r, s) -> np.ndarray:
    """Proper crossings of segments p-q with r-s (arrays (..., 2)); touching is not crossing."""
    def orient(a, b, c):
        return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
    d1, d2 = orient(p, q, r), orient(p, q, s)
    d3, d4 = orient(r, s, p), orient(r, s, q)
    return (d1 * d2 < 0) & (d3 * d4 < 0)


def _check_geometry(net: Network, P: np.ndarray, name: str) -> None:
    """Diagonals must not cross each other or the boundary in the drawing."""
    n = net.n
    idx = np.arange(n)
    for d, (i, j) in enumerate(net.diagonals):
        others = (idx != i) & (idx != j) & ((idx + 1) % n != i) & ((idx + 1) % n != j)
        e = idx[others]
        hit = _segments_cross(P[i], P[j], P[e], P[(e + 1) % n])
        if np.any(hit):
            v = int(e[np.argmax(hit)])
            raise InputError(
                f"diagonal {net.labels[d]} crosses the boundary of the {name} (edge from vertex {v}); "
                f"a diagonal must run inside the shape"
            )
        for d2 in range(d + 1, net.D):
            k, l = net.diagonals[d2]
            if len({int(i), int(j), int(k), int(l)}) == 4 and _segments_cross(P[i], P[j], P[k], P[l]):
                raise InputError(f"diagonals {net.labels[d]} and {net.labels[d2]} cross in the {name}; "
                                 f"diagonals must not cross each other")


@dataclass(frozen=True)
class NetworkPair:
    """A source/target pair checked once for the networks (sets of diagonals) tried on it:
    what :func:`prepare_network` checks and computes of the two polygons alone (both
    regular with one turning number ``tau``; their edge angles, diameters and centres)."""

    P0: np.ndarray
    P1: np.ndarray
    tau: int
    raw0: np.ndarray
    raw1: np.ndarray
    diam0: float
    diam1: float
    centre0: np.ndarray
    centre1: np.ndarray


def network_pair(P0, P1, *, names=("source", "target")) -> NetworkPair:
    """Check a source/target pair for :func:`prepare_network` (the checks that do not
    depend on the diagonals), once for any number of networks on it.

    Raises
    ------
    InputError, NotRegularError, TurningNumberError, LimitError
        Not (n, 2) arrays of one shape, a polygon that is not regular, or turning
        numbers that differ.
    """
    P0 = as_polygon(P0, names[0])
    P1 = as_polygon(P1, names[1])
    if P0.shape != P1.shape:
        raise InputError(f"{names[0]} and {names[1]} need the same number of vertices, not {len(P0)} and {len(P1)}")
    check_regular(P0, names[0])
    check_regular(P1, names[1])
    tau0, tau1 = int(turning_numbers(P0)), int(turning_numbers(P1))
    if tau0 != tau1:
        raise TurningNumberError(f"{names[0]} has turning number {tau0} and {names[1]} {tau1}: no regular "
                                 f"homotopy joins curves with different turning numbers (Whitney-Graustein)")
    return NetworkPair(P0, P1, tau0, edge_angles(P0), edge_angles(P1), float(diameter(P0)), float(diameter(P1)),
                       centre_of_mass(P0), centre_of_mass(P1))


def prepare_network(P0, P1, diagonals, labels=None, *, names=("source", "target"),
                    pair: NetworkPair | None = None) -> NetworkSetup:
    """Validate a source/target pair with diagonals and compute t-independent data.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Corresponding regular polygons with one turning number.
    diagonals : sequence of (i, j)
        Vertex index pairs (the same vertices in both polygons).
    labels : sequence of str, optional
        Names of the diagonals in messages.
    pair : NetworkPair, optional
        :func:`network_pair` of the polygons, when already checked (a search trying many
        diagonal sets on one pair): their checks are not repeated, and P0, P1 are
        ``pair``'s. The result is the same.

    Raises
    ------
    InputError, NotRegularError, TurningNumberError
        See :func:`network_pair` and :func:`build_network`; besides: crossing in the
        drawing, a face with a cusp (a diagonal along an edge), faces with different or
        zero turning numbers, or diagonals sitting differently in source and target.
    """
    if pair is None:
        pair = network_pair(P0, P1, names=names)
    P0, P1, tau0 = pair.P0, pair.P1, pair.tau
    net = build_network(len(P0), diagonals, labels)
    n, F = net.n, net.F
    _check_geometry(net, P0, names[0])
    _check_geometry(net, P1, names[1])
    # Edge vectors of every mesh edge in its reference direction.
    lens = []
    face_phi = [[None, None] for _ in range(F)]
    face_tau = np.zeros(F, dtype=np.int64)
    for m, P in enumerate((P0, P1)):
        ends = np.concatenate([np.column_stack([np.arange(n), (np.arange(n) + 1) % n]), net.diagonals])
        vec = P[ends[:, 1]] - P[ends[:, 0]]
        lens.append(np.hypot(vec[:, 0], vec[:, 1]))
        for f in range(F):
            Pf = P[net.faces[f]]
            size = float(np.ptp(Pf, axis=0).max())
            # Flat: every point of the face on one line (second singular value ~ 0).
            if np.linalg.svd(Pf - Pf.mean(axis=0), compute_uv=False)[1] <= FLAT_FACE_TOL * size:
                ds = sorted({int(e) - n for e in net.face_edges[f] if e >= n})
                which = ", ".join(net.labels[d] for d in ds)
                raise InputError(f"diagonal{'s' if len(ds) > 1 else ''} {which} run{'' if len(ds) > 1 else 's'} "
                                 f"along the boundary of the {names[m]} (the face between them is flat); a "
                                 f"diagonal must cut across the shape, not coincide with boundary edges")
            try:
                check_regular(Pf, f"{net.face_label(f)} in the {names[m]}")
            except NotRegularError as exc:
                raise NotRegularError(exc.message + "; move the diagonal off the boundary's direction") from None
            tf = int(turning_numbers(Pf))
            if m == 0:
                face_tau[f] = tf
            elif tf != face_tau[f]:
                raise TurningNumberError(
                    f"{net.face_label(f)} has turning number {face_tau[f]} in the {names[0]} and {tf} in the "
                    f"{names[1]}: the diagonals must cut both shapes into matching faces")
            if tf == 0:
                raise TurningNumberError(f"{net.face_label(f)} has turning number 0 in the {names[m]}; every "
                                         f"face must be a loop (a diagonal outside the shape?)")
            face_phi[f][m] = edge_angles(Pf)
    w = 0.5 * (lens[0] / lens[0].sum() + lens[1] / lens[1].sum())
    # Tie each face's 2 pi multiple to its parent's through the shared diagonal:
    # alpha_B^m - alpha_A^m is pi mod 2 pi; make it the same real number for m = 0, 1.
    k = np.zeros(F, dtype=np.int64)
    for g in net.order[1:]:
        f, d = net.parent[g]
        pa = int(np.flatnonzero(net.face_edges[f] == n + d)[0])
        pb = int(np.flatnonzero(net.face_edges[g] == n + d)[0])
        off0 = face_phi[g][0][pb] - face_phi[f][0][pa]
        off1 = face_phi[g][1][pb] - (face_phi[f][1][pa] + 2 * np.pi * k[f])
        k[g] = int(np.rint((off0 - off1) / (2 * np.pi)))
    # One global multiple K minimising the work (5.6) over every face's edges.
    num = den = 0.0
    for f in range(F):
        wf = w[net.face_edges[f]]
        num += float(np.dot(wf, face_phi[f][0] - face_phi[f][1] - 2 * np.pi * k[f]))
        den += float(wf.sum())
    k += int(np.round(num / (2 * np.pi * den)))
    # Boundary consistency: along the outer boundary, consecutive edges (maybe in
    # different faces) must turn by the interpolated external angle, i.e. each
    # boundary edge's face angle minus its raw boundary angle changes by the same
    # multiple of 2 pi from source to target.
    raw = (pair.raw0, pair.raw1)
    phi0 = np.empty(net.M)
    phi1 = np.empty(net.M)
    delta = np.empty(n, dtype=np.int64)
    for f in range(F):
        es, ss = net.face_edges[f], net.face_signs[f]
        p0 = face_phi[f][0]
        p1 = face_phi[f][1] + 2 * np.pi * k[f]
        b = es < n
        c0 = np.rint((p0[b] - raw[0][es[b]]) / (2 * np.pi))
        c1 = np.rint((p1[b] - raw[1][es[b]]) / (2 * np.pi))
        delta[es[b]] = (c1 - c0).astype(np.int64)
        phi0[es[b]] = p0[b]
        phi1[es[b]] = p1[b]
        fwd = (~b) & (ss > 0)  # diagonals take the angles of the face running them forwards
        phi0[es[fwd]] = p0[fwd]
        phi1[es[fwd]] = p1[fwd]
    bad = np.flatnonzero(delta != np.roll(delta, 1))
    if bad.size:
        v = int(bad[0])
        at = [net.labels[d] for d, (i, j) in enumerate(net.diagonals) if v in (i, j)]
        raise InputError(
            f"the diagonals{' at vertex ' + str(v) + ' (' + ', '.join(at) + ')' if at else ''} sit differently "
            f"in the {names[0]} and the {names[1]}: the outer boundary would have to pass through a cusp "
            f"there; check that every diagonal runs inside both shapes"
        )
    a0 = lens[0] / np.dot(net.multiplicity, lens[0])
    a1 = lens[1] / np.dot(net.multiplicity, lens[1])
    return NetworkSetup(net, P0, P1, a0, a1, phi0, phi1, k, tau0, face_tau,
                        pair.diam0, pair.diam1, pair.centre0, pair.centre1)


def network_ideal(setup: NetworkSetup, times) -> tuple[np.ndarray, np.ndarray]:
    """Ideal lengths a (T, M) (sum c a = 1) and angles phi (T, M) at ``times``."""
    t = np.asarray(times, dtype=np.float64)[:, None]
    a = (1 - t) * setup.a0 + t * setup.a1
    a /= (a @ setup.network.multiplicity)[:, None]
    return a, (1 - t) * setup.phi0 + t * setup.phi1


def constraint_matrix(net: Network, phi: np.ndarray) -> np.ndarray:
    """The (T, 2F+1, M) matrix Q of (8.1c)-(8.1d) in the ratio variables.

    Rows 2f, 2f+1: sigma cos(phi_e), sigma sin(phi_e) for the edges of face f;
    last row: the multiplicities c_e.
    """
    T, M = phi.shape
    F = net.F
    Q = np.zeros((T, 2 * F + 1, M))
    c, s = np.cos(phi), np.sin(phi)
    for f in range(F):
        es, ss = net.face_edges[f], net.face_signs[f]
        Q[:, 2 * f, es] = ss * c[:, es]
        Q[:, 2 * f + 1, es] = ss * s[:, es]
    Q[:, 2 * F, :] = net.multiplicity
    return Q


@dataclass(frozen=True)
class NetworkClosing:
    """Solution of a batch of joint closing problems (8.1): lengths (T, M),
    iterations (T,), relative KKT residual (T,), multipliers (T, 2F+1), the
    fallback ladder's ``rungs`` (T,) and ``fallback`` records (:mod:`morphcore.ladder`)."""

    lengths: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    multipliers: np.ndarray
    rungs: np.ndarray | None = None
    fallback: tuple = ()


class _NetworkProblem:
    """The KKT system of (8.1) for :func:`morphcore.newton.newton_iterate`.

    rho = c g'(x) + Q^T v, primal Q (a x) - b; each step solves the R x R
    Schur complement S = Q diag(a / (c g''(x))) Q^T, R = 2F + 1.
    """

    def __init__(self, a: np.ndarray, Q: np.ndarray, c: np.ndarray) -> None:
        self.a, self.Q, self.c = a, Q, c

    def kkt(self, x, v):
        a, Q = self.a, self.Q
        self.rho = self.c * (x - 0.5 - 0.5 / (x * x)) + np.einsum("trm,tr->tm", Q, v)
        rp = np.einsum("trm,tm->tr", Q, a * x)
        rp[:, -1] -= 1.0
        self.rp = rp
        dual = np.sqrt(np.einsum("tm,tm->t", a, self.rho * self.rho))
        primal = np.sqrt(np.einsum("tr,tr->t", rp, rp))
        rel = np.maximum(dual / (1.0 + np.abs(v).sum(axis=1)), primal)
        return rel, np.hypot(dual, primal)

    def direction(self, x, v):
        Q = self.Q
        cg = self.c * (1.0 + 1.0 / x ** 3)  # c g''(x)
        h = self.a / cg
        S = np.einsum("trm,tm,tsm->trs", Q, h, Q)
        rhs = self.rp - np.einsum("trm,tm->tr", Q, h * self.rho)
        dv = np.linalg.solve(S, rhs[:, :, None])[:, :, 0]
        return -(self.rho + np.einsum("trm,tr->tm", Q, dv)) / cg, dv


def newton_network(a: np.ndarray, Q: np.ndarray, c: np.ndarray, *, tol: float = KKT_TOL,
                   max_iter: int = MAX_NEWTON_ITER, times=None) -> NetworkClosing:
    """Joint infeasible-start Newton on (8.1) for a batch of frames.

    ``a`` (T, M) ideal lengths with sum c a = 1; ``Q`` (T, R, M) from
    :func:`constraint_matrix`; ``c`` (M,) multiplicities. The iteration is
    :func:`morphcore.newton.newton_iterate`, the polygons' own; frames it
    leaves unconverged after ``max_iter`` iterations climb the fallback ladder
    (:func:`morphcore.ladder.climb`: Newton on the dual, then ECOS), and
    ``times`` only serve its messages. Raises :class:`SolverError` naming a
    frame no rung closes.
    """
    T, M = a.shape
    x, v, iters, rel = newton_iterate(_NetworkProblem(a, Q, c), np.ones((T, M)), np.zeros((T, Q.shape[1])),
                                      tol=tol, max_iter=max_iter)
    L = a * x
    rungs = np.full(T, NEWTON, dtype=np.int8)
    fallback = climb(lambda f: FrameProblem(a[f], Q[f], c), L, rel, iters, rungs, times, multipliers=v,
                     tol=tol, what="network closing solver")
    return NetworkClosing(L, iters, rel, v, rungs, tuple(fallback))


def close_network(setup: NetworkSetup, times, *, solver: str = "newton",
                  max_iter: int = MAX_NEWTON_ITER) -> NetworkClosing:
    """Solve (8.1) at ``times`` in chunks (every frame through the fallback ladder,
    or by ECOS alone with ``solver="ecos"``); the angles are :func:`network_ideal`'s."""
    times = np.asarray(times, dtype=np.float64)
    a, phi = network_ideal(setup, times)
    net = setup.network
    T = len(times)
    R = 2 * net.F + 1
    L = np.empty_like(a)
    iters = np.zeros(T, dtype=np.int64)
    resid = np.zeros(T)
    mult = np.zeros((T, R))
    rungs = np.full(T, ECOS, dtype=np.int8)
    fallback = []
    if solver == "newton":
        step = max(1, NETWORK_CHUNK_VALUES // (R * net.M))
        for lo in range(0, T, step):
            hi = min(T, lo + step)
            res = newton_network(a[lo:hi], constraint_matrix(net, phi[lo:hi]), net.multiplicity,
                                 max_iter=max_iter, times=times[lo:hi])
            L[lo:hi] = res.lengths
            iters[lo:hi] = res.iterations
            resid[lo:hi] = res.residual
            mult[lo:hi] = res.multipliers
            rungs[lo:hi] = res.rungs
            fallback += res.fallback
    elif solver == "ecos":
        from .network_reference import ecos_network_close  # cvxpy is imported only there

        Q = constraint_matrix(net, phi)
        for f in range(T):
            L[f] = ecos_network_close(a[f], Q[f], net.multiplicity)
    else:
        raise InputError(f"{solver!r} is not a valid solver, must be one of 'newton', 'ecos'")
    return NetworkClosing(L, iters, resid, mult, rungs, tuple(fallback))


def rebuild_network(net: Network, L: np.ndarray, phi: np.ndarray):
    """Glue the faces breadth-first into the outer boundary.

    Returns ``(outer (T, n, 2), closure (T,), glue (T,))``: the outer boundary's
    vertices (unit scale), the largest closure gap of any face relative to the
    outer perimeter, and the largest rotation (radians) a gluing rigid motion
    needed (zero up to rounding: all faces share one angle frame).
    """
    T = L.shape[0]
    n = net.n
    V = L[..., None] * np.stack([np.cos(phi), np.sin(phi)], axis=-1)  # (T, M, 2)
    pos = np.full((T, n, 2), np.nan)
    done = np.zeros(n, dtype=bool)
    closure = np.zeros(T)
    glue = np.zeros(T)
    perimeter = L[:, :n].sum(axis=1)
    for f in net.order:
        cyc, es, ss = net.faces[f], net.face_edges[f], net.face_signs[f]
        steps = ss[None, :, None] * V[:, es]
        local = np.zeros((T, len(cyc), 2))
        np.cumsum(steps[:, :-1], axis=1, out=local[:, 1:])
        gap = local[:, -1] + steps[:, -1]
        closure = np.maximum(closure, np.hypot(gap[:, 0], gap[:, 1]) / perimeter)
        link = net.parent[f]
        if link is not None:
            _, d = link
            i, j = net.diagonals[d]
            ri, rj = int(np.flatnonzero(cyc == i)[0]), int(np.flatnonzero(cyc == j)[0])
            lv = local[:, rj] - local[:, ri]
            gv = pos[:, j] - pos[:, i]
            rot = np.arctan2(gv[:, 1], gv[:, 0]) - np.arctan2(lv[:, 1], lv[:, 0])
            rot = np.mod(rot + np.pi, 2 * np.pi) - np.pi  # the rotation, in (-pi, pi]
            glue = np.maximum(glue, np.abs(rot))
            cr, sr = np.cos(rot)[:, None], np.sin(rot)[:, None]
            rx = cr * local[..., 0] - sr * local[..., 1]
            ry = sr * local[..., 0] + cr * local[..., 1]
            local = np.stack([rx, ry], axis=-1)
            local += (pos[:, i] - local[:, ri])[:, None, :]
        new = ~done[cyc]
        pos[:, cyc[new]] = local[:, new]
        done[cyc] = True
    return pos, closure, glue


@dataclass(frozen=True)
class NetworkMorph:
    """Result of :func:`morph_network`.

    ``frames`` (T, n, 2) outer boundaries; ``certificates`` of the outer
    boundary; ``diagonals`` (D, 2) vertex indices (draw them between frame
    vertices); ``iterations`` (T,); ``glue`` (T,) largest gluing rotation;
    ``rungs`` (T,) and ``fallback``: how the fallback ladder closed each frame
    (:mod:`morphcore.ladder`), with a note in ``notes`` when ECOS closed some.
    """

    frames: np.ndarray
    times: np.ndarray
    certificates: Certificate
    iterations: np.ndarray
    diagonals: np.ndarray
    setup: NetworkSetup
    glue: np.ndarray
    solver: str
    notes: list = field(default_factory=list)
    rungs: np.ndarray | None = None
    fallback: tuple = ()


def morph_network(P0: ArrayLike | None, P1: ArrayLike | None, diagonals: Sequence[tuple[int, int]] | None,
                  times: ArrayLike, *, labels: Sequence[str] | None = None, solver: str = "newton",
                  setup: NetworkSetup | None = None, max_iter: int = MAX_NEWTON_ITER) -> NetworkMorph:
    """Regular homotopy of a polygon cut by diagonals (8.1), evaluated at ``times``.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Corresponding regular polygons, one turning number.
    diagonals : sequence of (i, j)
        Vertex index pairs; see :func:`build_network`.
    times : array_like of floats in [0, 1]
    labels : sequence of str, optional
        Names of the diagonals for messages.
    solver : {"newton", "ecos"}
    setup : NetworkSetup, optional
        From :func:`prepare_network` (then P0, P1, diagonals are ignored).
    max_iter : int
        Newton iterations before a frame climbs to the next rung of the
        fallback ladder (:mod:`morphcore.ladder`).

    Returns
    -------
    NetworkMorph

    Examples
    --------
    >>> import numpy as np
    >>> hexa = np.array([[np.cos(a), np.sin(a)] for a in np.arange(6) * np.pi / 3])
    >>> m = morph_network(hexa, 2 * hexa, [(0, 3)], [0, 0.5, 1])
    >>> bool(m.certificates.all_regular), np.allclose(m.frames[2], 2 * hexa)
    (True, True)
    """
    if setup is None:
        setup = prepare_network(P0, P1, diagonals, labels)
    times = check_times(times)
    net = setup.network
    res = close_network(setup, times, solver=solver, max_iter=max_iter)
    unit, closure, glue = rebuild_network(net, res.lengths, network_ideal(setup, times)[1])
    diam = (1 - times) * setup.diam0 + times * setup.diam1
    centre = (1 - times)[:, None] * setup.centre0 + times[:, None] * setup.centre1
    frames = place(unit, diam, centre)
    cert = certify(frames, setup.tau, closure=closure * edge_lengths(frames).sum(axis=-1))
    return NetworkMorph(frames, times, cert, res.iterations, net.diagonals, setup, glue, solver,
                        fallback_note(res.fallback), res.rungs, res.fallback)
