"""Every docstring example of the packages, and docs/api.md, run as doctests.

A docstring example that is false is worse than none; and every name of
``morphcore.__all__`` has an example in docs/api.md (checked here too).
"""

from __future__ import annotations

import doctest
import importlib
import re
from pathlib import Path

import pytest

import morphcore

ROOT = Path(__file__).resolve().parents[1]
#: Import name of each source folder: cli/ is installed as regmorph_cli.
IMPORT_NAMES = {"morphcore": "morphcore", "io_svg": "io_svg", "cli": "regmorph_cli"}
MODULES = sorted(f"{IMPORT_NAMES[pkg]}.{p.stem}" for pkg in IMPORT_NAMES for p in (ROOT / pkg).glob("*.py"))
API = ROOT / "docs" / "api.md"
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=FLAGS, verbose=False, report=True)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} failed"


def test_api_examples():
    result = doctest.testfile(str(API), module_relative=False, optionflags=FLAGS, report=True)
    assert result.attempted > 0 and result.failed == 0


def test_every_public_name_has_an_example():
    text = API.read_text()
    examples = "\n".join(re.findall(r"```python\n(.*?)```", text, flags=re.S))
    for name in morphcore.__all__:
        assert re.search(rf"\b{name}\b", examples), f"{name} is used in no example of docs/api.md"


def test_the_api_is_small():
    assert len(morphcore.__all__) <= 20
    assert len(set(morphcore.__all__)) == len(morphcore.__all__)
    for name in morphcore.__all__:
        assert getattr(morphcore, name).__doc__, name


def test_no_function_shadows_its_module():
    """``from morphcore import morph`` is the function, and no module is called like a public name."""
    modules = {p.stem for p in (ROOT / "morphcore").glob("*.py")}
    assert modules & set(morphcore.__all__) == set()
