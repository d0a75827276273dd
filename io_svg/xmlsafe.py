"""Parse untrusted SVG bytes safely.

Every SVG regmorph reads goes through :func:`parse_xml` first. It uses
defusedxml, so entity declarations of any kind (the "billion laughs" and
quadratic blow-up bombs, external entities such as
``<!ENTITY x SYSTEM "file:///etc/passwd">``) are refused as soon as the
parser meets the declaration: nothing is expanded, fetched or read. A plain
``<!DOCTYPE svg PUBLIC ...>`` line without entity declarations, common in files
exported by drawing programs, is accepted; its DTD is never fetched.

An internal DTD subset (``<!DOCTYPE svg [ ... ]>``) is refused outright, before
any of its declarations is read: besides entities it can declare attribute
defaults (``<!ATTLIST g a CDATA "...256 KB...">``) that expat copies into every
matching element, a blow-up defusedxml does not forbid.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

from defusedxml import DefusedXmlException
from defusedxml.ElementTree import DefusedXMLParser

from morphcore.errors import InputError, LimitError

__all__ = ["MAX_FILE_BYTES", "MAX_ELEMENTS", "read_bytes", "parse_xml"]

#: Largest SVG file regmorph reads (bytes). Real icons and glyphs are a few kB.
MAX_FILE_BYTES = 20 * 1024 * 1024
#: Most XML elements regmorph parses: refused while parsing, so that a file of
#: millions of empty elements costs neither seconds nor hundreds of MB.
MAX_ELEMENTS = 200_000


def read_bytes(path: str | os.PathLike, *, limit: int = MAX_FILE_BYTES) -> bytes:
    """Read a file's bytes, refusing files larger than ``limit``.

    Raises
    ------
    InputError
        If the file is missing, a directory or unreadable.
    LimitError
        If it is larger than ``limit`` bytes.
    """
    name = os.fspath(path)
    try:
        with open(name, "rb") as f:
            data = f.read(limit + 1)
    except FileNotFoundError:
        raise InputError("no such file; check the path", source=name) from None
    except IsADirectoryError:
        raise InputError("is a directory, not an SVG file", source=name) from None
    except OSError as exc:
        raise InputError(f"cannot read the file ({exc.strerror or exc})", source=name) from None
    check_size(data, name, limit)
    return data


def check_size(data: bytes, name: str, limit: int = MAX_FILE_BYTES) -> None:
    """Raise :class:`LimitError` if ``data`` is longer than ``limit`` bytes."""
    if len(data) > limit:
        raise LimitError(
            f"file is larger than the limit of {limit // (1024 * 1024)} MB "
            f"({limit} bytes); simplify or split it",
            source=name,
        )


class InternalSubsetForbidden(DefusedXmlException):
    """The document has an internal DTD subset (``<!DOCTYPE svg [ ... ]>``)."""


def _refuse_internal_subset(name, sysid, pubid, has_internal_subset):
    if has_internal_subset:
        raise InternalSubsetForbidden()


def _parser() -> DefusedXMLParser:
    """defusedxml's parser that also refuses an internal DTD subset as soon as it starts."""
    parser = DefusedXMLParser(target=ET.TreeBuilder(), forbid_dtd=False, forbid_entities=True,
                              forbid_external=True)
    parser.parser.StartDoctypeDeclHandler = _refuse_internal_subset
    return parser


#: Bytes fed to expat at a time. expat scans a token that spans chunks again from
#: its start with every chunk, so a 20 MB comment or path in 16 KB chunks
#: (iterparse's) costs minutes; in 1 MB chunks it costs a fraction of a second,
#: and at most a chunk's worth of elements is built past the element limit.
FEED_BYTES = 1 << 20


def _parse_counted(data: bytes, name: str) -> ET.Element:
    """defusedxml's parse, stopped with a LimitError past :data:`MAX_ELEMENTS` elements."""
    root = None
    count = 0
    pull = ET.XMLPullParser(events=("start",), _parser=_parser())

    def events():
        nonlocal root, count
        for _, elem in pull.read_events():
            if root is None:
                root = elem
            count += 1
            if count > MAX_ELEMENTS:
                raise LimitError(f"the document has more than the limit of {MAX_ELEMENTS} XML elements; "
                                 f"simplify it or extract the shape", source=name)

    for start in range(0, len(data), FEED_BYTES):
        pull.feed(data[start:start + FEED_BYTES])
        events()
    pull.close()
    events()
    if root is None:  # pragma: no cover - expat reports an empty document itself
        raise InputError("no XML element found; expected an SVG document", source=name)
    return root


def parse_xml(data: bytes, name: str = "<input>", *, limit: int = MAX_FILE_BYTES) -> ET.Element:
    """Parse SVG bytes into an ElementTree root, refusing entities and DTD tricks.

    Parameters
    ----------
    data : bytes
        The document.
    name : str
        File name for error messages.

    Returns
    -------
    xml.etree.ElementTree.Element
        The root element.

    Raises
    ------
    InputError
        Malformed XML, entity declarations, empty input.
    LimitError
        Input larger than ``limit`` bytes.

    Examples
    --------
    >>> parse_xml(b'<svg xmlns="http://www.w3.org/2000/svg"/>').tag
    '{http://www.w3.org/2000/svg}svg'
    """
    if isinstance(data, str):
        data = data.encode("utf-8")
    check_size(data, name, limit)
    if not data.strip():
        raise InputError("file is empty; expected an SVG document", source=name)
    try:
        return _parse_counted(data, name)
    except InputError:  # a limit, already worded (InputError is a ValueError too)
        raise
    except InternalSubsetForbidden:
        raise InputError(
            "refused: the document declares XML entities, external references, attribute defaults or "
            "other declarations in an internal DTD subset (<!DOCTYPE ... [ ... ]>); regmorph never "
            "expands or fetches them. Remove the [ ... ] part of the <!DOCTYPE>",
            source=name,
        ) from None
    except DefusedXmlException as exc:
        raise InputError(
            f"refused: the document declares XML entities or external references "
            f"({type(exc).__name__}); regmorph never expands or fetches them. "
            f"Remove the <!DOCTYPE ...> entity declarations",
            source=name,
        ) from None
    except ET.ParseError as exc:
        raise InputError(f"malformed XML ({exc}); expected an SVG document", source=name) from None
    except (ValueError, LookupError, RecursionError) as exc:  # bad encoding declarations etc.
        raise InputError(f"malformed XML ({exc}); expected an SVG document", source=name) from None
