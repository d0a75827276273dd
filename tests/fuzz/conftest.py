"""The fuzz tests share the project-wide Hypothesis profiles of :mod:`tests.profiles`."""

from ..profiles import FUZZ_FACTOR, PROFILE, examples

__all__ = ["FUZZ_FACTOR", "PROFILE", "examples"]
