"""Interrupted or failing runs leave no frames and no temporary files; make sees a failure."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

import io_svg.write
from regmorph_cli.main import main

from .limited import wait_until_writing
from morphcore.errors import RegmorphError

ROOT = Path(__file__).resolve().parents[2]
BAD = ROOT / "tests" / "data" / "bad"
OK = BAD / "ok-square.svg"
CIRCLE = BAD / "ok-circle.svg"
REGMORPH = [sys.executable, "-c", "from regmorph_cli.main import main; main()"]


def _failing_writer(exc, at=5):
    real = io_svg.write.static_svg

    def writer(shapes, frame, **kw):
        if frame == at:
            raise exc
        return real(shapes, frame, **kw)

    return writer


@pytest.mark.parametrize(
    "exc, message, code",
    [(RegmorphError("disk on fire"), "Error: disk on fire", 1),
     (KeyboardInterrupt(), "Error: interrupted (SIGINT); existing outputs were left as they were", 130)],
    ids=["error", "ctrl-c"],
)
def test_frame_sequence_failing_midway_leaves_no_frames(tmp_path, monkeypatch, exc, message, code):
    monkeypatch.setattr(io_svg.write, "static_svg", _failing_writer(exc))
    result = CliRunner().invoke(main, ["morph", str(OK), str(CIRCLE), "--frames", "12",
                                       "-o", str(tmp_path / "f_%03d.svg")])
    assert result.exit_code == code
    assert result.stderr.strip().splitlines()[-1] == message
    assert list(tmp_path.iterdir()) == []


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_a_long_run_leaves_no_temporary_files(tmp_path, sig):
    out = tmp_path / "frames"
    out.mkdir()
    proc = subprocess.Popen(
        REGMORPH + ["morph", str(OK), str(CIRCLE), "--frames", "3000", "--samples", "300", "-q",
                    "-o", str(out / "f_%04d.svg")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=_env(), cwd=tmp_path,
    )
    try:
        # Wait until frames are being written (temporary files exist), then interrupt.
        wait_until_writing(proc, out)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode != 0
    assert b"Traceback" not in err
    assert os.listdir(out) == []


MAKEFILE = """\
out.svg: bad.svg ok.svg
\t{regmorph} morph bad.svg ok.svg -o out.svg
"""


@pytest.mark.skipif(shutil.which("make") is None, reason="needs make")
@pytest.mark.parametrize("bad", ["text-only.svg", "billion-laughs.svg", "cusp.svg", "pentagram.svg"])
def test_makefile_rule_fails_without_output(tmp_path, bad):
    """Issue 7, done when: a Makefile rule on a bad input fails and leaves no target."""
    regmorph = ROOT / ".venv" / "bin" / "regmorph"
    if not regmorph.exists():
        pytest.skip("needs the installed .venv/bin/regmorph (make install)")
    shutil.copy(BAD / bad, tmp_path / "bad.svg")
    shutil.copy(OK, tmp_path / "ok.svg")
    (tmp_path / "rules.mk").write_text(MAKEFILE.format(regmorph=regmorph))
    proc = subprocess.run(["make", "-f", "rules.mk"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode != 0
    errors = [line for line in proc.stderr.splitlines() if line.startswith("Error: bad.svg: ")
              or line.startswith("Error: ok.svg: ")]
    assert len(errors) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out.svg").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.svg", "ok.svg", "rules.mk"]
