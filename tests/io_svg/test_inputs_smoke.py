"""End-to-end checks of prepare_inputs on real corpus files."""

from pathlib import Path

import numpy as np
import pytest

from io_svg import prepare_inputs
from morphcore.errors import InputError
from morphcore.polygon import check_regular, turning_number

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus"
if not CORPUS.exists():  # before the copy lands, fall back on the shared corpus
    CORPUS = Path("/work/shared/corpus")
GLYPHS = CORPUS / "glyphs"


@pytest.mark.parametrize(
    "a, b, n_pairs",
    [
        (GLYPHS / "DejaVuSans_004f.svg", GLYPHS / "DejaVuSerif_004f.svg", 2),
        (GLYPHS / "DejaVuSans_0042.svg", GLYPHS / "DejaVuSerif_0042.svg", 3),
        (CORPUS / "simple-icons" / "c.svg", CORPUS / "bootstrap" / "check.svg", 1),
    ],
)
def test_pairs_are_ready_to_morph(a, b, n_pairs):
    m = prepare_inputs(a, b)
    assert len(m.pairs) == n_pairs
    for p in m.pairs:
        assert p.P0.shape == p.P1.shape and p.P0.shape[1] == 2
        assert p.s.shape == (len(p.P0),)
        assert np.all(np.diff(p.s) > 0)
        check_regular(p.P0)
        check_regular(p.P1)
        assert np.sign(turning_number(p.P0)) == np.sign(turning_number(p.P1))


def test_different_counts_morph_by_default_refused_on_request():
    a, b = GLYPHS / "DejaVuSans_0042.svg", GLYPHS / "DejaVuSerif_004f.svg"
    with pytest.raises(InputError, match="the nesting differs: the source has 1 outer contour and 2 holes and "
                                         "the target 1 outer contour and 1 hole; source subpath 1 has no partner"):
        prepare_inputs(a, b, unpaired="refuse")
    m = prepare_inputs(a, b)
    assert sorted(p.kind for p in m.pairs) == ["morph", "morph", "shrink"]
