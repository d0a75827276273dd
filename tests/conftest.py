"""Shared pytest configuration for regmorph's tests."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run from a checkout without `pip install -e .`
    sys.path.insert(0, str(ROOT))

# The "corpus" marker of tests/test_corpus.py is registered in pyproject.toml.

# Register and load the Hypothesis profile (HYPOTHESIS_PROFILE=fuzz in `make fuzz`).
from tests import profiles  # noqa: E402,F401

# The interrupt tests send SIGINT to regmorph processes they start. A suite started in the
# background by a non-interactive shell (`make test &`, nohup) inherits SIGINT ignored, and an
# ignored signal stays ignored in every child, so those processes would never see it. Give
# SIGINT its usual meaning here: the children then start with the default disposition.
import signal  # noqa: E402

if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)
