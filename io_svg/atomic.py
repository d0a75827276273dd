"""Atomic output: a file appears complete under its name, or not at all.

Everything regmorph writes goes to a temporary file in the target's folder and
is renamed into place when complete, so a failed or interrupted run never
leaves a half-written file that ``make`` would take for a finished target.
``-`` means standard output.

A group of files (a frame sequence, an animation with its report) is written
to temporary files first and renamed only once every one of them is complete:
if any write fails, or the run is interrupted (Ctrl-C, or SIGTERM while the
group is open), every temporary file is removed and none of the targets
appears. A failure during the final renames removes the targets this group
had already created, so a frame sequence is never left half-renamed either.

Groups nest: a group opened while another is open (in the same thread) joins
it, so a command that wraps all its writing in one group (animation, report,
filmstrip) lands every file together or none, while each writer keeps using
:func:`atomic_write` on its own.
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
import signal
import sys
import threading

from morphcore.errors import InputError

__all__ = ["TEMP_PREFIX", "TEMP_SUFFIX", "atomic_write", "atomic_open", "AtomicGroup", "folder_syncs_deferred"]

#: Temporary files are named ``.regmorph-XXXXXXXX.tmp`` in the target's folder.
TEMP_PREFIX = ".regmorph-"
TEMP_SUFFIX = ".tmp"


def _temp_folder(path: str) -> str:
    """The folder a temporary file for ``path`` goes in, checked to be usable."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise InputError(f"the output folder {folder} does not exist; create it first", source=path)
    if os.path.isdir(path):
        raise InputError("is a folder; give a file name for the output", source=path)
    return folder


def _create_temp(folder: str, path: str, register) -> tuple[int, str]:
    """Create a new temporary file in ``folder``, registering its name *first*.

    The name is passed to ``register`` before the file exists, so an interrupt
    at any moment leaves either no file or a file the group knows to remove
    (a name registered in vain is simply not found at clean-up).
    """
    for _ in range(100):
        tmp = os.path.join(folder, f"{TEMP_PREFIX}{secrets.token_hex(6)}{TEMP_SUFFIX}")
        register(tmp)
        try:
            return os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600), tmp
        except FileExistsError:
            continue
        except OSError as err:
            raise InputError(
                f"cannot create a file in {folder} ({err.strerror or err}); check its permissions",
                source=path,
            ) from None
    raise InputError(f"cannot find a free temporary name in {folder}", source=path)


def atomic_write(path: str, data: str | bytes) -> None:
    """Write ``data`` to ``path`` atomically (``-``: standard output).

    Examples
    --------
    >>> import os, tempfile
    >>> d = tempfile.mkdtemp()
    >>> atomic_write(os.path.join(d, "a.txt"), "hello")
    >>> sorted(os.listdir(d))
    ['a.txt']
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data
    if path == "-":
        with _stdout_errors():
            write_stdout(raw)
        return
    with AtomicGroup() as group:
        group.write(path, raw)


def write_stdout(raw: bytes) -> None:
    """Write all of ``raw`` to standard output, or raise OSError.

    Goes to the file descriptor itself, checking every count: a pipe whose
    reader stops early (``| head -c 10``) can take part of a large write and
    then close, and the buffered writer would report nothing. A closed
    standard output (``>&-``) is an error too.
    """
    if sys.stdout is None:
        raise OSError(errno.EBADF, "standard output is closed")
    sys.stdout.flush()
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # not a real file (a test runner's buffer)
        sys.stdout.buffer.write(raw)
        sys.stdout.flush()
        return
    view = memoryview(raw)
    while view:
        n = os.write(fd, view[:1 << 20])
        if n <= 0:
            raise OSError(errno.EIO, "short write")
        view = view[n:]


class _Stdout:
    """A binary file object on standard output whose writes are all-or-error (:func:`write_stdout`)."""

    def write(self, data) -> int:
        write_stdout(bytes(data))
        return len(data)

    def flush(self) -> None:
        pass


@contextlib.contextmanager
def _stdout_errors():
    """Standard output that fails (full disk, closed pipe) becomes an InputError naming ``-``."""
    try:
        yield
    except BrokenPipeError:
        # The reader went away (``| head``): point stdout at /dev/null so that
        # Python's final flush does not complain a second time.
        with contextlib.suppress(OSError, ValueError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        raise InputError("standard output was closed before everything was written "
                         "(the reading program stopped early)", source="-") from None
    except OSError as err:
        raise InputError(f"cannot write to standard output ({err.strerror or err})", source="-") from None


@contextlib.contextmanager
def atomic_open(path: str):
    """A binary file object for ``path`` that lands atomically when the block ends.

    For writers that stream (Pillow, chunked animations). ``-`` yields standard
    output's buffer.
    """
    if path == "-":
        with _stdout_errors():
            yield _Stdout()
        return
    with AtomicGroup() as group, group.open(path) as fh:
        yield fh


class AtomicGroup:
    """Write several files that land together: all renamed at the end, or none.

    Used for frame sequences: if any frame fails, no frame of the run is left.
    Temporary files are removed on any exception, KeyboardInterrupt included;
    while the group is open in the main thread, SIGTERM, SIGHUP and SIGQUIT
    (when nobody else handles them) become ``SystemExit(128 + signal)`` so that
    the same clean-up runs.

    Existing targets are kept until the whole group is in place: each is
    hard-linked to a backup before it is replaced, and if a rename fails half
    way the replaced targets get their old files back and the new ones go.
    Every file is fsync'ed before its rename and every folder after, so a
    landed group survives a crash of the machine too. What each one is for: the
    rename is what keeps a partial file from ever appearing under the target's
    name; the file's fsync keeps that true across a crash of the machine (without
    it the renamed name could reach the disk before the data, a truncated file);
    the folder's fsync only makes the new name itself durable (without it a crash
    can bring back the old file, never a partial one). So the folders' fsyncs may
    be collected and done once each later (:func:`folder_syncs_deferred`, used by
    ``regmorph batch``); the files' may not.
    """

    def __init__(self) -> None:
        self._pending: list[tuple[str, str]] = []
        self._old_handlers: dict = {}
        self._outer: AtomicGroup | None = None
        self._mine: list[str] = []  # temporary files this group (nested or not) made

    def __enter__(self) -> "AtomicGroup":
        stack = _open_groups()
        self._outer = stack[0] if stack else None
        stack.append(self)
        if self._outer is None and threading.current_thread() is threading.main_thread():
            for sig in _TERMINATING:
                with contextlib.suppress(ValueError, OSError):
                    if signal.getsignal(sig) in (signal.SIG_DFL, None):  # the CLI may handle them itself
                        self._old_handlers[sig] = signal.signal(sig, _terminate)
        return self

    def write(self, path: str, data: str | bytes) -> None:
        """Write the whole of ``data`` to a temporary file standing in for ``path``."""
        raw = data.encode("utf-8") if isinstance(data, str) else data
        with self.open(path) as fh:
            fh.write(raw)

    @contextlib.contextmanager
    def open(self, path: str):
        """A binary file object standing in for ``path`` until the group ends."""
        folder = _temp_folder(path)
        owner = self._outer or self

        def register(tmp: str) -> None:
            owner._pending.append((tmp, path))
            self._mine.append(tmp)

        with _signals_deferred():
            fd, tmp = _create_temp(folder, path, register)
        try:
            with os.fdopen(fd, "wb") as fh:
                yield fh
                fh.flush()
                if FSYNC:
                    os.fsync(fh.fileno())  # the data is on disk before the name points at it
        except OSError as err:
            raise InputError(f"cannot write the output ({err.strerror or err})", source=path) from None

    def __exit__(self, exc_type, exc, tb) -> bool:
        stack = _open_groups()
        if self in stack:
            stack.remove(self)
        if self._outer is not None:  # nested: the outermost group commits
            if exc_type is not None:
                with _signals_deferred():  # a second Ctrl-C must not strand files taken off the list
                    mine = set(self._mine)
                    self._outer._pending[:] = [(t, p) for t, p in self._outer._pending if t not in mine]
                    for tmp in mine:
                        with contextlib.suppress(OSError):
                            os.unlink(tmp)
            return False
        try:
            if exc_type is None:
                with _signals_deferred():  # no signal between the first rename and the last
                    self._commit()
            else:
                self._cleanup()
        finally:
            self._restore_signals()
        return False

    def _commit(self) -> None:
        mode = 0o666 & ~_umask()
        created: list[str] = []  # targets this group made that did not exist before
        backups: list[tuple[str, str]] = []  # (backup, target) of targets that existed
        try:
            for tmp, path in self._pending:
                os.chmod(tmp, mode)
                if os.path.lexists(path):
                    backups.append((_backup(path), path))
                else:
                    created.append(path)
                os.replace(tmp, path)
        except BaseException as err:
            # Failed half way through the renames: take back what this run
            # created and give the replaced targets their old files back, so
            # that the group is either all new or all as before.
            for path in created:
                with contextlib.suppress(OSError):
                    os.unlink(path)
            for backup, path in backups:
                with contextlib.suppress(OSError):
                    os.replace(backup, path)
                with contextlib.suppress(OSError):  # a link to the same file: rename left it
                    os.unlink(backup)
            # Name the target, never the temporary file, in the message.
            target = next((p for t, p in self._pending if err is not None
                           and t == getattr(err, "filename", None)), None)
            self._cleanup()
            if isinstance(err, OSError):
                raise InputError(f"cannot write the output ({err.strerror or err})",
                                 source=target or err.filename2 or err.filename) from None
            raise
        for backup, _ in backups:
            with contextlib.suppress(OSError):
                os.unlink(backup)
        if FSYNC:
            folders = {os.path.dirname(os.path.abspath(p)) for _, p in self._pending}
            deferred = getattr(_local, "deferred_folders", None)
            if deferred is not None:
                deferred.update(folders)
            else:
                for folder in sorted(folders):
                    _fsync_folder(folder)
        self._pending.clear()

    def _cleanup(self) -> None:
        with _signals_deferred():  # a second Ctrl-C does not stop the clean-up half way
            for tmp, _ in self._pending:
                with contextlib.suppress(OSError):
                    os.unlink(tmp)
            self._pending.clear()

    def _restore_signals(self) -> None:
        for sig, handler in self._old_handlers.items():
            with contextlib.suppress(ValueError, OSError, TypeError):
                signal.signal(sig, handler)
        self._old_handlers = {}


#: fsync every file before its rename and its folder after (off only for benchmarks of other stages).
FSYNC = True


def _backup(path: str) -> str:
    """A hard link to the existing ``path`` under a temporary name."""
    folder = os.path.dirname(os.path.abspath(path))
    for _ in range(100):
        backup = os.path.join(folder, f"{TEMP_PREFIX}{secrets.token_hex(6)}{TEMP_SUFFIX}")
        try:
            os.link(path, backup, follow_symlinks=False)
            return backup
        except FileExistsError:
            continue
        except OSError:  # no hard links here: move it aside instead (the name is briefly absent)
            os.replace(path, backup)
            return backup
    raise InputError(f"cannot find a free temporary name in {folder}", source=path)


@contextlib.contextmanager
def folder_syncs_deferred():
    """Within the block, groups that land leave their folders' fsyncs to its end, where each
    folder is fsync'ed once (however the block ends). Each file is still fsync'ed before its
    rename, so no partial file appears, crash or not (see :class:`AtomicGroup`); what waits
    is only the durability of the new names, until the block ends."""
    outer = getattr(_local, "deferred_folders", None)
    if outer is not None:  # nested: the outermost block syncs
        yield
        return
    _local.deferred_folders = folders = set()
    try:
        yield
    finally:
        _local.deferred_folders = None
        for folder in sorted(folders):
            _fsync_folder(folder)


def _fsync_folder(folder: str) -> None:
    with contextlib.suppress(OSError):  # some file systems cannot open or sync a folder
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


_local = threading.local()
_TERMINATING = tuple(getattr(signal, n) for n in ("SIGTERM", "SIGHUP", "SIGQUIT") if hasattr(signal, n))
_DEFERRED = {signal.SIGINT, *_TERMINATING}


@contextlib.contextmanager
def _signals_deferred():
    """Hold SIGINT, SIGTERM, SIGHUP and SIGQUIT until the block ends (where the platform allows)."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, _DEFERRED)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _open_groups() -> list:
    if not hasattr(_local, "groups"):
        _local.groups = []
    return _local.groups


def _terminate(signum, frame):  # SIGTERM, SIGHUP or SIGQUIT while temporary files exist
    raise SystemExit(128 + signum)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
