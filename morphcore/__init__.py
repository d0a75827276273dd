"""morphcore: regular homotopic morphing of closed polygons (Dym, Shtengel, Lipman).

Pure numpy/scipy mathematics on arrays. Never imports svgpathtools, svgwrite or
click; cvxpy is imported only by the reference solver.

The public API is small: the entry points, the dataclasses they return, the
turning number, the certificate and the errors. Every name below has a
doctested example in docs/api.md; the solver internals stay in their modules
(docs/architecture.md says where each concept lives).

>>> import numpy as np
>>> from morphcore import morph
>>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
>>> m = morph(sq, 2 * sq, [0, 0.5, 1])
>>> m.certificates.all_regular
True
"""

from .blending import Blend, blend
from .certificate import Certificate
from . import errors
from .errors import *  # noqa: F403 - the hierarchy, every name of errors.__all__
from .feasibility import Feasibility, check_pair
from .flips import Flip
from .network import NetworkMorph, morph_network
from .pipeline import Morph, morph
from .polygon import turning_number

__all__ = [
    # entry points and what they return
    "morph",
    "Morph",
    "morph_network",
    "NetworkMorph",
    "blend",
    "Blend",
    "check_pair",
    "Feasibility",
    "Flip",
    "Certificate",
    "turning_number",
    *errors.__all__,
]
