"""Algorithm 1: the regular homotopy between two polygons.

Steps (SPEC 2): check both inputs are regular with one turning number; scale to
unit length; edge angles with k* of (5.6); for every t the ideal curve
((1-t) L^0 + t L^1, (1-t) phi^0 + t phi^1) is closed by the projection (5.1);
frames are rebuilt (5.3), scaled to the interpolated diameter (5.5) and moved to
the interpolated centre of mass (5.4). Every frame is certified from its vertices.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .certificate import Certificate
from .errors import LimitError
from .flips import prepare_with_flips
from .frames import solve_frames
from .ideal import MorphSetup, check_feasible, check_times, prepare
from .ladder import fallback_note
from .tolerances import MAX_FRAME_VERTICES

__all__ = ["Morph", "morph", "MAX_FRAME_VERTICES"]


@dataclass(frozen=True)
class Morph:
    """The result of :func:`morph`.

    Attributes
    ----------
    frames : (T, n, 2) array of vertices
    times : (T,) array
    certificates : :class:`~morphcore.certificate.Certificate`
    iterations : (T,) int array of Newton iterations (zeros for ECOS)
    setup : :class:`MorphSetup`
    solver : str
    fallback : tuple of dict
        Frames the Newton solver could not close and the ECOS reference closed
        instead: ``{"t": ..., "newton": "<why Newton failed>"}`` each.
    rungs : (T,) int array
        The rung of the fallback ladder (:data:`morphcore.ladder.RUNGS`) that
        closed each frame.
    crossings : CrossingReport or None
        What the crossing-free mode did (:mod:`morphcore.crossing_free`), when it ran.
    """

    frames: np.ndarray
    times: np.ndarray
    certificates: Certificate
    iterations: np.ndarray
    setup: MorphSetup
    solver: str
    notes: list = field(default_factory=list)
    fallback: tuple = ()
    crossings: object = None
    rungs: np.ndarray | None = None


def morph(P0: ArrayLike | None, P1: ArrayLike | None, times: ArrayLike, *, solver: str = "newton",
          warm_start: bool = True, setup: MorphSetup | None = None, allow_flips: bool = False) -> Morph:
    """Regular homotopy from polygon ``P0`` to ``P1`` evaluated at ``times``.

    Parameters
    ----------
    P0, P1 : (n, 2) array_like
        Source and target vertices; vertex j of one corresponds to vertex j of
        the other. Both regular with the same turning number.
    times : array_like of floats in [0, 1]
    solver : {"newton", "ecos"}
    warm_start : bool
        Start each chunk of frames from the previous ones (Newton only).
    setup : MorphSetup, optional
        A prepared pair (from :func:`prepare`); ``P0``/``P1`` are then ignored.
    allow_flips : bool
        Different turning numbers of one sign are morphed with the fewest flips
        (:func:`morphcore.flips.prepare_with_flips`); frames are certified against
        the turning number before or after each flip.

    Returns
    -------
    Morph
        ``frames[f]`` is the polygon at ``times[f]``; frames at t = 0 and t = 1
        equal the inputs.

    Examples
    --------
    >>> import numpy as np
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> m = morph(sq, 2 * sq, [0, 0.5, 1])
    >>> bool(m.certificates.all_regular), np.allclose(m.frames[2], 2 * sq)
    (True, True)
    """
    if setup is None:
        setup = prepare_with_flips(P0, P1) if allow_flips else prepare(P0, P1)
    times = check_times(times)
    if len(times) * setup.n > MAX_FRAME_VERTICES:
        raise LimitError(
            f"{len(times)} frames of {setup.n} vertices is {len(times) * setup.n} vertices, "
            f"above the limit of {MAX_FRAME_VERTICES}; use fewer frames or samples"
        )
    check_feasible(setup, times)
    block = solve_frames(setup, times, solver=solver, warm_start=warm_start)
    return Morph(frames=block.frames, times=times, certificates=block.certificates,
                 iterations=block.iterations, setup=setup, solver=solver, notes=fallback_note(block.fallback),
                 fallback=block.fallback, rungs=block.rungs)

