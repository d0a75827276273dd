"""Shared pytest configuration for regmorph's tests."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run from a checkout without `pip install -e .`
    sys.path.insert(0, str(ROOT))


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "corpus: reads and morphs every file of tests/data/corpus (deselect with -m 'not corpus')"
    )
