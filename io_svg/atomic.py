"""Atomic output: a file appears complete under its name, or not at all.

Everything regmorph writes goes to a temporary file in the target's folder and
is renamed into place when complete, so a failed or interrupted run never
leaves a half-written file that ``make`` would take for a finished target.
``-`` means standard output.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile

from morphcore.errors import InputError

__all__ = ["atomic_write", "AtomicGroup"]


def _open_temp(path: str):
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise InputError(f"the output folder {folder} does not exist", source=path)
    fd, tmp = tempfile.mkstemp(prefix=".regmorph-", suffix=".tmp", dir=folder)
    return fd, tmp


def atomic_write(path: str, data: str | bytes) -> None:
    """Write ``data`` to ``path`` atomically (``-``: standard output)."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    if path == "-":
        sys.stdout.buffer.write(raw)
        sys.stdout.flush()
        return
    with AtomicGroup() as group:
        group.write(path, raw)


class AtomicGroup:
    """Write several files that land together: all renamed at the end, or none.

    Used for frame sequences: if any frame fails, no frame of the run is left.
    Temporary files are removed on any exception, KeyboardInterrupt included.
    """

    def __init__(self) -> None:
        self._pending: list[tuple[str, str]] = []

    def __enter__(self) -> "AtomicGroup":
        return self

    def write(self, path: str, data: str | bytes) -> None:
        raw = data.encode("utf-8") if isinstance(data, str) else data
        fd, tmp = _open_temp(path)
        self._pending.append((tmp, path))
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)

    def __exit__(self, exc_type, exc, tb) -> bool:
        if exc_type is None:
            try:
                for tmp, path in self._pending:
                    mode = 0o666 & ~_umask()
                    os.chmod(tmp, mode)
                    os.replace(tmp, path)
            except OSError as err:
                self._cleanup()
                raise InputError(f"cannot write the output: {err.strerror}", source=err.filename) from None
            self._pending.clear()
        else:
            self._cleanup()
        return False

    def _cleanup(self) -> None:
        for tmp, _ in self._pending:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        self._pending.clear()


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
