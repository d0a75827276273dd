"""Every threshold of morphcore and of io_svg's sampling, once, with the reason for its value.

The README's "Thresholds" list is checked against this table by
``tests/morphcore/test_tolerances.py``. Lengths are relative (to a perimeter
or a size) and angles are in radians, so no value depends on the drawing's
units. Work sizes (chunk and block sizes) are counted in float64 values.
"""

from __future__ import annotations

import math

__all__ = [
    "MIN_EDGE_RATIO",
    "ANGLE_MARGIN",
    "COORDINATE_LIMIT",
    "CLOSURE_TOL",
    "KKT_TOL",
    "MAX_NEWTON_ITER",
    "FRACTION_TO_BOUNDARY",
    "ARMIJO",
    "MIN_STEP",
    "DUAL_MAX_ITER",
    "DUAL_POLISH_BELOW",
    "FLAT_FACE_TOL",
    "WEIGHT_TOL",
    "TIME_STEP_TOL",
    "FLIP_FEASIBILITY_SAMPLES",
    "L_TOL_RATIO",
    "L_TOL_FLOOR",
    "DIAMETER_FILTER_MARGIN",
    "CORNER_TOL",
    "MAX_CHORD_ANGLE",
    "CORNER_SHARE",
    "MERGE_TOL",
    "JOINT_SNAP_TOL",
    "MIN_PIECE",
    "ARC_TABLE_POINTS",
    "REFINE_ROUNDS",
    "MAX_SAMPLED_VERTICES",
    "MAX_SAMPLES",
    "MAX_FRAME_VERTICES",
    "CLOSING_CHUNK_VALUES",
    "NETWORK_CHUNK_VALUES",
    "STREAM_VALUES",
    "WINDING_CHUNK_VALUES",
    "GAP_CHUNK_VERTICES",
    "GAP_CHUNK_PAIRS",
    "TABLE",
]

# -- regularity (inputs and certificates) -----------------------------------------

#: An edge shorter than this fraction of the perimeter counts as zero-length.
#: Far above float64 rounding of a sum of n <= 10^6 edges (~1e-16 n), far below
#: any edge a drawing means.
MIN_EDGE_RATIO = 1e-12
#: Every strict angle condition holds by this margin (radians): a turn within it
#: of pi is a cusp; for turning number 0 the ideal angles must spread over more
#: than pi + this (Theorem A.1); a flip plan's largest direction gap, a blend's
#: spread and a B-spline run's spread (Lemma 8.1) are judged the same way. It
#: is well above the ~1e-15 rad rounding of atan2 on unit-scale edges.
ANGLE_MARGIN = 1e-9
#: Coordinates may not exceed this in absolute value, and a shape may not be
#: smaller than its reciprocal: products of edge vectors stay finite and
#: normal in float64 (beyond that, angles overflow to NaN or underflow to 0).
COORDINATE_LIMIT = 1e100
#: A frame counts as closed when its edges sum to zero within this fraction of
#: the perimeter: Newton closes to 1e-12 (KKT_TOL), the rebuild adds n roundings.
CLOSURE_TOL = 1e-9

# -- the closing solvers -----------------------------------------------------------

#: Newton stops when the relative KKT residual (primal and dual) is at most
#: this: the ratios x = L / a are near 1, so this is ~1e4 ulp of every length.
KKT_TOL = 1e-12
#: Newton iterations before a frame counts as unconverged (quadratic
#: convergence needs fewer than 15 on every corpus pair; the rest is margin).
MAX_NEWTON_ITER = 60
#: Fraction of the distance to the boundary x = 0 that one Newton step may cover.
FRACTION_TO_BOUNDARY = 0.995
#: Armijo's sufficient-decrease constant for the line searches (the textbook value).
ARMIJO = 1e-4
#: A line search that must shrink its step below this gives up: the frame is
#: left unconverged for the next rung of the fallback ladder (never accepted).
MIN_STEP = 1e-12
#: Newton iterations on the three-variable dual before it gives up.
DUAL_MAX_ITER = 200
#: Below this closure residual a stalled dual iteration is finished by one
#: L^2-weighted correction onto the constraints.
DUAL_POLISH_BELOW = 1e-9

# -- inputs of the section-8 modes -------------------------------------------------

#: A face whose points lie on one line within this fraction of its size is flat.
FLAT_FACE_TOL = 1e-9
#: Blend weights must sum to 1 within this (they are then rescaled exactly).
WEIGHT_TOL = 1e-9
#: Times count as evenly spaced when their steps agree to this (relative):
#: the closing then rotates directions instead of recomputing them.
TIME_STEP_TOL = 1e-12
#: Times at which a flip plan's direction gap is checked.
FLIP_FEASIBILITY_SAMPLES = 1001

# -- the baselines and the diameter ------------------------------------------------

#: Sederberg's L_tol as a fraction of the largest change of an edge length
#: (the angle-length method's own parameter, Sederberg et al. 1993).
L_TOL_RATIO = 1e-4
#: Floor for Sederberg's weights when no edge changes length at all
#: (unit-perimeter units; MIN_EDGE_RATIO's scale).
L_TOL_FLOOR = 1e-12
#: The diameter's radial filter keeps vertices within this fraction of the
#: lower bound of the diameter: rounding never drops an end of the diameter.
DIAMETER_FILTER_MARGIN = 1e-9

# -- sampling curves into polygons (io_svg.sample) ---------------------------------

#: A joint is a corner when the tangent direction jumps by more than this (radians).
CORNER_TOL = 1e-3
#: Largest angle between an edge and the tangents it replaces: polygon turns away from
#: corners stay below pi/4, far from wrapping.
MAX_CHORD_ANGLE = math.pi / 8
#: The polygon's turn at a corner theta keeps at least this share of |theta| (same sign)
#: and of pi - |theta| (no cusp): its edges are refined until it does.
CORNER_SHARE = 0.5
#: Sample parameters closer than this (fraction of the perimeter) are merged.
MERGE_TOL = 1e-6
#: A global parameter this close to a joint is the joint (rounding in the arc-length table).
JOINT_SNAP_TOL = 1e-11
#: Pieces shorter than this (in the common parameter) are not split further.
MIN_PIECE = 1e-9
#: Fine-table resolution: points per segment for the arc-length table.
ARC_TABLE_POINTS = 64
#: Refinement rounds at most (each halves the failing edges): far more than any
#: tolerance down to float64 rounding needs.
REFINE_ROUNDS = 80
#: Vertices one sampled polygon may reach (memory and morph time stay bounded).
MAX_SAMPLED_VERTICES = 1_000_000
#: Most uniform samples accepted (``--samples``; memory stays small, morphs stay fast).
MAX_SAMPLES = 200_000

# -- work sizes --------------------------------------------------------------------

#: Largest frames x vertices of one morph held in memory (compare: of all its
#: methods). A frame vertex costs about 200 bytes at the peak and, with the
#: frames' checks, 5-10 us on the project's shared 2-core machine (bench/limits.py:
#: 5 000 000 took 52 s and 1.1 GB), so this keeps the largest such job within
#: 30 s and near 600 MB; bigger plain morphs are streamed (cli/stream.py).
MAX_FRAME_VERTICES = 2_500_000
#: float64 working values (frames x n) per closing chunk: about 1 MiB per array,
#: so the solver's working arrays stay in cache.
CLOSING_CHUNK_VALUES = 1 << 15
#: float64 entries of the dense (frames, 2F+1, M) network constraint array per chunk.
NETWORK_CHUNK_VALUES = 1 << 22
#: Above this many vertices (frames x n) per job, frames are produced in blocks
#: of about this many vertices (64 MiB of float64 x, y).
STREAM_VALUES = 1 << 22
#: Point x vertex pairs per block of a winding-number count (polygon.winding_numbers):
#: its half a dozen float64 temporaries stay near 12 MiB whatever the sizes (one
#: 54 KB logo asked 94 subpaths at once for 333 MB).
WINDING_CHUNK_VALUES = 1 << 18
#: Vertices (over frames) per grid of the rounding check's exact vertex-edge gaps
#: (io_svg.write._least_gaps): a grid costs about 4.5 KB per vertex at its peak, so
#: about 75 MB (all 227 000 open vertices of one 6 500-vertex logo's morph in one
#: grid took 1.1 GB).
GAP_CHUNK_VERTICES = 1 << 14
#: Candidate vertex-edge pairs (sharing a grid cell) per run of that check's exact
#: distances, about 150 bytes each: about 40 MB. A subpath shrinking to a point puts
#: all its vertices in one cell, so a grid of 16 000 vertices had 3.6 million pairs.
GAP_CHUNK_PAIRS = 1 << 18

#: The table: name -> (value, what it bounds), for documentation and tests.
TABLE = {name: globals()[name] for name in __all__ if name != "TABLE"}
