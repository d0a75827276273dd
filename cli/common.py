"""Helpers shared by the subcommands: reading inputs, one place for `-`."""

from __future__ import annotations

import os
import sys

from morphcore.errors import InputError

__all__ = ["read_input"]


def read_input(path: str):
    """A file path as given, or ``("<stdin>", bytes)`` for ``-``."""
    if path == "-":
        return ("<stdin>", sys.stdin.buffer.read())
    if not os.path.exists(path):
        raise InputError("no such file; check the path", source=path)
    return path


