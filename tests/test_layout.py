"""The dependency direction of SPEC 1: cli -> io_svg -> morphcore, and lazy cvxpy."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _imports(package: str) -> set[str]:
    """Top-level names of every module that the package's files import."""
    names = set()
    for path in (ROOT / package).glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names.add(node.module.split(".")[0])
    return names


@pytest.mark.parametrize(
    "package, forbidden",
    [
        ("morphcore", {"svgpathtools", "svgwrite", "click", "io_svg", "cli"}),
        ("io_svg", {"click", "cli"}),
    ],
)
def test_dependencies_point_one_way(package, forbidden):
    assert _imports(package) & forbidden == set()


def test_importing_the_library_and_the_cli_does_not_load_cvxpy():
    code = (
        "import sys, morphcore, io_svg, cli.main, cli.morph\n"
        "print(sorted(m for m in ('cvxpy', 'ecos') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert out.stdout.strip() == "[]"
