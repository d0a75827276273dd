"""Big jobs stream (cli/stream.py): same files as the one-shot path, bounded blocks."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

import morphcore.frames as frames_module
from regmorph_cli.main import main

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
STAR = SAMPLES / "bootstrap-star-fill.svg"
PENTAGON = SAMPLES / "bootstrap-pentagon-fill.svg"
O_SANS = SAMPLES / "dejavusans-O.svg"  # two subpaths: the hole is a second pair
O_SERIF = SAMPLES / "dejavuserif-O.svg"


def _run(args):
    result = CliRunner().invoke(main, ["morph", *map(str, args), "--samples", "400"])  # enough to stream
    assert result.exit_code == 0, result.output
    return result


@pytest.mark.parametrize("src,tgt", [(STAR, PENTAGON), (O_SANS, O_SERIF)])
@pytest.mark.parametrize("extra", [[], ["--easing", "ease-in-out", "--loop", "once"]])
def test_streamed_animation_equals_one_shot(tmp_path, monkeypatch, src, tgt, extra):
    one = tmp_path / "one.svg"
    _run([src, tgt, "-o", one, "--frames", 24, "-q", *extra, "--report", tmp_path / "one.json"])
    calls = []
    real = frames_module.iter_morph

    def spy(*args, **kwargs):
        calls.append(kwargs.get("block_values"))
        return real(*args, **kwargs)

    monkeypatch.setattr(frames_module, "STREAM_VALUES", 3000)  # a few frames per block
    monkeypatch.setattr(frames_module, "iter_morph", spy)
    two = tmp_path / "two.svg"
    _run([src, tgt, "-o", two, "--frames", 24, "-q", *extra, "--report", tmp_path / "two.json"])
    assert calls, "the streaming path was not taken"
    assert two.read_text() == one.read_text()
    r1 = json.loads((tmp_path / "one.json").read_text())
    r2 = json.loads((tmp_path / "two.json").read_text())
    assert r2["all_regular"] and r2["frames"] == 24
    for p1, p2 in zip(r1["pairs"], r2["pairs"]):
        assert [c["turning_number"] for c in p2["certificates"]] == [c["turning_number"] for c in p1["certificates"]]
        assert [c["regular"] for c in p2["certificates"]] == [True] * 24


def test_streamed_frame_sequence_equals_one_shot(tmp_path, monkeypatch):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    _run([STAR, PENTAGON, "-o", tmp_path / "a" / "f_%03d.svg", "--frames", 9, "-q"])
    monkeypatch.setattr(frames_module, "STREAM_VALUES", 1000)
    _run([STAR, PENTAGON, "-o", tmp_path / "b" / "f_%03d.svg", "--frames", 9, "-q"])
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "b").iterdir()) and len(names) == 9
    for name in names:
        assert (tmp_path / "b" / name).read_text() == (tmp_path / "a" / name).read_text()


def test_ping_pong_keeps_the_one_shot_path(tmp_path, monkeypatch):
    monkeypatch.setattr(frames_module, "STREAM_VALUES", 1000)
    monkeypatch.setattr(frames_module, "iter_morph", lambda *a, **k: pytest.fail("streamed"))
    _run([STAR, PENTAGON, "-o", tmp_path / "p.svg", "--frames", 5, "-q", "--loop", "pingpong"])
