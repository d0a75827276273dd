"""The few SVG elements regmorph writes, serialised exactly as svgwrite does.

svgwrite costs about a fifth of a second to import (it pulls in urllib, ssl,
email and its validation tables), more than a small morph itself; regmorph
uses six of its calls. This module offers those calls under the same names
(``Drawing(size=..., **attributes)``, ``path``, ``animate``, ``rect``,
``text``, ``add``, ``element[name] = value``, ``tostring``) and builds the same
``xml.etree.ElementTree`` tree svgwrite builds: attributes sorted by name,
``_`` in keyword names written as ``-`` (a trailing ``_`` dropped), an empty
``<defs />`` first in the drawing, ``xmlns``, ``xmlns:ev``, ``xmlns:xlink``,
``baseProfile`` and ``version`` on the root, and ElementTree's UTF-8 output
(no XML declaration). ``tests/io_svg/test_svgtree.py`` checks the bytes
against svgwrite's own.

>>> dwg = Drawing(size=("10", "5"), viewBox="0 0 10 5", profile="full", debug=False)
>>> path = dwg.add(dwg.path(d="M0 0L1 1Z", fill_rule="evenodd"))
>>> print(dwg.tostring())  # doctest: +NORMALIZE_WHITESPACE
<svg baseProfile="full" height="5" version="1.1" viewBox="0 0 10 5" width="10"
 xmlns="http://www.w3.org/2000/svg" xmlns:ev="http://www.w3.org/2001/xml-events"
 xmlns:xlink="http://www.w3.org/1999/xlink"><defs /><path d="M0 0L1 1Z" fill-rule="evenodd" /></svg>
"""

from __future__ import annotations

from xml.etree import ElementTree

__all__ = ["Drawing", "Element"]

#: svgwrite's version attribute per base profile.
_VERSIONS = {"full": "1.1", "basic": "1.1", "tiny": "1.2"}


def _name(key: str) -> str:
    """svgwrite's keyword rule: ``class_`` -> ``class``, ``stroke_width`` -> ``stroke-width``."""
    return key.rstrip("_").replace("_", "-")


class Element:
    """One SVG element: a tag, attributes, optional text and children."""

    def __init__(self, tag: str, text: str | None = None, **attributes) -> None:
        self.tag = tag
        self.content = text
        self.attribs: dict = {}
        self.elements: list[Element] = []
        for key, value in attributes.items():
            self.attribs[_name(key)] = value

    def __setitem__(self, key: str, value) -> None:
        self.attribs[key] = value

    def __getitem__(self, key: str):
        return self.attribs[key]

    def add(self, element: Element) -> Element:
        self.elements.append(element)
        return element

    def get_xml(self) -> ElementTree.Element:
        xml = ElementTree.Element(self.tag)
        for key, value in sorted(self.attribs.items()):
            if value is None:
                continue
            value = str(value)
            if value:  # svgwrite leaves out empty attributes
                xml.set(key, value)
        if self.content is not None:
            xml.text = self.content
        for child in self.elements:
            xml.append(child.get_xml())
        return xml

    def tostring(self) -> str:
        return ElementTree.tostring(self.get_xml(), encoding="utf-8").decode("utf-8")


class Drawing(Element):
    """The ``<svg>`` root: ``size`` (width, height) or None, any other attributes.

    ``profile`` (svgwrite's base profile) and ``debug`` (its validation, which
    this writer never does) are accepted and not written as attributes.
    """

    def __init__(self, filename: str = "noname.svg", size=("100%", "100%"), *, profile: str = "full",
                 debug: bool = False, **attributes) -> None:
        super().__init__("svg", **attributes)
        if size is not None:
            self["width"], self["height"] = size[0], size[1]
        self.profile = profile
        self.add(Element("defs"))

    def get_xml(self) -> ElementTree.Element:
        self["xmlns"] = "http://www.w3.org/2000/svg"
        self["xmlns:xlink"] = "http://www.w3.org/1999/xlink"
        self["xmlns:ev"] = "http://www.w3.org/2001/xml-events"
        self["baseProfile"] = self.profile
        self["version"] = _VERSIONS.get(self.profile, "1.1")
        return super().get_xml()

    # The element factory (svgwrite's ``dwg.path(...)`` and friends).
    def path(self, d=None, **attributes) -> Element:
        return Element("path", d=d, **attributes)

    def animate(self, **attributes) -> Element:
        return Element("animate", **attributes)

    def rect(self, insert=(0, 0), size=(1, 1), **attributes) -> Element:
        el = Element("rect", **attributes)
        el["x"], el["y"] = insert
        el["width"], el["height"] = size
        return el

    def text(self, text, insert=None, **attributes) -> Element:
        el = Element("text", text=str(text), **attributes)
        if insert is not None:
            el["x"], el["y"] = str(insert[0]), str(insert[1])
        return el
