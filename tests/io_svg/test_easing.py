"""io_svg.easing: ease-in-out, its inverse, and keySplines that add up to the one curve."""

from __future__ import annotations

import numpy as np
import pytest

from io_svg.easing import ease, inverse_ease, sequence_times, smil_timing


def css_ease_in_out(tau):
    """CSS cubic-bezier(0.42, 0, 0.58, 1) by dense tabulation (independent of the module)."""
    u = np.linspace(0, 1, 200001)
    x = 3 * (1 - u) ** 2 * u * 0.42 + 3 * (1 - u) * u ** 2 * 0.58 + u ** 3
    y = 3 * (1 - u) * u ** 2 + u ** 3
    return np.interp(tau, x, y)


def bezier(c1, c2, u):
    return 3 * (1 - u) ** 2 * u * c1 + 3 * (1 - u) * u * u * c2 + u ** 3


def spline_progress(x1, y1, x2, y2, x):
    u = np.linspace(0, 1, 20001)
    return np.interp(x, bezier(x1, x2, u), bezier(y1, y2, u))


@pytest.mark.parametrize("tau", [0.0, 0.05, 0.2, 0.5, 0.77, 0.99, 1.0])
def test_ease_matches_css(tau):
    assert float(ease(tau)) == pytest.approx(css_ease_in_out(tau), abs=1e-6)


def test_linear_is_the_identity_and_inverse_inverts():
    tau = np.linspace(0, 1, 11)
    assert ease(tau, "linear").tolist() == tau.tolist()
    np.testing.assert_allclose(inverse_ease(ease(tau)), tau, atol=1e-12)


def test_unknown_easing():
    with pytest.raises(ValueError, match="'bounce' is not a valid easing option, must be one of linear, ease-in-out"):
        ease(0.5, "bounce")


def test_sequence_times_are_exact_at_the_ends():
    t = sequence_times(7, "ease-in-out")
    assert t[0] == 0.0 and t[-1] == 1.0 and np.all(np.diff(t) > 0)
    assert t[3] == pytest.approx(0.5, abs=1e-12)


@pytest.mark.parametrize("T", [2, 3, 9, 60])
def test_key_splines_piece_together_the_global_curve(T):
    """At any clock time, SMIL spline interpolation with our keyTimes/keySplines
    gives the morph time of the one global ease-in-out curve."""
    times = np.linspace(0, 1, T)
    kt, ks = smil_timing(times, "ease-in-out")
    splines = [[float(v) for v in s.split()] for s in ks.split(";")]
    assert len(splines) == T - 1 and kt[0] == 0 and kt[-1] == 1
    for tau in np.linspace(0, 1, 37):
        i = min(T - 2, int(np.searchsorted(kt, tau, side="right")) - 1)
        local = (tau - kt[i]) / (kt[i + 1] - kt[i])
        t = times[i] + spline_progress(*splines[i], local) * (times[i + 1] - times[i])
        assert t == pytest.approx(css_ease_in_out(tau), abs=2e-5)


def test_linear_smil_timing_has_no_splines():
    kt, ks = smil_timing(np.linspace(0, 1, 4), "linear")
    assert ks is None and kt.tolist() == np.linspace(0, 1, 4).tolist()
