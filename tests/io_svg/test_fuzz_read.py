"""Fuzzing the reader: random bytes and mutated real SVGs raise only InputError."""

import os
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from io_svg import prepare_inputs
from io_svg.read import read_shape
from morphcore.errors import InputError

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus"
SEEDS = [p.read_bytes() for p in sorted(CORPUS.rglob("*.svg"))[::10]]
#: Examples per property: hundreds in ``make test``, thousands under ``make fuzz``.
EXAMPLES = 3000 if os.environ.get("HYPOTHESIS_PROFILE") == "fuzz" else 200


def _read_or_input_error(data: bytes) -> None:
    try:
        read_shape(data, name="fuzz.svg")
    except InputError as exc:
        assert exc.source == "fuzz.svg"


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(max_size=400))
def test_random_bytes(data):
    _read_or_input_error(data)


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(SEEDS), st.lists(st.tuples(st.integers(0, 10_000), st.integers(0, 6),
                                                   st.binary(min_size=0, max_size=4)), max_size=6))
def test_mutated_real_files(seed, edits):
    data = bytearray(seed)
    for pos, cut, insert in edits:
        pos %= max(len(data), 1)
        data[pos:pos + cut] = insert
    _read_or_input_error(bytes(data))


PATH_ALPHABET = "MmLlHhVvCcSsQqTtAaZz0123456789.-+e, "


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(PATH_ALPHABET, max_size=80))
def test_random_path_data_through_prepare_inputs(d):
    doc = f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>'.encode()
    try:
        prepare_inputs(("a.svg", doc), ("b.svg", doc), samples=16)
    except InputError:
        pass
