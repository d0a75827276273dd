"""A `regmorph morph` imports only what it uses (issue 16, part 3): numpy.ma (which
np.unique and np.median load on their first call) and scipy.spatial (a k-d tree for the
compound shapes' free points) are start-up a plain or compound icon morph does not need."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"
ICONS = ROOT / "tests" / "data" / "icons"
#: Modules none of these morphs uses.
UNUSED = ("numpy.ma", "scipy.spatial", "scipy.optimize", "scipy.integrate", "shapely", "cvxpy", "PIL",
          "cairosvg", "svgwrite", "tinycss2")


@pytest.mark.parametrize("source, target, options", [
    (SAMPLES / "bootstrap-star-fill.svg", SAMPLES / "bootstrap-pentagon-fill.svg", []),
    (SAMPLES / "bootstrap-star-fill.svg", SAMPLES / "bootstrap-pentagon-fill.svg", ["--crossings", "allow"]),
    (ICONS / "mdi" / "emoticon-sad.svg", ICONS / "mdi" / "cog.svg", []),  # parts, holes, free points
], ids=["plain", "crossings-allow", "compound"])
def test_a_morph_imports_nothing_it_does_not_use(tmp_path, source, target, options):
    out = tmp_path / "o.svg"
    code = (
        "import sys\n"
        "from regmorph_cli.main import main\n"
        f"args = ['morph', {str(source)!r}, {str(target)!r}, '-o', {str(out)!r}, '-q', *{options!r}]\n"
        "try:\n"
        "    main(args)\n"
        "except SystemExit as e:\n"
        "    assert e.code in (0, None), e.code\n"
        f"print(sorted(m for m in {UNUSED!r} if m in sys.modules))\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "[]"
    assert out.stat().st_size > 0
