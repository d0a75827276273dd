"""Property: sampling keeps the turning number, every corner's sign and the tolerance.

Random closed piecewise-cubic curves whose corners include near-cusps (turns within
1e-3 of pi) are sampled with the adaptive default and with a fixed count; the polygon
must have the curve's exact turning number, the sign of every corner's turn, and lie
within the tolerance of the curve (Hausdorff, checked against a dense evaluation).
Joints may coincide: a cubic then starts where it ends (a loop, or, with its control
points in line, a back-and-forth whose turns round are cusps: not regular, skipped).
"""

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st
from svgpathtools import CubicBezier, Path

from io_svg.curve_turning import CUSP_MARGIN
from io_svg.sample import CORNER_TOL, DEFAULT_TOLERANCE, Curve, sample_pair
from morphcore.errors import NotRegularError
from morphcore.polygon import external_angles
from tests.profiles import examples

#: Points per segment of the dense evaluation that stands in for the curve.
DENSE = 400
#: Slack on the Hausdorff check for the dense evaluation's own spacing (fraction of eps).
DENSE_SLACK = 0.02


def _curve(draw) -> Path:
    """A closed curve of k cubics through points on a jittered circle; some joints are
    near-cusps: the curve leaves in almost the direction it arrived from."""
    k = draw(st.integers(3, 7))
    ang = np.sort(draw(st.lists(st.floats(0, 2 * np.pi), min_size=k, max_size=k, unique=True)))
    rad = np.array(draw(st.lists(st.floats(5, 10), min_size=k, max_size=k)))
    J = rad * np.exp(1j * ang)
    # Coincident joints: angles 0 and 2 pi (or 0 and 2e-16) put two joints at nearly one
    # point; here segment j starts exactly where it ends.
    if draw(st.booleans()):
        j = draw(st.integers(0, k - 1))
        J[(j + 1) % k] = J[j]
    arrive = []  # unit direction in which segment i-1 arrives at joint i
    leave = []
    for _i in range(k):
        d = np.exp(1j * draw(st.floats(0, 2 * np.pi)))
        arrive.append(d)
        if draw(st.booleans()):  # a near-cusp: the turn is pi - delta, 2 CUSP_MARGIN < delta < 1e-3
            delta = draw(st.floats(2 * CUSP_MARGIN, 1e-3)) * draw(st.sampled_from([-1, 1]))
            leave.append(-d * np.exp(1j * delta))
        else:
            leave.append(np.exp(1j * draw(st.floats(0, 2 * np.pi))))
    segs = []
    for i in range(k):
        a, b = J[i], J[(i + 1) % k]
        la = draw(st.floats(0.5, 6))
        lb = draw(st.floats(0.5, 6))
        segs.append(CubicBezier(a, a + la * leave[i], b - lb * arrive[(i + 1) % k], b))
    return Path(*segs)


def _dense(path: Path) -> np.ndarray:
    t = np.linspace(0, 1, DENSE, endpoint=False)
    return np.concatenate([np.array([seg.point(x) for x in t]) for seg in path])


def _segment_distance(Z: np.ndarray, P: np.ndarray) -> np.ndarray:
    """Distance from each complex point of Z to the closed polygon P (n, 2)."""
    A = P[:, 0] + 1j * P[:, 1]
    B = np.roll(A, -1)
    AB = B - A
    t = np.clip(((Z[:, None] - A) * np.conj(AB)).real / np.abs(AB) ** 2, 0, 1)
    return np.min(np.abs(Z[:, None] - (A + t * AB)), axis=1)


@examples(60)
@given(st.data())
def test_sampling_keeps_turning_number_corner_signs_and_tolerance(data):
    path = _curve(data.draw)
    c = Curve(path)
    try:
        tau = c.turning.turning_number
    except NotRegularError:
        assume(False)  # a random cubic with a cusp inside it: not a regular curve
    turns = c.turning.turns
    is_corner = np.abs(turns) > CORNER_TOL
    near_cusp = np.abs(turns) > np.pi - 1e-3
    assume(near_cusp.any())
    eps = DEFAULT_TOLERANCE * c.size
    Z = _dense(path)
    for samples in (None, data.draw(st.integers(3, 200))):
        smp = sample_pair(path, path, samples=samples, align="none")
        P = smp.P0
        theta = external_angles(P)
        assert int(np.rint(theta.sum() / (2 * np.pi))) == tau
        # each corner's vertex by its parameter (coincident joints share a point)
        at = [int(np.flatnonzero(smp.s == s)[0]) for s in c.joint_s[is_corner]]
        np.testing.assert_array_equal(np.sign(theta[at]), np.sign(turns[is_corner]))
        assert np.all(np.abs(theta) < np.pi - 1e-9)
        if samples is None:
            # curve -> polygon: every dense point near an edge; polygon -> curve: points
            # along every edge near the dense curve (up to half its spacing)
            assert _segment_distance(Z, P).max() <= eps * (1 + DENSE_SLACK)
            A = P[:, 0] + 1j * P[:, 1]
            E = (A[:, None] + np.linspace(0, 1, 9) * (np.roll(A, -1) - A)[:, None]).reshape(-1)
            spacing = np.abs(np.diff(Z)).max()
            far = np.min(np.abs(E[:, None] - Z[None, :]), axis=1)
            assert far.max() <= eps + spacing / 2
