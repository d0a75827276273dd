"""Helpers shared by the subcommands: reading inputs, one place for `-`."""

from __future__ import annotations

import os
import sys

from morphcore.errors import InputError

__all__ = ["read_input"]


#: Inputs up to this size are checked for XML safety as soon as they are read,
#: before the heavy SVG modules load, so that a bomb is refused at once.
EARLY_CHECK_BYTES = 1 << 20


def read_input(path: str):
    """A file path as given, or ``("<stdin>", bytes)`` for ``-``.

    A small input is also parsed once by the safe XML parser right away: an
    entity bomb, an external entity or malformed XML is refused here, before
    svgpathtools and scipy are imported (the full read parses it again).
    """
    if path == "-":
        data = sys.stdin.buffer.read()
        _early_check(data, "<stdin>")
        return ("<stdin>", data)
    if not os.path.exists(path):
        raise InputError("no such file; check the path", source=path)
    if os.path.isfile(path) and os.path.getsize(path) <= EARLY_CHECK_BYTES:
        try:
            with open(path, "rb") as fh:
                data = fh.read()
        except OSError:
            return path  # the reader reports it with its own message
        _early_check(data, path)
    return path


def _early_check(data: bytes, name: str) -> None:
    if len(data) <= EARLY_CHECK_BYTES:
        from io_svg.xmlsafe import parse_xml  # light: defusedxml and the standard library

        parse_xml(data, name)


