import numpy as np
import pytest

from morphcore.errors import InfeasibleError
from morphcore.feasibility import (
    check_pair,
    infeasible_interval,
    min_spread,
    spread,
    sufficient_pair,
    zero_alternatives,
)
from morphcore.pipeline import morph
from morphcore.polygon import edge_angles

from .figures import SQUARE, figure_eight, limacon

#: Ends of the infeasible interval are found to this accuracy in t.
T_TOL = 1e-9

EIGHT = figure_eight()
MIRROR = EIGHT * [1, -1]  # phi^1 = -phi^0 (Appendix A)


def _apply(P, alt):
    Q = P[::-1] if alt.reversed else P
    return np.roll(Q, -alt.shift, axis=0)


@pytest.mark.parametrize(
    "P0, P1, case, possible, feasible",
    [
        (SQUARE, 2 * SQUARE, "equal", True, True),
        (limacon(0.5), limacon(0.4), "equal", True, True),
        (EIGHT, np.roll(EIGHT, 3, axis=0) * 1.5, "zero", True, True),
        (EIGHT, MIRROR, "zero", True, False),
        (limacon(1.5), limacon(0.5), "flips", False, False),
        (SQUARE, SQUARE[::-1], "opposite", False, False),
        (limacon(1.5, 80), EIGHT, "opposite", False, False),  # 1 and 0: not of one sign
    ],
)
def test_cases(P0, P1, case, possible, feasible):
    r = check_pair(P0, P1)
    assert (r.case, r.possible, r.feasible) == (case, possible, feasible)
    assert r.reason


def test_mirror_image_interval_is_symmetric_about_one_half():
    r = check_pair(EIGHT, MIRROR)
    lo, hi = r.infeasible
    assert r.min_spread == pytest.approx(0.0, abs=1e-12)
    assert r.t_min == pytest.approx(0.5, abs=T_TOL)
    assert lo + hi == pytest.approx(1.0, abs=T_TOL)
    # The interval ends are exactly where the spread is pi.
    phi0, phi1 = edge_angles(EIGHT), -edge_angles(EIGHT)
    assert spread(phi0, phi1, [lo])[0] == pytest.approx(np.pi, abs=1e-8)
    assert spread(phi0, phi1, [lo - 1e-6])[0] > np.pi
    assert spread(phi0, phi1, [lo + 1e-6])[0] < np.pi


def test_interval_agrees_with_morph():
    r = check_pair(EIGHT, MIRROR)
    lo, hi = r.infeasible
    with pytest.raises(InfeasibleError, match="Theorem A.1"):
        morph(EIGHT, MIRROR, [0.5 * (lo + hi)])
    morph(EIGHT, MIRROR, [0.5 * lo, 0.5 * (1 + hi)])  # outside the interval: closes


def test_alternative_correspondence_makes_it_feasible():
    r = check_pair(EIGHT, MIRROR)
    assert r.alternatives
    for alt in r.alternatives:
        Q = _apply(MIRROR, alt)
        assert check_pair(EIGHT, Q).feasible
        assert morph(EIGHT, Q, np.linspace(0, 1, 21)).certificates.all_regular


def test_forward_shifts_also_found():
    fwd = [a for a in zero_alternatives(EIGHT, MIRROR, limit=1000) if not a.reversed]
    assert fwd
    assert check_pair(EIGHT, _apply(MIRROR, fwd[0])).feasible


def test_k_does_not_change_the_spread():
    phi0, phi1 = edge_angles(EIGHT), -edge_angles(EIGHT)
    t = np.linspace(0, 1, 11)
    for k in (-2, 1, 5):
        np.testing.assert_allclose(spread(phi0, phi1 + 2 * np.pi * k, t), spread(phi0, phi1, t), atol=1e-12)


def test_min_spread_matches_dense_grid():
    rng = np.random.default_rng(3)
    phi0 = np.cumsum(rng.uniform(-1, 1, 30))
    phi1 = np.cumsum(rng.uniform(-1, 1, (4, 30)), axis=1)
    m, _ = min_spread(phi0, phi1)
    grid = np.linspace(0, 1, 20001)
    dense = np.array([spread(phi0, p, grid).min() for p in phi1])
    np.testing.assert_allclose(m, dense, atol=1e-3)
    assert np.all(m <= dense + 1e-12)


def test_sufficient_pair():
    assert sufficient_pair(edge_angles(EIGHT), -edge_angles(EIGHT)) is None
    i, j = check_pair(EIGHT, 2 * EIGHT).sufficient
    phi = edge_angles(EIGHT)
    assert phi[i] - phi[j] > np.pi


def test_feasible_pair_has_no_interval():
    iv, m, _ = infeasible_interval(edge_angles(EIGHT), edge_angles(EIGHT))
    assert iv is None and m > np.pi


def test_flip_plan_is_reported():
    r = check_pair(limacon(1.5), limacon(0.5))
    assert r.flips_needed == 1
    assert [f.vertex for f in r.flips] == [30]
    assert "allow_flips=True would make 1 flip at vertex 30" in r.reason  # a parameter: the CLI says --allow-flips
    assert check_pair(limacon(1.5), limacon(0.5), allow_flips=True).feasible


def test_to_dict_is_plain():
    import json

    json.dumps(check_pair(EIGHT, MIRROR).to_dict())
    json.dumps(check_pair(limacon(1.5), limacon(0.5)).to_dict())
