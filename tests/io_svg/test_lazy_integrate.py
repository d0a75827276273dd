"""io_svg loads svgpathtools without scipy.integrate or svgwrite; svgpathtools' quad and its own
SVG writer still work when called."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"


def _run(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                         check=True, timeout=120)
    return out.stdout.strip()


def test_a_morph_imports_none_of_the_heavy_modules(tmp_path):
    code = (
        "import sys\n"
        "from regmorph_cli.main import main\n"
        f"args = ['morph', {str(SAMPLES / 'bootstrap-star-fill.svg')!r}, "
        f"{str(SAMPLES / 'bootstrap-pentagon-fill.svg')!r}, '-o', {str(tmp_path / 'o.svg')!r}, '-q']\n"
        "try:\n"
        "    main(args)\n"
        "except SystemExit as e:\n"
        "    assert e.code in (0, None), e.code\n"
        "heavy = ['scipy.integrate', 'scipy.optimize', 'cvxpy', 'PIL', 'cairosvg', 'svgwrite', 'shapely',\n"
        "         'importlib.metadata', 'urllib.request', 'tinycss2']\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
    )
    assert _run(code) == "[]"
    assert (tmp_path / "o.svg").exists()


def test_svgpathtools_length_still_integrates():
    code = (
        "import sys, io_svg.read\n"
        "from svgpathtools import CubicBezier\n"
        "assert 'scipy.integrate' not in sys.modules\n"
        "seg = CubicBezier(0, 1 + 2j, 3 + 2j, 4)\n"
        "print(round(seg.length(), 9), 'scipy.integrate' in sys.modules)\n"
        "import scipy.integrate\n"
        "print(hasattr(scipy.integrate, 'solve_ivp'))\n"
    )
    first, second = _run(code).splitlines()
    length, loaded = first.split()
    t = np.linspace(0, 1, 200_001)[:, None]
    ctrl = np.array([[0, 0], [1, 2], [3, 2], [4, 0]], float)
    pts = ((1 - t) ** 3 * ctrl[0] + 3 * (1 - t) ** 2 * t * ctrl[1] + 3 * (1 - t) * t ** 2 * ctrl[2]
           + t ** 3 * ctrl[3])
    polyline = np.hypot(*np.diff(pts, axis=0).T).sum()
    assert abs(float(length) - polyline) < 1e-8 and loaded == "True"
    assert second == "True"


def test_svgpathtools_own_writer_still_gets_svgwrite():
    code = (
        "import sys, io_svg.read\n"
        "from svgpathtools import Line, paths2Drawing\n"
        "assert 'svgwrite' not in sys.modules\n"
        "d = paths2Drawing([Line(0, 1 + 1j)], text='hi', text_path=[Line(0, 1 + 1j)])\n"
        "print(type(d).__module__, 'textPath' in d.tostring())\n"
    )
    assert _run(code) == "svgwrite.drawing True"
