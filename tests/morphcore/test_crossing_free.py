"""The crossing-free mode (docs/crossings.md) on real shapes: the issue's three cases and a
fixed set of same-kind corpus pairs."""

from pathlib import Path

import numpy as np
import pytest

from io_svg.inputs import prepare_inputs
from morphcore.crossing_free import ACCEPT_WIDTH, avoid_crossings, new_crossings
from morphcore.intersections import self_intersections
from morphcore.pipeline import morph
from morphcore.width import width_ratio

DATA = Path(__file__).resolve().parents[1] / "data"
ICONS = DATA / "icons"
GLYPHS = DATA / "corpus" / "glyphs"
TIMES = np.linspace(0, 1, 60)
#: The undo -> redo shaft is never narrower than this fraction of its width at the ends
#: (measured with the mode 0.88 with the default adaptive sampling, 0.88 at 400 uniform
#: samples; without it 0.02 and 0.008: the shaft closes at t = 1/2).
UNDO_SHAFT_FRACTION = 0.8
#: Corpus test: crossing frames fall at least this many times against --crossings allow,
#: and at most this share of the pairs keeps any (the issue's "Done when").
CORPUS_REDUCTION = 10
CORPUS_PAIRS_LEFT = 0.02
#: The Font Awesome arrows' shaft likewise at 400 samples (measured 1.0 with the mode, by a start
#: shift; 0.034 without); with the default sampling the mode's own ACCEPT_WIDTH (measured 0.66).
ARROW_SHAFT_FRACTION = 0.8

NAMED = {
    "undo-redo": (ICONS / "adwaita/actions-edit-undo-symbolic.svg", ICONS / "adwaita/actions-edit-redo-symbolic.svg"),
    "two-three": (GLYPHS / "DejaVuSans_0032.svg", GLYPHS / "DejaVuSans_0033.svg"),
    "arrows": (ICONS / "fontawesome/solid-arrow-right.svg", ICONS / "fontawesome/solid-arrow-left.svg"),
}


def _pair(a, b, **kw):
    p = prepare_inputs(a, b, **kw).pairs[0]
    return p.P0, p.P1


def _ends(P0, P1):
    return int(max(self_intersections(P0)[0], self_intersections(P1)[0]))


@pytest.mark.parametrize("name", sorted(NAMED))
def test_named_cases_have_no_crossing_frame(name):
    P0, P1 = _pair(*NAMED[name])
    plain = morph(P0, P1, TIMES)
    m, rep = avoid_crossings(P0, P1, TIMES, first=plain)
    assert m.certificates.all_regular
    assert rep.frames == ()
    assert not new_crossings(m.frames, _ends(P0, P1)).any()
    np.testing.assert_allclose(m.frames[0], P0, atol=1e-9)
    # The shapes at the ends are the inputs (the target's points possibly rolled).
    assert np.allclose(np.sort(m.frames[-1], axis=0), np.sort(P1, axis=0), atol=1e-9)
    if name in ("undo-redo", "two-three"):  # the plain morph crosses itself: the mode did something
        assert rep.plain_frames > 0 and rep.method != "plain"
    else:
        assert rep.plain_frames == 0


@pytest.mark.parametrize("samples", [None, 400])
def test_arrow_shaft_keeps_its_width(samples):
    """No crossing, but a waist: the mode searches on the width too. At 400 uniform samples
    a start shift turns the arrow over (1.0); the adaptive polygon's 120 vertices give
    coarser shifts, the best bends the arrow and keeps 0.66 (docs/crossings.md)."""
    P0, P1 = _pair(*NAMED["arrows"], samples=samples)
    plain = morph(P0, P1, TIMES)
    assert width_ratio(plain.frames, TIMES).min() < 0.1
    m, rep = avoid_crossings(P0, P1, TIMES, first=plain)
    assert rep.method != "plain" and rep.frames == () and m.certificates.all_regular
    assert width_ratio(m.frames, TIMES).min() >= (ARROW_SHAFT_FRACTION if samples else ACCEPT_WIDTH)


@pytest.mark.parametrize("samples", [None, 400])
def test_undo_redo_shaft_keeps_its_width(samples):
    """The default adaptive sampling (221 vertices, long edges on straight runs) and 400
    uniform samples: the automatic diagonals hold the shaft open either way (a start
    shift alone avoids the crossings but lets it narrow to 0.46, below ACCEPT_WIDTH)."""
    P0, P1 = _pair(*NAMED["undo-redo"], samples=samples)
    m, rep = avoid_crossings(P0, P1, TIMES)
    assert rep.method == "diagonals"
    assert width_ratio(m.frames, TIMES).min() >= UNDO_SHAFT_FRACTION
    assert width_ratio(morph(P0, P1, TIMES).frames, TIMES).min() < 0.1  # the plain morph closes it


def _corpus_pairs():
    """The fixed same-kind pair list (tests/data/crossings/pairs.txt)."""
    out = []
    for line in (DATA / "crossings" / "pairs.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            kind, a, b = line.split()
            out.append((DATA / a, DATA / b, dict(subpath=0) if kind == "glyph" else {}))
    return out


@pytest.mark.corpus
def test_corpus_pairs_lose_their_crossings():
    frames = np.linspace(0, 1, 30)
    rows = []
    for a, b, kw in _corpus_pairs():
        # The default (adaptive) sampling, as a user gets it: measured 170 -> 2 crossing
        # frames, 1 pair left (at 400 uniform samples 170 -> 13); docs/crossings.md
        pair = prepare_inputs(a, b, **kw).pairs[0]
        m, rep = avoid_crossings(pair.P0, pair.P1, frames)
        assert m.certificates.all_regular, (a.name, b.name)
        rows.append((a.name, b.name, rep))
    assert len(rows) >= 250
    before = sum(r.plain_frames for _, _, r in rows)
    after = sum(len(r.frames) for _, _, r in rows)
    still = [(a, b, len(r.frames), r.reason) for a, b, r in rows if r.frames]
    assert all(reason for *_, reason in still)  # the rest are listed with the reason
    assert len(still) <= CORPUS_PAIRS_LEFT * len(rows), still
    assert before > 0 and after * CORPUS_REDUCTION <= before, (before, after, still)


def test_diagonal_ends_spread_by_arc_length_not_index():
    """Adaptive sampling crowds vertices on curves: a 10 x 1 bar with 200 vertices on one
    round end and a single edge along each long side. The candidate ends of the automatic
    diagonals are spread along the curve, so both long sides get some (by index, all 48
    would sit on the round end)."""
    from morphcore.auto_diagonals import spread_by_arc
    from morphcore.polygon import arc_fractions as _arc_fraction

    a = np.linspace(-np.pi / 2, np.pi / 2, 200)
    cap = np.c_[10 + 0.5 * np.cos(a), 0.5 * np.sin(a)]  # the round end, counter-clockwise
    P = np.vstack([[[0.0, -0.5]], cap, [[0.0, 0.5]]])
    idx = spread_by_arc(P, P, 48)
    s = _arc_fraction(P)[idx]
    gaps = np.diff(np.r_[s, s[0] + 1])
    e = np.hypot(*(np.roll(P, -1, axis=0) - P).T)
    assert gaps.max() <= 1 / 48 + e.max() / e.sum() + 1e-12
    assert len(idx) < 48 and {0, len(P) - 1} <= set(idx.tolist())  # the long sides' ends are taken
