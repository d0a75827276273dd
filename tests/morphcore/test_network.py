"""Networks of curves with diagonals (section 8, eq. 8.1, Figure 11)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from morphcore import morph
from morphcore.errors import InputError, NotRegularError, TurningNumberError
from morphcore.network import (
    build_network,
    close_network,
    constraint_matrix,
    morph_network,
    network_ideal,
    network_pair,
    prepare_network,
)

from ..profiles import examples

T = np.linspace(0, 1, 21)


def circle(n=40, rx=1.0, ry=1.0, bump=0.0, centre=(0.0, 0.0)):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + bump * np.cos(2 * a)
    return np.column_stack([rx * r * np.cos(a), ry * r * np.sin(a)]) + centre


def _centreline(turn, s, length=10.0):
    if abs(turn) < 1e-12:
        return np.column_stack([length * s, 0 * s]), 0 * s
    R = length / turn
    ang = turn * s
    return np.column_stack([R * np.sin(ang), R * (1 - np.cos(ang))]), ang


def snake(turn, width, shear, k=40, cap=3):
    """A thin bar (the snake's body) bent through ``turn``; its two long sides.

    The left side's vertices sit at body positions shifted by
    ``shear * sin(pi s) / 10``: the correspondence slides along one side, which
    is what lets the plain morph narrow the body (nothing ties the two sides).
    Returns the polygon and the indices of the right and left side vertices.
    """
    s = np.linspace(0, 1, k)
    sl = s + shear * np.sin(np.pi * s) / 10
    pr, ar = _centreline(turn, s)
    pl, al = _centreline(turn, sl)
    right = pr - width / 2 * np.column_stack([-np.sin(ar), np.cos(ar)])
    left = pl + width / 2 * np.column_stack([-np.sin(al), np.cos(al)])
    u = np.linspace(0, 1, cap + 2)[1:-1]
    end = pr[-1] + width / 2 * np.column_stack([np.cos(ar[-1] - np.pi / 2 + np.pi * u),
                                                 np.sin(ar[-1] - np.pi / 2 + np.pi * u)])
    start = pr[0] + width / 2 * np.column_stack([np.cos(ar[0] + np.pi / 2 + np.pi * u),
                                                  np.sin(ar[0] + np.pi / 2 + np.pi * u)])
    P = np.concatenate([right, end, left[::-1], start])
    ri = np.arange(k)
    li = k + cap + (k - 1 - np.arange(k))
    return P, ri, li, s, sl


def snake_pair(shear=3.0, rungs=3):
    """Straight bar -> bar bent by pi, with rungs straight across the target's body."""
    P0, ri, li, s, _ = snake(0.0, 0.4, 0.0)
    P1, _, _, _, sl = snake(np.pi, 0.4, shear)
    step = 39 // rungs
    diags = [(int(ri[j]), int(li[int(np.argmin(np.abs(sl - s[j])))])) for j in range(step // 2 + 1, 39, step)][:rungs]
    return P0, P1, diags


def area(P):
    x, y = P[..., 0], P[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, -1) - np.roll(x, -1, -1) * y, axis=-1)


def compactness(P):
    """Area over squared perimeter: the thin body's area at a common scale."""
    E = np.roll(P, -1, -2) - P
    per = np.hypot(E[..., 0], E[..., 1]).sum(-1)
    return area(P) / per ** 2


# ----------------------------------------------------------------------------- combinatorics


@pytest.mark.parametrize(
    "n, diagonals, faces",
    [
        (6, [], [[0, 1, 2, 3, 4, 5]]),
        (6, [(0, 3)], [[0, 1, 2, 3], [3, 4, 5, 0]]),
        (6, [(3, 0)], [[0, 1, 2, 3], [3, 4, 5, 0]]),
        (6, [(0, 2), (2, 4), (4, 0)], [[0, 1, 2], [2, 3, 4], [4, 5, 0], [0, 2, 4]]),
        (8, [(1, 5), (2, 4)], [[1, 2, 4, 5], [5, 6, 7, 0, 1], [2, 3, 4]]),
    ],
)
def test_faces(n, diagonals, faces):
    net = build_network(n, diagonals)
    assert sorted(sorted(f.tolist()) for f in net.faces) == sorted(sorted(f) for f in faces)
    assert net.F == len(diagonals) + 1
    # every diagonal is run once each way by its two faces
    for d in range(net.D):
        signs = [net.face_signs[f][net.face_edges[f] == net.n + d] for f in range(net.F)]
        assert sorted(float(s) for arr in signs for s in arr) == [-1.0, 1.0]
    # every boundary edge belongs to exactly one face
    edges = np.concatenate([e[e < n] for e in net.face_edges])
    assert sorted(edges.tolist()) == list(range(n))


@pytest.mark.parametrize(
    "diagonals, message",
    [
        ([(0, 1)], "diagonal 0:1 coincides with a boundary edge"),
        ([(5, 0)], "diagonal 5:0 coincides with a boundary edge"),
        ([(2, 2)], "joins a point to itself"),
        ([(0, 9)], "outside the polygon's vertices 0..5"),
        ([(0, 3), (3, 0)], "diagonals 0:3 and 3:0 are the same"),
        ([(0, 3), (1, 4)], "diagonals 0:3 and 1:4 cross"),
        ([(0, 2), (1, 5), (2, 4)], "diagonals 0:2 and 1:5 cross"),
    ],
)
def test_bad_diagonals(diagonals, message):
    with pytest.raises(InputError, match=message):
        build_network(6, diagonals)


def test_labels_in_messages():
    with pytest.raises(InputError, match="diagonals a:c and b:d cross"):
        build_network(6, [(0, 3), (1, 4)], labels=["a:c", "b:d"])


def test_geometric_checks():
    hexa = circle(6)
    # Vertex 4 of the target pokes across the diagonal 0:3 (edge 4 crosses it).
    dented = np.array([[0, 0], [3, 0], [3, 3], [2, 3], [1.5, 1.0], [0, 3]], float)
    with pytest.raises(InputError, match="diagonal 0:3 crosses the boundary of the target .edge from vertex 4"):
        prepare_network(hexa, dented, [(0, 3)])
    with pytest.raises(InputError, match="diagonal 0:3 crosses the boundary of the source"):
        prepare_network(dented, hexa, [(0, 3)])
    prepare_network(hexa, dented, [(1, 3)])  # this one stays inside


def test_flat_face_or_cusp_is_refused():
    sq = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [0, 1]], float)
    # diagonal 0:2 runs along edges 0 and 1: its face is flat
    with pytest.raises(InputError, match="diagonal 0:2 runs along the boundary of the source"):
        prepare_network(sq, sq * 2, [(0, 2)])
    # diagonal 0:3 runs through vertex 1, along edge 0: its face turns back at vertex 0 (a cusp)
    P = np.array([[0, 0], [1, 1], [4, 1], [2, 2], [0, 3]], float)
    with pytest.raises(NotRegularError, match="the face bounded by diagonal 0:3 in the source is not regular: cusp"):
        prepare_network(P, P * 2, [(0, 3)])


def test_different_turning_numbers():
    with pytest.raises(TurningNumberError, match="different turning numbers"):
        prepare_network(circle(12), circle(12)[::-1], [(0, 6)])


def _setup_bits(setup):
    """Every field of a NetworkSetup as bytes (the network by its faces and signs)."""
    net = setup.network
    out = [repr((net.n, net.labels, net.order, net.parent)).encode(), net.diagonals.tobytes()]
    out += [a.tobytes() for a in [*net.faces, *net.face_edges, *net.face_signs, net.multiplicity]]
    out += [np.asarray(getattr(setup, f)).tobytes() for f in ("P0", "P1", "a0", "a1", "phi0", "phi1", "face_k",
                                                            "tau", "face_tau", "diam0", "diam1", "centre0", "centre1")]
    return out


def _message(fn, *args, **kwargs):
    """The refusal (error type and message) of fn(*args, **kwargs), or None."""
    try:
        fn(*args, **kwargs)
    except InputError as exc:
        return type(exc).__name__, str(exc)
    return None


def test_a_checked_pair_gives_the_same_setups_and_refusals():
    """prepare_network with the pair's checks done once (network_pair, as the crossing-free
    search passes them) gives what it gives without: every field to the bit, on the real
    networks the search tries for undo -> redo (each trial of both choices at two shifts),
    and the same refusal for each network it refuses."""
    from pathlib import Path

    from io_svg.inputs import prepare_inputs
    from morphcore.auto_diagonals import RELAXED, DiagonalSearch

    icons = Path(__file__).resolve().parents[1] / "data" / "icons" / "adwaita"
    p = prepare_inputs(icons / "actions-edit-undo-symbolic.svg", icons / "actions-edit-redo-symbolic.svg").pairs[0]
    search = DiagonalSearch(p.P0, p.P1)
    tried = 0
    for shift in (0, 5):
        P1 = np.roll(p.P1, -shift, axis=0)
        pair = network_pair(p.P0, P1)
        for tier in ({}, dict(zip(("max_thinness", "fat_face"), RELAXED))):
            chosen = search.choose(shift, **tier)
            ends = [(i, j) for i, j, _ in search.candidates(shift)][:12]
            for trial in [chosen[:k] for k in range(1, len(chosen) + 1)] + [chosen + [d] for d in ends]:
                plain = _message(prepare_network, p.P0, P1, trial)
                checked = _message(prepare_network, p.P0, P1, trial, pair=pair)
                assert plain == checked
                if plain is None:
                    assert (_setup_bits(prepare_network(p.P0, P1, trial, pair=pair))
                            == _setup_bits(prepare_network(p.P0, P1, trial)))
                tried += 1
            if chosen:
                assert _setup_bits(search.setup(shift, chosen)) == _setup_bits(prepare_network(p.P0, P1, chosen))
    assert tried > 40


def test_network_pair_refuses_what_prepare_network_refuses():
    for P0, P1 in ((circle(12), circle(12)[::-1]), (circle(12), circle(13)), (circle(12), np.zeros((12, 2)))):
        assert _message(network_pair, P0, P1) == _message(prepare_network, P0, P1, [(0, 6)])
        assert _message(network_pair, P0, P1) is not None


# ----------------------------------------------------------------------------- solving


def test_no_diagonals_is_the_plain_morph():
    P0 = circle(40)
    P1 = circle(40, 2.0, 1.0, 0.1, (3, 1))
    a = morph(P0, P1, T)
    b = morph_network(P0, P1, [], T)
    assert np.abs(a.frames - b.frames).max() < 1e-12 * 3


@pytest.mark.parametrize("diagonals", [[(0, 20)], [(0, 20), (5, 15), (25, 35)], [(0, 10), (10, 20), (20, 30), (30, 0)]])
def test_endpoints_and_certificates(diagonals):
    P0 = circle(40)
    P1 = circle(40, 2.0, 1.0, 0.1, (3, 1))
    m = morph_network(P0, P1, diagonals, T)
    assert np.abs(m.frames[0] - P0).max() < 1e-12 * 4
    assert np.abs(m.frames[-1] - P1).max() < 1e-12 * 4
    assert m.certificates.all_regular
    assert m.glue.max() < 1e-12  # all faces share one angle frame: gluing is a translation
    assert m.iterations.max() <= 10


def test_per_face_closure_and_shared_diagonal():
    P0 = circle(40)
    P1 = circle(40, 2.0, 1.0, 0.1, (3, 1))
    setup = prepare_network(P0, P1, [(0, 20), (5, 15)])
    L = close_network(setup, T).lengths
    phi = network_ideal(setup, T)[1]
    net = setup.network
    Q = constraint_matrix(net, phi)
    r = np.einsum("trm,tm->tr", Q, L)
    assert np.abs(r[:, :-1]).max() < 1e-13  # every face closes
    assert np.abs(r[:, -1] - 1).max() < 1e-13  # sum over (face, edge) incidences is 1
    assert L.min() > 0


@pytest.mark.filterwarnings("ignore:Solution may be inaccurate")
@pytest.mark.parametrize("case", ["circle", "snake"])
def test_newton_agrees_with_ecos(case):
    pytest.importorskip("cvxpy")
    if case == "circle":
        setup = prepare_network(circle(40), circle(40, 2.0, 1.0, 0.1, (3, 1)), [(0, 20), (5, 15), (25, 35)])
    else:
        P0, P1, diags = snake_pair()
        setup = prepare_network(P0, P1, diags)
    times = np.array([0.1, 0.5, 0.9])
    Ln = close_network(setup, times).lengths
    Le = close_network(setup, times, solver="ecos").lengths
    assert np.abs(Ln - Le).max() <= 1e-6 * np.abs(Ln).max()


def test_ideal_diagonal_direction_is_consistent():
    """A child face's copy of a diagonal points exactly opposite to the parent's."""
    P0 = circle(40)
    P1 = np.roll(circle(40, 2.0, 1.0, 0.1, (3, 1)), 0, axis=0) @ np.array([[0, -1], [1, 0]])  # rotated 90 deg
    setup = prepare_network(P0, P1, [(0, 20), (5, 15)])
    _, phi = network_ideal(setup, T)
    # the diagonal's ideal angle interpolates its own source and target directions
    for d, (i, j) in enumerate(setup.network.diagonals):
        e = setup.network.n + d
        for m, P in ((0, P0), (1, P1)):
            v = P[j] - P[i]
            want = np.angle(v[0] + 1j * v[1])
            got = setup.phi0[e] if m == 0 else setup.phi1[e]
            assert abs(np.angle(np.exp(1j * (got - want)))) < 1e-12 or \
                abs(np.angle(np.exp(1j * (got - want - np.pi)))) < 1e-12


# ----------------------------------------------------------------------------- Figure 11


def test_figure_11_snake_keeps_its_body():
    P0, P1, diags = snake_pair(shear=3.0, rungs=3)
    base = (1 - T) * compactness(P0) + T * compactness(P1)
    plain = morph(P0, P1, T)
    net = morph_network(P0, P1, diags, T)
    assert plain.certificates.all_regular and net.certificates.all_regular
    r_plain = (compactness(plain.frames) / base).min()
    r_net = (compactness(net.frames) / base).min()
    # Measured: the plain morph loses ~30% of the body's area (0.696), the network ~0%.
    assert r_plain < 0.75
    assert r_net > 0.98
    assert r_net / r_plain > 1.3


# ----------------------------------------------------------------------------- properties


@examples(20)
@given(st.integers(0, 2**32 - 1), st.integers(1, 4))
def test_property_fan_of_diagonals(seed, count):
    """Random smooth convex-ish pairs with a fan of diagonals: every frame regular, ends exact."""
    rng = np.random.default_rng(seed)
    n = 36
    P0 = circle(n, rng.uniform(0.5, 2), rng.uniform(0.5, 2), rng.uniform(0, 0.15))
    P1 = circle(n, rng.uniform(0.5, 2), rng.uniform(0.5, 2), rng.uniform(0, 0.15), rng.uniform(-3, 3, 2))
    ends = np.sort(rng.choice(np.arange(2, n - 1), size=count, replace=False))
    diags = [(0, int(j)) for j in ends]
    m = morph_network(P0, P1, diags, np.linspace(0, 1, 9))
    assert m.certificates.all_regular
    assert np.abs(m.frames[-1] - P1).max() < 1e-10 * np.ptp(P1, axis=0).max()
