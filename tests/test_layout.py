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
        ("morphcore", {"svgpathtools", "svgwrite", "click", "io_svg", "cli", "regmorph_cli"}),
        ("io_svg", {"click", "cli", "regmorph_cli"}),
    ],
)
def test_dependencies_point_one_way(package, forbidden):
    assert _imports(package) & forbidden == set()


def test_importing_the_library_and_the_cli_does_not_load_cvxpy():
    code = (
        "import sys, morphcore, io_svg, regmorph_cli.main, regmorph_cli.morph\n"
        "print(sorted(m for m in ('cvxpy', 'ecos') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert out.stdout.strip() == "[]"


def _project_imports() -> dict[str, set[str]]:
    """Every project module (package.module) -> the project modules it imports, at any depth
    of its code (imports inside functions count: a lazy import is still a dependency)."""
    packages = ("morphcore", "io_svg", "cli")
    modules = {f"{p.parent.name}.{p.stem}" for pkg in packages for p in (ROOT / pkg).glob("*.py")}
    graph: dict[str, set[str]] = {}
    for name in modules:
        package = name.split(".")[0]
        deps = set()
        for node in ast.walk(ast.parse((ROOT / f"{name.replace('.', '/')}.py").read_text())):
            if isinstance(node, ast.Import):
                deps |= {a.name for a in node.names if a.name in modules}
                deps |= {f"{a.name}.__init__" for a in node.names if a.name in packages}
            elif isinstance(node, ast.ImportFrom):
                base = (package if node.level == 1 else "") + ("." if node.level and node.module else "")
                target = (base + (node.module or "")) if node.level else (node.module or "")
                if target in modules:
                    deps.add(target)
                elif target in packages:
                    deps |= {f"{target}.{a.name}" if f"{target}.{a.name}" in modules else f"{target}.__init__"
                             for a in node.names}
        deps.discard(name)
        graph[name] = deps
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


def test_no_import_cycles():
    graph = _project_imports()
    assert "morphcore.pipeline" in graph and "morphcore.ideal" in graph["morphcore.flips"]
    assert _cycles(graph) == []


def test_the_cycle_finder_finds_cycles():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_one_version_source_and_type_hints_shipped():
    from importlib.metadata import version

    import regmorph_cli

    assert regmorph_cli.__version__ == version("regmorph")
    assert not any('__version__ = "' in p.read_text() for pkg in ("cli", "morphcore", "io_svg")
                   for p in (ROOT / pkg).glob("*.py"))
    for pkg in ("cli", "morphcore", "io_svg"):
        assert (ROOT / pkg / "py.typed").exists(), pkg


def test_the_cli_is_installed_under_a_name_of_its_own(tmp_path):
    # cli/ is the repository's folder; the installed import name is regmorph_cli, never a
    # bare "cli" that another distribution could overwrite (run outside the checkout).
    code = ("import importlib.util as u, regmorph_cli.main as m\n"
            "print(u.find_spec('cli') is None, m.__name__)")
    out = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True, cwd=tmp_path,
                         check=True)
    assert out.stdout.split() == ["True", "regmorph_cli.main"]
