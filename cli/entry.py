"""The ``regmorph`` console script: signals are handled from its first line.

Importing the commands (click, numpy, ...) takes a noticeable part of a
second; a Ctrl-C in that time would otherwise print a traceback. Nothing has
been read or written yet, so the run just stops with the line and the exit
status every interrupted command gives (128 + the signal: 130 for SIGINT,
143 for SIGTERM); from then on :class:`regmorph_cli.main.LazyGroup` handles
them, with the clean-up of a run.
"""

from __future__ import annotations

import os
import signal

__all__ = ["run"]

#: Signals that stop a run while it is still starting.
EARLY = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT") if hasattr(signal, name))


def _stop(signum, frame):
    line = f"Error: interrupted ({signal.Signals(signum).name}); existing outputs were left as they were\n"
    os.write(2, line.encode())
    os._exit(128 + signum)


def _import_main():
    from .main import main

    return main


def run():
    """Import the command group with :data:`EARLY` signals stopping the start, then run it."""
    previous = {sig: signal.signal(sig, _stop) for sig in EARLY}
    main = _import_main()
    for sig, handler in previous.items():
        signal.signal(sig, handler)
    return main()
