"""XML safety: bombs and external entities are refused, never expanded or fetched."""

import pytest

from io_svg.read import read_shape
from io_svg.xmlsafe import MAX_FILE_BYTES, parse_xml, read_bytes
from morphcore.errors import InputError, LimitError

BILLION_LAUGHS = b"""<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol">
""" + b"".join(
    b'<!ENTITY lol%d "%s">\n' % (i, (b"&lol%d;" % (i - 1) if i > 1 else b"&lol;") * 10) for i in range(1, 10)
) + b"""]><svg xmlns="http://www.w3.org/2000/svg"><text>&lol9;</text></svg>"""

QUADRATIC = (b'<!DOCTYPE svg [<!ENTITY a "' + b"x" * 50_000 + b'">]><svg xmlns="http://www.w3.org/2000/svg">'
             + b"&a;" * 50_000 + b"</svg>")
EXTERNAL = b"""<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]>
<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L1 0 L0 1 Z" id="&x;"/></svg>"""
PARAMETER = b"""<!DOCTYPE svg [<!ENTITY % p SYSTEM "http://example.invalid/x.dtd"> %p;]><svg/>"""


@pytest.mark.parametrize("doc", [BILLION_LAUGHS, QUADRATIC, EXTERNAL, PARAMETER],
                         ids=["billion-laughs", "quadratic", "external-file", "parameter-entity"])
def test_entity_documents_refused(doc):
    with pytest.raises(InputError, match="entities"):
        read_shape(doc, name="bomb.svg")


def test_error_names_the_file():
    with pytest.raises(InputError) as info:
        read_shape(EXTERNAL, name="evil.svg")
    assert info.value.source == "evil.svg"
    assert str(info.value).startswith("evil.svg: ")


def test_plain_doctype_accepted():
    doc = (b'<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">'
           b'<svg xmlns="http://www.w3.org/2000/svg"><rect width="1" height="1"/></svg>')
    assert read_shape(doc).tag == "rect"


@pytest.mark.parametrize(
    "doc, match",
    [
        (b"", "empty"),
        (b"   \n", "empty"),
        (b"<svg", "malformed XML"),
        (b"<svg><path></svg>", "malformed XML"),
        (b"not xml at all", "malformed XML"),
        (b'<html xmlns="http://www.w3.org/1999/xhtml"/>', "expected an <svg> root"),
    ],
)
def test_malformed(doc, match):
    with pytest.raises(InputError, match=match):
        read_shape(doc, name="x.svg")


def test_size_limit(tmp_path):
    big = tmp_path / "big.svg"
    big.write_bytes(b"<svg>" + b" " * 2000 + b"</svg>")
    with pytest.raises(LimitError, match="limit of"):
        read_bytes(big, limit=1000)
    with pytest.raises(LimitError, match="20 MB"):
        parse_xml(b" " * (MAX_FILE_BYTES + 1), "huge.svg")


def test_missing_and_unreadable(tmp_path):
    with pytest.raises(InputError, match="no such file") as info:
        read_shape(tmp_path / "nope.svg")
    assert info.value.source.endswith("nope.svg")
    with pytest.raises(InputError, match="directory"):
        read_shape(tmp_path)
