"""XML safety, checked from outside: bombs are refused fast, nothing is fetched or read.

The parser's own tests (``test_xmlsafe.py``) check the messages; these check the
promises behind them: a refusal takes milliseconds, and while a hostile
document is parsed no file is opened and no connection is made (an audit hook
records every ``open`` and ``socket.connect``; a local HTTP server records
every request).
"""

from __future__ import annotations

import http.server
import sys
import threading
import time
from pathlib import Path

import pytest

from io_svg.read import read_shape
from morphcore.errors import InputError

BAD = Path(__file__).resolve().parents[1] / "data" / "bad"
NS = b'xmlns="http://www.w3.org/2000/svg"'
SQUARE = b'<path d="M0 0 H10 V10 H0 Z"/>'

_recording: list | None = None


def _audit(event, args):
    if _recording is not None and event in ("open", "socket.connect", "urllib.Request"):
        _recording.append((event, args))


sys.addaudithook(_audit)


class _Recorder(http.server.BaseHTTPRequestHandler):
    requests: list = []

    def do_GET(self):  # pragma: no cover - must never be called
        type(self).requests.append(self.path)
        self.send_response(200)
        self.end_headers()
        self.wfile.write(b'<!ENTITY x "fetched">')

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def server():
    httpd = http.server.HTTPServer(("127.0.0.1", 0), _Recorder)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()


def _hostile(url: str, secret: Path) -> dict[str, bytes]:
    svg = b"<svg " + NS + b">" + SQUARE
    return {
        "external-file-entity": b'<!DOCTYPE svg [<!ENTITY x SYSTEM "file://' + str(secret).encode()
                                + b'">]>' + svg + b"<desc>&x;</desc></svg>",
        "external-http-entity": b'<!DOCTYPE svg [<!ENTITY x SYSTEM "' + url.encode() + b'/entity">]>'
                                + svg + b"<desc>&x;</desc></svg>",
        "parameter-entity": b'<!DOCTYPE svg [<!ENTITY % p SYSTEM "' + url.encode() + b'/p.dtd"> %p;]>'
                            + svg + b"</svg>",
        "external-dtd": b'<!DOCTYPE svg SYSTEM "' + url.encode() + b'/svg.dtd">' + svg + b"</svg>",
        "xinclude": b'<svg ' + NS + b' xmlns:xi="http://www.w3.org/2001/XInclude">' + SQUARE
                    + b'<xi:include href="' + url.encode() + b'/inc.xml" parse="text"/></svg>',
        "use-external": b"<svg " + NS + b' xmlns:xlink="http://www.w3.org/1999/xlink">' + SQUARE
                        + b'<use xlink:href="' + url.encode() + b'/other.svg#a"/></svg>',
    }


@pytest.mark.parametrize("case", ["external-file-entity", "external-http-entity", "parameter-entity",
                                  "external-dtd", "xinclude", "use-external"])
def test_nothing_is_fetched_or_read(tmp_path, server, case):
    global _recording
    secret = tmp_path / "secret.txt"
    secret.write_text("do not read me")
    doc = _hostile(server, secret)[case]
    _recording = []
    try:
        try:
            shape = read_shape(doc, name="hostile.svg")
        except InputError as exc:
            assert exc.source == "hostile.svg"
            shape = None
    finally:
        seen, _recording = _recording, None
    assert _Recorder.requests == []
    assert not [args for event, args in seen if event != "open"], seen
    assert not [args for event, args in seen if str(secret) in str(args[0])], seen
    if "entity" in case:
        assert shape is None  # entity declarations are refused outright
    else:
        # An external DTD, XInclude or <use> is never followed: the shape is read as written.
        assert shape is not None and shape.tag == "path"


@pytest.mark.parametrize("name", ["billion-laughs.svg", "quadratic-blowup.svg", "external-entity.svg"])
def test_bombs_refused_fast(name):
    data = (BAD / name).read_bytes()
    start = time.perf_counter()
    with pytest.raises(InputError, match="entities"):
        read_shape(data, name=name)
    assert time.perf_counter() - start < 0.5


def test_big_quadratic_blowup_refused_fast():
    """A 2 MB quadratic blow-up (4 GB if expanded) is refused without expanding it."""
    entity = b"x" * 200_000
    doc = (b'<!DOCTYPE svg [<!ENTITY a "' + entity + b'">]><svg ' + NS + b">" + SQUARE
           + b"<desc>" + b"&a;" * 20_000 + b"</desc></svg>")
    start = time.perf_counter()
    with pytest.raises(InputError, match="entities"):
        read_shape(doc, name="quadratic.svg")
    assert time.perf_counter() - start < 0.5


def test_deeply_nested_document_refused():
    doc = b"<svg " + NS + b">" + b"<g>" * 5000 + SQUARE + b"</g>" * 5000 + b"</svg>"
    with pytest.raises(InputError, match="nested more than"):
        read_shape(doc, name="deep.svg")


def test_audit_hook_sees_file_reads(tmp_path):
    """Control: the hook does record an open, so the checks above can fail."""
    global _recording
    path = tmp_path / "square.svg"
    path.write_bytes(b"<svg " + NS + b">" + SQUARE + b"</svg>")
    _recording = []
    try:
        read_shape(path)
    finally:
        seen, _recording = _recording, None
    assert any(str(path) in str(args[0]) for event, args in seen if event == "open")
