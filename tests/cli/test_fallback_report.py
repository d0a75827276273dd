"""When Newton cannot close a frame, the CLI says so on stderr and in the report."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from regmorph_cli.main import main

from ..morphcore.common import break_newton

BAD = Path(__file__).resolve().parents[1] / "data" / "bad"


def test_fallback_is_reported(tmp_path, monkeypatch):
    break_newton(monkeypatch, [0.5])
    out, report = tmp_path / "out.svg", tmp_path / "report.json"
    result = CliRunner().invoke(main, ["morph", str(BAD / "ok-square.svg"), str(BAD / "ok-circle.svg"),
                                       "--frames", "5", "--samples", "40", "-o", str(out),
                                       "--report", str(report)])
    assert result.exit_code == 0, result.output
    assert "Note: " in result.stderr and "ECOS" in result.stderr
    data = json.loads(report.read_text())
    (pair,) = data["pairs"]
    assert [rec["t"] for rec in pair["fallback"]] == [0.5]
    assert "did not converge" in pair["fallback"][0]["newton"]
    assert pair["all_regular"] is True
