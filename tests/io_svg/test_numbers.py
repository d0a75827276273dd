"""Short path data (io_svg.numbers via io_svg.write.path_ds): relative moves between the
rounded vertices, in the fewest characters, read back by an SVG parser as exactly the
rounded vertices."""

from __future__ import annotations

import re
from unittest import mock
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra import numpy as hnp

from io_svg import numbers
from io_svg.numbers import compact_rows, compact_text
from io_svg.pathdata import parse_path_data
from io_svg.write import RELATIVE_RUN, path_d, path_ds, safe_decimals
from tests.cli.svg_output import polygons_of

#: Parsed coordinates are sums of decimal numbers in floats: equal to the rounded
#: vertices up to this share of a unit in the last place.
READ_BACK_TOL = 1e-6

COORD = st.one_of(
    st.floats(-1e6, 1e6, allow_nan=False),
    st.floats(-1e-3, 1e-3, allow_nan=False),
    st.sampled_from([0.0, -0.0, 0.5, -0.5, 0.0005, -0.0005, 1.0005, 9.9995, 99999.99995, 1e-300]),
)


def reference_number(k: int, decimals: int) -> str:
    """k / 10^decimals the long way: fixed decimals, then the zeros SVG does not need dropped."""
    text = f"{abs(k) / 10 ** decimals:.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    text = text.lstrip("0") or "0"
    return ("-" if k < 0 else "") + text


def read_back(frames_text: list[str], subpaths: list[np.ndarray], decimals: int) -> None:
    """Every frame's text parses into the polygons, each rounded to its own decimals (at least ``decimals``)."""
    decs = safe_decimals([np.asarray(F, dtype=np.float64) for F in subpaths], decimals)
    for f, text in enumerate(frames_text):
        # The reader sums the moves in floats: a few units in the last place of the frame's largest number.
        sum_tol = 1e-15 * sum(F.shape[1] for F in subpaths) * max(np.abs(F[f]).max() for F in subpaths)
        polys = polygons_of(text)
        assert len(polys) == len(subpaths)
        for P, F in zip(polys, subpaths):
            dec = int(decs[f])
            assert dec >= decimals
            R = np.round(F[f], dec) + 0.0
            if (R == np.roll(R, 1, axis=0)).all(axis=1).any():
                continue  # neighbours equal even with 9 more decimals: a parser drops such edges
            np.testing.assert_allclose(P, R, rtol=0, atol=READ_BACK_TOL * 10.0 ** -dec + sum_tol)


@settings(deadline=None)  # up to ten rounds of the grid per frame; a loaded machine took 270 ms
@given(frames=hnp.arrays(np.float64, st.tuples(st.integers(1, 4), st.integers(2, 9), st.just(2)),
                         elements=COORD),
       decimals=st.integers(0, 9))
def test_property_reads_back_as_the_rounded_vertices(frames, decimals):
    read_back(path_ds([frames], decimals), [frames], decimals)


@settings(deadline=None)
@given(a=hnp.arrays(np.float64, st.tuples(st.just(3), st.integers(2, 6), st.just(2)), elements=COORD),
       b=hnp.arrays(np.float64, st.tuples(st.just(3), st.integers(2, 6), st.just(2)), elements=COORD),
       decimals=st.integers(0, 6))
def test_property_several_subpaths(a, b, decimals):
    texts = path_ds([a, b], decimals)
    read_back(texts, [a, b], decimals)
    assert texts == [path_d([a[f], b[f]], decimals) for f in range(3)]  # frame by frame: the same text


@given(ints=hnp.arrays(np.int64, st.tuples(st.integers(1, 3), st.integers(1, 12)),
                       elements=st.integers(-(2 ** 52), 2 ** 52)),
       decimals=st.integers(0, 17), data=st.data())
def test_property_arrays_and_one_number_at_a_time_agree(ints, decimals, data):
    N = ints.shape[1]
    prefix = np.array(data.draw(st.lists(st.sampled_from([0, 0, ord("m"), ord("l")]), min_size=N, max_size=N)))
    prefix[0] = ord("m")
    suffix = np.array(data.draw(st.lists(st.sampled_from([0, 0, 0, ord("z")]), min_size=N, max_size=N)))
    assert compact_rows(ints, decimals, prefix, suffix) == [compact_text(r, decimals, prefix, suffix) for r in ints]


@given(data=st.data(), decimals=st.integers(0, 8), rows=st.integers(1, 3), cols=st.integers(1, 12))
def test_property_short_numbers_agree_with_one_number_at_a_time(data, decimals, rows, cols):
    """Integer parts below 10^4 with at most 8 decimals (the word path of compact_rows: one
    table of fractions up to 4 decimals, groups of four digits beyond)."""
    top = 10 ** (4 + decimals) - 1
    ints = np.array(data.draw(st.lists(st.one_of(st.integers(-top, top), st.integers(-12, 12),
                                                 st.integers(-9999, 9999).map(lambda k: k * 10 ** decimals)),
                                       min_size=rows * cols, max_size=rows * cols))).reshape(rows, cols)
    prefix = np.array(data.draw(st.lists(st.sampled_from([0, 0, ord("M"), ord("l")]), min_size=cols,
                                         max_size=cols)))
    suffix = np.array(data.draw(st.lists(st.sampled_from([0, 0, 0, ord("z")]), min_size=cols, max_size=cols)))
    assert compact_rows(ints, decimals, prefix, suffix) == [compact_text(r, decimals, prefix, suffix) for r in ints]


@given(data=st.data(), decimals=st.integers(0, 8), rows=st.integers(1, 4), cols=st.integers(1, 40))
def test_property_table_and_long_numbers_side_by_side_agree(data, decimals, rows, cols):
    """Numbers below 10^5 (the moves: their text from one table) next to longer ones (the
    absolute coordinates: their own words, some columns two) in one block."""
    top = 10 ** (4 + decimals) - 1  # integer parts below 10^4: the word path
    edges = [e for e in (10_000, 100_000) if e < top]  # where the table ends
    edge = st.sampled_from(edges).flatmap(lambda e: st.integers(e - 9, e + 9)) if edges else st.just(top)
    edge = edge.map(lambda k: k * data.draw(st.sampled_from([1, -1])))
    ints = np.array(data.draw(st.lists(st.one_of(st.integers(-60, 60), edge, st.integers(-top, top)),
                                       min_size=rows * cols, max_size=rows * cols))).reshape(rows, cols)
    prefix = np.array(data.draw(st.lists(st.sampled_from([0, 0, 0, ord("L"), ord("l")]), min_size=cols,
                                         max_size=cols)))
    suffix = np.array(data.draw(st.lists(st.sampled_from([0, 0, 0, ord("z")]), min_size=cols, max_size=cols)))
    expected = [compact_text(r, decimals, prefix, suffix) for r in ints]
    assert compact_rows(ints, decimals, prefix, suffix) == expected
    with mock.patch.object(numbers, "_TABLE_MIN_VALUES", 0):  # the table, however few the numbers
        assert compact_rows(ints, decimals, prefix, suffix) == expected


@given(k=st.integers(-(10 ** 12), 10 ** 12), decimals=st.integers(0, 4))
def test_property_each_number_is_the_long_form_without_needless_zeros(k, decimals):
    text = compact_text([k], decimals, [ord("m")], [0])[1:]
    assert text == reference_number(k, decimals)
    assert float(text) == k / 10 ** decimals


@pytest.mark.parametrize("ints, decimals, text", [
    ([0, 0], 3, "m0 0"),
    ([5, -5], 1, "m.5-.5"),
    ([5, 5], 1, "m.5.5"),  # ".5.5" is 0.5 then 0.5
    ([50, 5], 1, "m5 .5"),  # "5.5" would be one number
    ([-1234567, 1000], 3, "m-1234.567 1"),
    ([120, -3], 0, "m120-3"),
    ([2 ** 60, 1], 2, "m11529215046068469.76.01"),  # beyond the arrays: Python integers
])
def test_compact_text_cases(ints, decimals, text):
    assert compact_text(ints, decimals, [ord("m"), 0], [0, 0]) == text
    rows = compact_rows(np.array([ints]), decimals, np.array([ord("m"), 0]), np.zeros(2))
    assert rows is None or rows == [text]


def test_path_d_is_relative_moves_between_rounded_vertices():
    P = np.array([[10.0, 10.0], [11.25, 10.0], [11.25, 12.5], [9.96, 12.5]])
    Q = np.array([[20.0, 10.0], [21.0, 10.0], [20.0, 11.0]])
    # 9.96 rounds to 10.0: the moves are differences of rounded vertices, so the last
    # one goes back by exactly 1.2 and z returns to the start.
    assert path_d([P, Q], 1) == "M10 10l1.2 0 0 2.5-1.2 0zM20 10l1 0-1 1z"


def test_huge_coordinates_are_written_exactly():
    P = np.array([[0.0, 0.0], [1e300, 1.0], [2.0, 1.0]])
    d = path_d([P], 3)
    assert d.startswith("M0 0l1") and d.endswith("z")
    # Summed exactly (a float reader loses the 2 beside 1e300, as it would any such drawing).
    moves = [Fraction(t) for t in re.findall(r"-?(?:\d+\.?\d*|\.\d+)", d)]
    xs = np.cumsum(moves[0::2])  # M then l: vertex 0 absolute, the others moves
    assert xs[1] == Fraction(int(np.rint(1e300 * 1000.0)), 1000) and xs[2] == 2


@pytest.mark.parametrize("bad", [np.inf, np.nan])
def test_non_finite_coordinates_are_refused(bad):
    with pytest.raises(ValueError, match="finite"):
        path_d([np.array([[0.0, 0.0], [1.0, bad], [2.0, 1.0]])], 3)


def test_frames_where_rounding_could_touch_get_more_decimals_in_that_frame_only():
    F = np.array([[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
                  [[0.0, 0.0], [0.0001, 0.0], [0.0, 0.0002]]])
    big = np.array([[[5.0, 5.0], [9.0, 5.0], [5.0, 9.0]]] * 2)
    texts = path_ds([F, big], 2)
    read_back(texts, [F, big], 2)
    assert texts == ["M0 0l1 0-1 1zM5 5l4 0-4 4z", "M0 0l.0001 0-.0001.0002zM5 5l4 0-4 4z"]


def test_every_frame_has_the_same_commands():
    rng = np.random.default_rng(3)
    F = rng.normal(size=(6, 30, 2))
    G = rng.normal(size=(6, 5, 2)) * 1e-5  # tiny: more decimals in some frames
    texts = path_ds([F, G], 2)
    letters = {"".join(c for c in t if c.isalpha()) for t in texts}
    assert letters == {"MlzMlz"}
    assert all(len(parse_path_data(t)) == 2 for t in texts)


def test_a_hole_near_its_contour_keeps_clear_of_it():
    """Rounding to 0 decimals would put the hole's corner on the contour's edge: that frame gets more."""
    outer = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]])
    hole = np.array([[10.0, 0.4], [10.0, 30.0], [30.0, 30.0]])  # 0.4 from the bottom edge
    far = hole + [0.0, 20.0]
    frames = [np.stack([outer, outer]), np.stack([hole, far])]
    assert safe_decimals(frames, 0).tolist() == [1, 0]
    texts = path_ds(frames, 0)
    assert polygons_of(texts[0])[1][:, 1].min() == pytest.approx(0.4)
    assert polygons_of(texts[1])[1][:, 1].min() == 20


@given(seed=st.integers(0, 10_000), decimals=st.integers(0, 2))
def test_property_rounded_frames_cross_and_nest_as_the_exact_ones(seed, decimals):
    """What safe_decimals promises, checked on the written text against the exact polygons
    (brute force): the same pairs of edges meet, and each polygon's first vertex is inside the
    same other polygons."""
    rng = np.random.default_rng(seed)
    polys = [rng.random((2, int(rng.integers(3, 7)), 2)) * 10 for _ in range(2)]
    texts = path_ds(polys, decimals)
    for f, text in enumerate(texts):
        exact = [F[f] for F in polys]
        written = polygons_of(text)
        assert [len(W) for W in written] == [len(E) for E in exact]
        assert _meetings(written) == _meetings(exact)
        assert _nesting(written) == _nesting(exact)


def _edges(polys):
    out = []
    for p, P in enumerate(polys):
        for j in range(len(P)):
            out.append(((p, j), (p, (j + 1) % len(P)), P[j], P[(j + 1) % len(P)]))
    return out


def _meetings(polys):
    """Pairs of edges without a common vertex that meet (orientation tests, brute force)."""
    def orient(a, b, c):
        return np.sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    E = _edges(polys)
    out = set()
    for i in range(len(E)):
        for j in range(i + 1, len(E)):
            (u0, u1, a, b), (v0, v1, c, d) = E[i], E[j]
            if {u0, u1} & {v0, v1}:
                continue
            if orient(a, b, c) * orient(a, b, d) <= 0 and orient(c, d, a) * orient(c, d, b) <= 0:
                out.add((i, j))
    return out


def _nesting(polys):
    """Whether each polygon's first vertex is inside (even-odd) each other polygon."""
    def inside(p, P):
        x0, y0 = P[:, 0], P[:, 1]
        x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
        straddle = (y0 > p[1]) != (y1 > p[1])
        with np.errstate(divide="ignore", invalid="ignore"):
            cut = x0 + (p[1] - y0) * (x1 - x0) / (y1 - y0)
        return int(np.count_nonzero(straddle & (p[0] < cut))) % 2 == 1

    return [[inside(P[0], Q) for k, Q in enumerate(polys) if k != i] for i, P in enumerate(polys)]


def test_every_run_of_relative_moves_starts_absolute():
    """A renderer adding moves in fixed point (cairo: 1/256 px) drifts over RELATIVE_RUN - 1 moves at most."""
    n = 2 * RELATIVE_RUN + 6
    P = np.c_[np.arange(float(n)), (np.arange(n) % 2) * 3.0]
    d = path_d([P], 0)
    assert d.count("L") == 2 and d.count("l") == 3  # vertices RELATIVE_RUN and 2 RELATIVE_RUN absolute
    assert f"L{RELATIVE_RUN} 0l" in d and f"L{2 * RELATIVE_RUN} 0l" in d
    np.testing.assert_array_equal(polygons_of(d)[0], P)
