"""One exception hierarchy for regmorph.

Every error that bad input or a failed computation can cause is a subclass of
:class:`RegmorphError`. The CLI turns these into ``Error: FILE: message`` on
stderr with exit status 1; anything else escaping is a bug.
"""

from __future__ import annotations

__all__ = [
    "RegmorphError",
    "InputError",
    "NotRegularError",
    "TurningNumberError",
    "InfeasibleError",
    "SolverError",
    "LimitError",
]


class RegmorphError(Exception):
    """Base class of every error regmorph raises on purpose.

    ``source`` optionally names the file (or other input) the error is about;
    the CLI prints it in front of the message.
    """

    def __init__(self, message: str, *, source: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.source = source

    def with_source(self, source: str) -> "RegmorphError":
        """Return the same error, naming ``source`` unless one is already named."""
        if self.source is None:
            self.source = source
        return self

    def __str__(self) -> str:
        return f"{self.source}: {self.message}" if self.source else self.message


class InputError(RegmorphError, ValueError):
    """The input cannot be read or is not a shape regmorph can morph.

    Also a :class:`ValueError`, so that ``except ValueError`` catches a bad
    argument as Python users expect.

    >>> issubclass(InputError, ValueError)
    True
    """


class NotRegularError(InputError):
    """An input polygon has a zero-length edge or a cusp (turn of pi)."""


class TurningNumberError(InputError):
    """Source and target turning numbers do not allow the requested morph."""


class InfeasibleError(RegmorphError):
    """The closing problem has no strictly positive solution for some t."""


class SolverError(RegmorphError):
    """A solver did not converge; the message names the frame time and residual."""


class LimitError(InputError):
    """An input exceeds a stated limit (file size, segments, samples, frames)."""
