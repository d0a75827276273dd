"""Atomic output: files land complete under their names, together, or not at all."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import io_svg.atomic as atomic
from io_svg.atomic import TEMP_PREFIX, AtomicGroup, atomic_open, atomic_write
from morphcore.errors import InputError

ROOT = Path(__file__).resolve().parents[2]


def _names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def _temps(folder: Path) -> list[str]:
    return [n for n in _names(folder) if n.startswith(TEMP_PREFIX)]


def test_write_lands_with_normal_permissions(tmp_path):
    target = tmp_path / "a.svg"
    atomic_write(str(target), "<svg/>")
    assert target.read_text() == "<svg/>"
    mask = os.umask(0)
    os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~mask
    assert _names(tmp_path) == ["a.svg"]


def test_overwrite_replaces_content(tmp_path):
    target = tmp_path / "a.svg"
    target.write_text("old")
    atomic_write(str(target), b"new")
    assert target.read_text() == "new"


@pytest.mark.parametrize("exc", [RuntimeError("boom"), KeyboardInterrupt()], ids=["error", "ctrl-c"])
def test_group_failing_midway_leaves_nothing(tmp_path, exc):
    (tmp_path / "f_0003.svg").write_text("previous run")
    with pytest.raises(type(exc)):
        with AtomicGroup() as group:
            for f in range(10):
                if f == 6:
                    raise exc
                group.write(str(tmp_path / f"f_{f:04d}.svg"), f"frame {f}")
    assert _names(tmp_path) == ["f_0003.svg"]
    assert (tmp_path / "f_0003.svg").read_text() == "previous run"


def test_failure_during_the_renames_takes_back_the_new_files(tmp_path, monkeypatch):
    real_replace = os.replace
    calls = []

    def flaky(src, dst):
        calls.append(dst)
        if len(calls) == 4:
            raise OSError(28, "No space left on device", src, None, dst)
        real_replace(src, dst)

    monkeypatch.setattr(atomic.os, "replace", flaky)
    with pytest.raises(InputError, match="No space left") as info:
        with AtomicGroup() as group:
            for f in range(6):
                group.write(str(tmp_path / f"f_{f}.svg"), "x")
    assert info.value.source == str(tmp_path / "f_3.svg")  # the target, never the temporary name
    assert _names(tmp_path) == []


def test_interrupt_during_the_renames_takes_back_the_new_files(tmp_path, monkeypatch):
    real_replace = os.replace
    calls = []

    def interrupted(src, dst):
        calls.append(dst)
        if len(calls) == 3:
            raise KeyboardInterrupt
        real_replace(src, dst)

    monkeypatch.setattr(atomic.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        with AtomicGroup() as group:
            for f in range(5):
                group.write(str(tmp_path / f"f_{f}.svg"), "x")
    assert _names(tmp_path) == []


def test_nested_groups_land_together(tmp_path):
    with pytest.raises(RuntimeError):
        with AtomicGroup():
            atomic_write(str(tmp_path / "anim.svg"), "a")  # joins the outer group
            assert _names(tmp_path) != ["anim.svg"]
            raise RuntimeError("the report failed")
    assert _names(tmp_path) == []
    with AtomicGroup():
        atomic_write(str(tmp_path / "anim.svg"), "a")
        atomic_write(str(tmp_path / "report.json"), "{}")
        assert _temps(tmp_path) and not (tmp_path / "anim.svg").exists()
    assert _names(tmp_path) == ["anim.svg", "report.json"]


def test_failed_inner_group_does_not_land_when_caught(tmp_path):
    with AtomicGroup():
        try:
            with AtomicGroup() as inner:
                inner.write(str(tmp_path / "half.svg"), "half")
                raise ValueError
        except ValueError:
            pass
        atomic_write(str(tmp_path / "good.svg"), "good")
    assert _names(tmp_path) == ["good.svg"]


def test_streaming_open(tmp_path):
    target = tmp_path / "big.bin"
    with atomic_open(str(target)) as fh:
        fh.write(b"x" * 10)
        assert not target.exists()
    assert target.read_bytes() == b"x" * 10
    with pytest.raises(KeyboardInterrupt):
        with atomic_open(str(tmp_path / "never.bin")) as fh:
            fh.write(b"partial")
            raise KeyboardInterrupt
    assert _names(tmp_path) == ["big.bin"]


@pytest.mark.parametrize(
    "target, match",
    [("missing/a.svg", "output folder .* does not exist"), (".", "is a folder")],
)
def test_bad_targets(tmp_path, target, match):
    with pytest.raises(InputError, match=match):
        atomic_write(str(tmp_path / target), "x")
    assert _names(tmp_path) == []


def test_stdout(capfdbinary):
    atomic_write("-", "to stdout")
    assert capfdbinary.readouterr().out == b"to stdout"


def test_sigterm_inside_a_group_removes_temporary_files(tmp_path):
    """SIGTERM arrives while temporary files exist: they are removed, exit 143."""
    script = textwrap.dedent(f"""
        import os, signal, sys
        sys.path.insert(0, {str(ROOT)!r})
        from io_svg.atomic import AtomicGroup
        with AtomicGroup() as group:
            for f in range(5):
                group.write(os.path.join({str(tmp_path)!r}, "f_%d.svg" % f), "x")
            os.kill(os.getpid(), signal.SIGTERM)
            for f in range(5, 10):  # never reached
                group.write(os.path.join({str(tmp_path)!r}, "f_%d.svg" % f), "x")
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=60)
    assert proc.returncode == 143, proc.stderr
    assert _names(tmp_path) == []
    # Outside a group the previous handler is back (the default: terminate).
    script2 = textwrap.dedent(f"""
        import signal, sys
        sys.path.insert(0, {str(ROOT)!r})
        from io_svg.atomic import AtomicGroup
        with AtomicGroup():
            pass
        assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    """)
    assert subprocess.run([sys.executable, "-c", script2], timeout=60).returncode == 0


class _FailingStdout:
    def __init__(self, exc):
        self.buffer = self
        self._exc = exc

    def write(self, data):
        raise self._exc

    def flush(self):
        pass

    def fileno(self):
        raise ValueError("no file descriptor")


@pytest.mark.parametrize("exc, match", [(BrokenPipeError(32, "Broken pipe"), "standard output was closed"),
                                        (OSError(28, "No space left on device"), "No space left")],
                         ids=["closed-pipe", "disk-full"])
def test_stdout_failures_become_input_errors(monkeypatch, exc, match):
    monkeypatch.setattr(sys, "stdout", _FailingStdout(exc))
    with pytest.raises(InputError, match=match) as info:
        atomic_write("-", "data")
    assert info.value.source == "-"


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_cli_stdout_to_a_full_disk():
    bad = ROOT / "tests" / "data" / "bad"
    with open("/dev/full", "wb") as full:
        proc = subprocess.run([sys.executable, "-c", "from regmorph_cli.main import main; main()", "morph",
                               str(bad / "ok-square.svg"), str(bad / "ok-circle.svg"), "-o", "-"],
                              stdout=full, stderr=subprocess.PIPE, text=True, timeout=120,
                              cwd=ROOT)
    assert proc.returncode == 1
    assert proc.stderr.strip().splitlines()[-1] == (
        "Error: -: cannot write to standard output (No space left on device)")
    assert "Traceback" not in proc.stderr
