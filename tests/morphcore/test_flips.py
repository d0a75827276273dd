import numpy as np
import pytest

from morphcore.errors import TurningNumberError
from morphcore.flips import (
    describe_flips,
    flip_costs,
    flip_time,
    max_direction_gap,
    observed_flips,
    prepare_with_flips,
    vertex_weights,
)
from morphcore.ideal import expected_turning_numbers, prepare
from morphcore.pipeline import morph
from morphcore.polygon import external_angles

from .figures import SQUARE, limacon

#: Flip times agree with the frames' own crossing to this accuracy.
T_TOL = 1e-9
ONE, TWO = limacon(1.5), limacon(0.5)  # turning numbers 1 and 2 (Figure 12)
TIMES = np.linspace(0, 1, 61)


def test_one_flip_at_the_loop():
    st = prepare_with_flips(ONE, TWO)
    assert (st.tau, st.tau1) == (1, 2)
    assert len(st.flips) == 1
    f = st.flips[0]
    assert f.vertex == 30  # s = pi: where the inner loop of the target is
    assert f.direction == 1
    assert 0 < f.t < 1


def test_morph_with_flips_is_regular_except_at_the_flip():
    m = morph(ONE, TWO, TIMES, allow_flips=True)
    f = m.setup.flips[0]
    c = m.certificates
    assert c.all_regular  # no frame lands exactly on t*
    before = TIMES < f.t
    assert np.all(c.turning_number[before] == 1) and np.all(c.turning_number[~before] == 2)
    assert observed_flips(m.frames, TIMES) == [
        (TIMES[before][-1], TIMES[~before][0], f.vertex, 1)]


def test_flip_time_is_where_the_frame_turn_reaches_pi():
    st = prepare_with_flips(ONE, TWO)
    f = st.flips[0]
    m = morph(None, None, [f.t - 1e-6, f.t, f.t + 1e-6], setup=st)
    th = external_angles(m.frames)[:, f.vertex]
    assert th[0] == pytest.approx(-np.pi, abs=1e-4) and th[0] > -np.pi
    assert abs(th[1]) == pytest.approx(np.pi, abs=T_TOL)
    assert th[2] == pytest.approx(np.pi, abs=1e-4) and th[2] < np.pi
    assert m.certificates.regular.tolist() == [True, False, True]  # the instant itself is a cusp


def test_two_flips_at_two_vertices():
    s = np.arange(90) * (2 * np.pi / 90)
    circle = np.c_[np.cos(s), np.sin(s)]
    loops = np.c_[np.cos(s) + 0.5 * np.cos(3 * s), np.sin(s) + 0.5 * np.sin(3 * s)]  # tau 3: two inner loops
    st = prepare_with_flips(circle, loops)
    assert (st.tau, st.tau1) == (1, 3)
    assert len(st.flips) == 2
    assert len({f.vertex for f in st.flips}) == 2
    m = morph(None, None, TIMES, setup=st)
    assert m.certificates.all_regular
    assert sorted(v for *_, v, _ in observed_flips(m.frames, TIMES)) == sorted(f.vertex for f in st.flips)


def test_costs_match_the_work_difference():
    rng = np.random.default_rng(4)
    th0, th1, w = rng.uniform(-2, 2, 8), rng.uniform(-2, 2, 8), rng.uniform(0.1, 1, 8)
    for sigma in (1, -1):
        work = lambda a: np.sum(w * (a - th0) ** 2)
        for j in range(8):
            t = th1.copy()
            t[j] -= 2 * np.pi * sigma
            assert flip_costs(th0, th1, w, sigma)[j] == pytest.approx(work(t) - work(th1))


def test_flip_time_formula():
    assert flip_time(0.0, -2 * np.pi, 1) == 0.5
    assert flip_time(0.5, 2 * np.pi, -1) == pytest.approx((np.pi - 0.5) / (2 * np.pi - 0.5))


def test_expected_turning_numbers_and_descriptions():
    st = prepare_with_flips(ONE, TWO)
    t = st.flips[0].t
    assert expected_turning_numbers(st, [0, t - 1e-9, t, 1]).tolist() == [1, 1, 2, 2]
    (line,) = describe_flips(st)
    assert line.startswith("flip at vertex 30 ") and "steps up to 2" in line


def test_equal_turning_numbers_give_the_plain_setup():
    st = prepare_with_flips(SQUARE, 2 * SQUARE)
    assert st.flips == () and np.allclose(st.phi1, prepare(SQUARE, 2 * SQUARE).phi1)


def test_going_down_mirrors_going_up():
    st = prepare_with_flips(TWO, ONE)
    assert [(f.vertex, f.direction) for f in st.flips] == [(30, -1)]
    assert morph(None, None, TIMES, setup=st).certificates.all_regular


@pytest.mark.parametrize("P1", [SQUARE[::-1], np.array([[0, 0], [2, 1], [2, 0], [0, 1]], float)])
def test_refused_when_not_of_one_sign(P1):
    with pytest.raises(TurningNumberError, match="both are positive or both negative"):
        prepare_with_flips(SQUARE, P1)


def test_morph_without_flag_refuses():
    with pytest.raises(TurningNumberError, match="allow_flips=True"):
        morph(ONE, TWO, TIMES)


def test_helpers():
    assert max_direction_gap(np.array([0.0, 0.1, 0.2])) == pytest.approx(2 * np.pi - 0.2)
    np.testing.assert_allclose(vertex_weights(np.array([1.0, 2, 3]), np.array([1.0, 2, 3])), [2, 1.5, 2.5])
