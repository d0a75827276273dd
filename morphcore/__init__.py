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
from .align import best_cyclic_shift, best_cyclic_shift_position
from .angles import aligned_angles, k_star
from .baselines import baseline_frames
from .blend import blend, grid_weights, prepare_blend
from .bspline import bezier_segments, lemma_8_1, subdivide_until_monotone
from .certificate import Certificate, certify
from .closing import ClosingResult, close_interpolated, close_lengths, newton_close
from .dual_closing import dual_close
from .feasibility import check_pair
from .flips import prepare_with_flips
from .frames import iter_morph, solve_frames
from .ideal import MorphSetup, ideal_curve, prepare
from .intersections import self_intersections
from .morph import Morph, morph
from .network import morph_network
from .placement import centre_of_mass, diameter, place, rebuild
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
    "best_cyclic_shift",
    "best_cyclic_shift_position",
    "baseline_frames",
    "blend",
    "grid_weights",
    "prepare_blend",
    "bezier_segments",
    "lemma_8_1",
    "subdivide_until_monotone",
    "dual_close",
    "check_pair",
    "prepare_with_flips",
    "iter_morph",
    "solve_frames",
    "self_intersections",
    "morph_network",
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
    "rebuild",
    "check_regular",
    "edge_angles",
    "edge_lengths",
    "edge_vectors",
    "external_angles",
    "turning_number",
]
