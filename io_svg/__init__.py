"""io_svg: SVG in (svgpathtools) and SVG out (svgwrite).

Reading shapes (:mod:`io_svg.read`, parsing guarded by :mod:`io_svg.xmlsafe`),
sampling curves into corresponding polygons (:mod:`io_svg.sample`), pairing
compound shapes (:mod:`io_svg.pairing`) and the CLI's entry point
:func:`prepare_inputs` (:mod:`io_svg.inputs`). Complex numbers stay inside
this package; everything it hands out is numpy arrays.
"""

from .inputs import CORRESPONDENCE_MODES, InputStyle, MorphInputs, Pair, prepare_inputs
from .pairing import UNPAIRED_MODES, pair_subpaths
from .read import Anchor, Document, Shape, Style, read_shape
from .sample import ALIGN_MODES, DEFAULT_SAMPLES, Curve, sample_pair
from .xmlsafe import MAX_FILE_BYTES, parse_xml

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
