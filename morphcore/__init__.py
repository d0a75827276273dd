"""morphcore: regular homotopic morphing of closed polygons (Dym, Shtengel, Lipman).

Pure numpy/scipy mathematics on arrays. Never imports svgpathtools, svgwrite or
click; cvxpy is imported only by the reference solver.
"""

from .errors import (
    InfeasibleError,
    InputError,
    LimitError,
    NotRegularError,
    RegmorphError,
    SolverError,
    TurningNumberError,
)
from .angles import aligned_angles, k_star
from .certificate import Certificate, certify
from .closing import ClosingResult, close_interpolated, close_lengths, newton_close
from .morph import Morph, MorphSetup, ideal_curve, morph, prepare
from .placement import centre_of_mass, diameter, place, reconstruct
from .polygon import (
    check_regular,
    edge_angles,
    edge_lengths,
    edge_vectors,
    external_angles,
    turning_number,
)

__all__ = [
    "RegmorphError",
    "InputError",
    "NotRegularError",
    "TurningNumberError",
    "InfeasibleError",
    "SolverError",
    "LimitError",
    "aligned_angles",
    "k_star",
    "Certificate",
    "certify",
    "ClosingResult",
    "close_interpolated",
    "close_lengths",
    "newton_close",
    "Morph",
    "MorphSetup",
    "ideal_curve",
    "morph",
    "prepare",
    "centre_of_mass",
    "diameter",
    "place",
    "reconstruct",
    "check_regular",
    "edge_angles",
    "edge_lengths",
    "edge_vectors",
    "external_angles",
    "turning_number",
]
