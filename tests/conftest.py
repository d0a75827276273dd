"""Shared pytest configuration for regmorph's tests."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run from a checkout without `pip install -e .`
    sys.path.insert(0, str(ROOT))

# The "corpus" marker of tests/test_corpus.py is registered in pyproject.toml.

# Register and load the Hypothesis profile (HYPOTHESIS_PROFILE=fuzz in `make fuzz`).
from tests import profiles  # noqa: E402,F401
