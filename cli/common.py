"""Helpers shared by the subcommands: reading inputs, one place for `-`."""

from __future__ import annotations

import os
import sys

from morphcore.errors import InputError, LimitError

__all__ = ["read_input", "check_vertex_limit"]


#: Inputs up to this size are checked for XML safety as soon as they are read,
#: before the heavy SVG modules load, so that a bomb is refused at once.
EARLY_CHECK_BYTES = 1 << 20


def read_input(path: str):
    """``(name, bytes)`` for ``-`` and for small files, else the path as given.

    A small input is read here and parsed once by the safe XML parser: an
    entity bomb, an external entity or malformed XML is refused at once, before
    svgpathtools and scipy are imported. The reader then takes those bytes
    (and parses them again into its own tree; the parse is cheap at this size).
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
        return (path, data)  # the reader takes the bytes read here: one read per file
    return path


def _early_check(data: bytes, name: str) -> None:
    if len(data) <= EARLY_CHECK_BYTES:
        from io_svg.xmlsafe import parse_xml  # light: defusedxml and the standard library

        parse_xml(data, name)




def check_vertex_limit(frames: int, vertices: int, limit: int, source: str, what: str = "") -> None:
    """Refuse ``frames`` frames of ``vertices`` vertices above ``limit`` (LimitError, with the limit)."""
    total = frames * vertices
    if total > limit:
        raise LimitError(
            f"{frames} frames of {vertices} vertices is {total} vertices, above the limit "
            f"of {limit}{what}; use fewer --frames or --samples",
            source=source,
        )
