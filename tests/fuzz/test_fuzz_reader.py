"""Fuzzing the reader and the whole pipeline with structure-aware mutations of real SVGs.

``tests/io_svg/test_fuzz_read.py`` feeds the reader random bytes and blind byte
edits. These mutate real files (``tests/data/corpus``) where it hurts: numbers
swapped for extreme or malformed ones, fragments of hostile markup (entities,
CDATA, broken transforms, arcs, empty attributes) inserted, ranges deleted or
duplicated. Properties: the reader raises nothing but InputError (naming the
file); reading, sampling and morphing raise nothing but RegmorphError, and a
morph that succeeds is certified; the CLI exits 0 or 1 (never a traceback) and
leaves no output on failure.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from click.testing import CliRunner
from hypothesis import event, given
from hypothesis import strategies as st

from regmorph_cli.main import main
from io_svg.inputs import prepare_inputs
from io_svg.read import read_shape
from morphcore.errors import InputError, RegmorphError
from morphcore.pipeline import morph

from .conftest import examples

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus"
SEEDS = [p.read_bytes() for p in sorted(CORPUS.rglob("*.svg"))]
NUMBER = re.compile(rb"-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")

EXTREME_NUMBERS = [b"1e308", b"-1e308", b"1e-320", b"NaN", b"inf", b"-inf", b"0", b"-0", b"",
                   b"1e999", b"99999999999999999999999", b".", b"-", b"1e", b"0x10", b"1e-12",
                   b"1e12", b"1e200", b"3.4.5", b"+-1", b"1,2", b"\xff"]
FRAGMENTS = [
    b'<!DOCTYPE svg [<!ENTITY a "b">]>', b"&a;", b"&amp;", b"&#0;", b"&#x110000;",
    b'<g transform="scale(0)">', b"</g>", b'transform="matrix(1 2 3)"', b' transform="rotate(1e308)"',
    b' d=""', b"Z", b"z", b"M", b"A 0 0 0 1 1 0 0", b"a1e308 1 0 1 1 5 5", b"\x00", b"<![CDATA[", b"]]>",
    b"<?pi x?>", b"<!--", b"-->", b' viewBox="0 0 0 0"', b' width="-1"', b' width="1e400"',
    b' fill-rule="evenodd"', b' style="fill:url(#x);stroke-width:-3"', b'<text>t</text>',
    b'<image href="file:///etc/passwd"/>', b'<use href="#a"/>', b' id="a"', b' data-anchor="a"',
    b"<svg>", b"</svg>", b'<circle r="1e-300"/>', b'<rect width="1" height="0"/>',
    b'<polygon points="0,0 1,0 0,1 NaN"/>', b'<polyline points="0 0 1 0 1 1 0 0"/>',
    b' xmlns:x="urn:x" x:y="1"', b"\xef\xbb\xbf", b'<?xml version="1.0" encoding="utf-16"?>',
]


def _positions(data: bytes, pattern: bytes, after: bool) -> list[int]:
    return [m.end() if after else m.start() for m in re.finditer(re.escape(pattern), data)]


@st.composite
def mutated(draw, max_edits: int = 4) -> bytes:
    """A corpus file with a few edits that mostly keep it well-formed XML."""
    data = bytearray(draw(st.sampled_from(SEEDS)))
    for _ in range(draw(st.integers(1, max_edits))):
        kind = draw(st.sampled_from(["number"] * 5 + ["fragment"] * 3 + ["delete", "duplicate", "byte"]))
        size = max(len(data), 1)
        pos = draw(st.integers(0, size - 1))
        if kind == "number":
            found = list(NUMBER.finditer(bytes(data)))
            if found:
                m = found[draw(st.integers(0, len(found) - 1))]
                data[m.start():m.end()] = draw(st.sampled_from(EXTREME_NUMBERS))
        elif kind == "fragment":
            frag = draw(st.sampled_from(FRAGMENTS))
            # Put each kind of fragment where it means something: markup after a
            # tag, attributes inside a start tag, path commands inside d="...".
            if frag.startswith(b" "):
                spots = _positions(bytes(data), b"/>", after=False) + _positions(bytes(data), b"<path", True)
            elif frag[:1] in (b"<", b"&"):
                spots = _positions(bytes(data), b">", after=True)
            else:
                spots = _positions(bytes(data), b' d="', after=True)
            where = spots[draw(st.integers(0, len(spots) - 1))] if spots else pos
            data[where:where] = frag
        elif kind == "delete":
            del data[pos:pos + draw(st.integers(1, 40))]
        elif kind == "duplicate":
            span = bytes(data[pos:pos + draw(st.integers(1, 200))])
            data[pos:pos] = span
        elif data:
            data[pos % len(data)] = draw(st.integers(0, 255))
    return bytes(data)


@examples(300)
@given(mutated())
def test_fuzz_reader_raises_only_input_error(data):
    try:
        shape = read_shape(data, name="fuzz.svg")
    except InputError as exc:
        event("refused")
        assert exc.source == "fuzz.svg"
        assert str(exc).strip() and "\n" not in exc.message.strip()
        return
    event("read")
    assert shape.subpaths


@examples(150)
@given(mutated(max_edits=2), st.sampled_from(SEEDS), st.booleans())
def test_fuzz_pipeline_raises_only_documented_errors(data, other, as_source):
    src, tgt = ((("fuzz.svg", data), ("other.svg", other)) if as_source
                else (("other.svg", other), ("fuzz.svg", data)))
    try:
        inputs = prepare_inputs(src, tgt, samples=48, unpaired="shrink")
        results = [morph(pair.P0, pair.P1, np.linspace(0, 1, 4)) for pair in inputs.pairs]
    except RegmorphError as exc:
        event(f"refused: {type(exc).__name__}")
        return
    event("morphed")
    for m in results:
        assert m.certificates.all_regular


@examples(60)
@given(mutated(max_edits=2))
def test_fuzz_cli_never_crashes(tmp_path_factory, data):
    folder = tmp_path_factory.mktemp("cli")
    bad = folder / "fuzz.svg"
    bad.write_bytes(data)
    out = folder / "out.svg"
    ok = CORPUS / "bootstrap" / "square-fill.svg"
    result = CliRunner().invoke(main, ["morph", str(bad), str(ok), "-o", str(out), "--frames", "4",
                                       "--samples", "48", "-q"])
    assert result.exit_code in (0, 1), result.output
    assert isinstance(result.exception, (SystemExit, type(None))), repr(result.exception)
    if result.exit_code == 1:
        event("exit 1")
        assert result.stderr.startswith("Error: "), result.stderr
        assert len(result.stderr.strip().splitlines()) == 1
        assert not out.exists()
    else:
        event("exit 0")
        assert out.exists()
    assert [p.name for p in folder.iterdir() if p.name.startswith(".regmorph-")] == []
