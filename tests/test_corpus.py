"""Corpus test: every real file is read and morphed to a partner of its kind.

Files come from ``tests/data/corpus`` (a copy of ``../shared/corpus``, see its
README for sources and licences). Icons (simple-icons and bootstrap-icons) are
morphed to the next icon in sorted order, glyphs to the next glyph with the same
number of contours (cyclically, so every file is a source once and a target
once). Every frame of every morph must be certified regular. Nothing is
skipped: a file that cannot be read or morphed fails the test by name.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from io_svg import prepare_inputs, read_shape
from io_svg.pairing import describe
from io_svg.sample import Curve
from morphcore import morph

CORPUS = Path(__file__).resolve().parent / "data" / "corpus"
#: Frame times of every corpus morph (inputs themselves included).
TIMES = np.linspace(0.0, 1.0, 9)
#: Uniform samples per subpath: fewer than the CLI default, to keep the test quick.
SAMPLES = 200


def _kind(path: Path) -> tuple:
    """What a partner must share: the folder kind, and per subpath (sorted by
    nesting depth) the depth and |turning number| (Whitney-Graustein: a regular
    homotopy keeps the turning number, and the orientation fix takes care of sign)."""
    shape = read_shape(path)
    folder = "glyph" if path.parent.name == "glyphs" else "icon"
    if len(shape.subpaths) == 1:
        depths = [0]
    else:
        depths = [d.depth for d in describe(shape.subpaths)]
    taus = [abs(Curve(p).turning.turning_number) for p in shape.subpaths]
    return (folder, tuple(sorted(zip(depths, taus))))


def _partners() -> list[tuple[Path, Path]]:
    groups: dict[tuple, list[Path]] = {}
    for f in sorted(CORPUS.rglob("*.svg")):
        groups.setdefault(_kind(f), []).append(f)
    jobs = []
    for group in groups.values():
        # cyclic: every file is a source once and a target once. A file alone of
        # its kind is morphed to itself (the morph is then the identity).
        jobs += [(group[i], group[(i + 1) % len(group)]) for i in range(len(group))]
    return jobs


@pytest.mark.corpus
def test_every_corpus_file_morphs_regularly():
    files = sorted(CORPUS.rglob("*.svg"))
    assert files, f"no corpus files under {CORPUS}"
    read = {f: read_shape(f) for f in files}
    jobs = _partners()
    failures = []
    morphed: set[Path] = set()
    frames = 0
    for a, b in jobs:
        try:
            inputs = prepare_inputs(a, b, samples=SAMPLES)
            for pair in inputs.pairs:
                m = morph(pair.P0, pair.P1, TIMES)
                if not m.certificates.all_regular:
                    bad = np.flatnonzero(~m.certificates.regular)
                    failures.append(f"{a.name} -> {b.name} {pair.label}: frames {bad.tolist()} not regular")
                frames += len(TIMES)
            morphed.update((a, b))
        except Exception as exc:  # report every failing pair by name, not just the first
            failures.append(f"{a.name} -> {b.name}: {type(exc).__name__}: {exc}")
    print(f"\ncorpus: {len(read)} files read, {len(morphed)} morphed in {len(jobs)} morphs, {frames} frames")
    assert not failures, "\n".join(failures)
    assert set(files) == morphed, f"not morphed: {sorted(str(f) for f in set(files) - morphed)}"
