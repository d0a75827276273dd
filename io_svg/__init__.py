"""io_svg: SVG in (svgpathtools) and SVG out (io_svg.svgtree, svgwrite-identical).

Reading shapes (:mod:`io_svg.read`, parsing guarded by :mod:`io_svg.xmlsafe`),
sampling curves into corresponding polygons (:mod:`io_svg.sample`), pairing
compound shapes (:mod:`io_svg.pairing`) and the CLI's entry point
:func:`prepare_inputs` (:mod:`io_svg.inputs`). Complex numbers stay inside
this package; everything it hands out is numpy arrays.
"""

import importlib

from . import lazy_integrate

lazy_integrate.install()  # svgpathtools without scipy.integrate and svgwrite (0.7 s; see the module)

#: Public name -> submodule. Loaded on first use (PEP 562), so that importing
#: one light submodule (``io_svg.xmlsafe``, ``io_svg.atomic``) does not pull in
#: svgpathtools, scipy and svgwrite: the CLI can refuse a bad file before it
#: pays for them.
_EXPORTS = {
    "CORRESPONDENCE_MODES": "inputs", "InputStyle": "inputs", "MorphInputs": "inputs",
    "Pair": "inputs", "prepare_inputs": "inputs",
    "UNPAIRED_MODES": "pairing", "pair_subpaths": "pairing",
    "Anchor": "read", "Document": "read", "Shape": "read", "Style": "read", "read_shape": "read",
    "ALIGN_MODES": "sample", "DEFAULT_SAMPLES": "sample", "Curve": "sample", "sample_pair": "sample",
    "MAX_FILE_BYTES": "xmlsafe", "parse_xml": "xmlsafe",
}


def __getattr__(name):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'io_svg' has no attribute {name!r}")
    return getattr(importlib.import_module(f".{module}", __name__), name)


__all__ = [
    "ALIGN_MODES",
    "CORRESPONDENCE_MODES",
    "DEFAULT_SAMPLES",
    "MAX_FILE_BYTES",
    "UNPAIRED_MODES",
    "Anchor",
    "Curve",
    "Document",
    "InputStyle",
    "MorphInputs",
    "Pair",
    "Shape",
    "Style",
    "pair_subpaths",
    "parse_xml",
    "prepare_inputs",
    "read_shape",
    "sample_pair",
]
