"""When Newton cannot close a frame, the CLI says so on stderr and in the report."""

from __future__ import annotations

import importlib
import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner

from cli.main import main
from morphcore.errors import SolverError

BAD = Path(__file__).resolve().parents[1] / "data" / "bad"
morph_module = importlib.import_module("morphcore.morph")


def test_fallback_is_reported(tmp_path, monkeypatch):
    real = morph_module.newton_close

    def batch(*args, **kwargs):
        raise SolverError("the closing solver did not converge at t = 0.5 (test)")

    def single(a, phi, *, times=None, **kwargs):
        if times is not None and np.isclose(times[0], 0.5):
            raise SolverError("the closing solver did not converge at t = 0.5: relative KKT residual 0.01")
        return real(a, phi, times=times, **kwargs)

    monkeypatch.setattr(morph_module, "close_interpolated", batch)
    try:  # the chunked fast path, when present, fails the same way
        frames_module = importlib.import_module("morphcore.frames")
        monkeypatch.setattr(frames_module, "solve_frames", batch)
    except ImportError:
        pass
    monkeypatch.setattr(morph_module, "newton_close", single)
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
