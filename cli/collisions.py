"""Output names that collide, and frames an earlier run left behind.

Before any work, every output a command will write (``-o``, each frame of a
pattern, ``--report``, ``--filmstrip``) is compared with the others and with
the inputs, by the file it would really be: ``./a.svg``, ``dir/../a.svg``, a
symbolic link and a hard link to ``a.svg`` all name ``a.svg``. Two outputs on
one file, or an output on an input, is a usage mistake (exit 2): regmorph
never overwrites its own input and never writes two results into one file.

After a frame sequence is written, frames of the same pattern numbered past
the new last frame (from an earlier, longer run) are said in a note, or
removed with ``morph --clean``.
"""

from __future__ import annotations

import os

from .common import UsageProblem

__all__ = ["check_collisions", "stale_frames", "MAX_STALE_SCAN"]

#: Most frame numbers past the last one looked at for stale frames.
MAX_STALE_SCAN = 1_000_000


def _key(path: str):
    """What ``path`` really names: (device, inode) of an existing file, else its real path."""
    real = os.path.realpath(path)
    try:
        st = os.stat(real)
    except OSError:
        return ("path", real)
    return ("inode", st.st_dev, st.st_ino)


def check_collisions(inputs, outputs, frames=()) -> None:
    """Refuse (exit 2) outputs that name one file, or an output that is an input.

    Parameters
    ----------
    inputs : iterable of str
        Input paths (``-`` is skipped).
    outputs : iterable of (str, str or None)
        ``(option, path)`` of each single output (``-`` and None are skipped).
    frames : sequence of str
        The file names of a frame pattern (written by ``-o``).
    """
    seen: dict = {}
    for path in inputs:
        if path != "-":
            seen.setdefault(_key(path), ("the input", path))
    singles = [(opt, p) for opt, p in outputs if p not in (None, "-")]
    for opt, path in singles:
        key = _key(path)
        if key in seen:
            what, other = seen[key]
            if what == "the input":
                raise UsageProblem(f"{opt} names the input file {other}; regmorph never overwrites its "
                                   f"inputs, give another name", source=path)
            raise UsageProblem(f"{opt} and {what} name the same file; give them different names", source=path)
        seen[key] = (opt, path)
    if not frames:
        return
    # Only frames whose name could be one of the files seen so far need a look.
    names = {os.path.basename(p) for _, p in seen.values()}
    for key in list(seen):
        if key[0] == "path":
            names.add(os.path.basename(key[1]))
    for name in frames:
        if os.path.basename(name) in names or os.path.lexists(name):  # an old frame may be a link
            key = _key(name)
            if key in seen:
                what, other = seen[key]
                what = f"the input file {other}" if what == "the input" else what
                raise UsageProblem(f"frame {name} of the -o pattern is {what}; give them different names",
                                   source=name)


def stale_frames(pattern: str, count: int) -> list[str]:
    """Existing files ``pattern % i`` for i = count, count + 1, ... (up to the first gap)."""
    out = []
    for i in range(count, count + MAX_STALE_SCAN):
        name = pattern % i
        if not os.path.lexists(name):
            break
        out.append(name)
    return out
