"""The animated SVG plays in a real browser: headless Chromium against cairosvg.

A small HTML page embeds the animated SVG several times with ``<object>``
(each object is its own document with its own animation clock), pauses each
copy at one time with ``svg.pauseAnimations(); svg.setCurrentTime(t)`` and
Chromium takes one screenshot of the page. Each copy's silhouette is compared
with what the file says should be drawn at that time: the SMIL values are
evaluated here from the file's own ``values``, ``keyTimes``, ``keySplines``,
``dur`` and ``repeatCount`` (linear interpolation of the path coordinates
between keyframes, as SMIL specifies), written as a static SVG with the same
viewBox and rendered by cairosvg.

Measured agreement (Chromium 156, star -> pentagon, 400 x 393 px, 13 times
over linear, eased-once and ping-pong animations): silhouette IoU 0.9992 to
0.9997 and filled-pixel counts within 0.02 %, while the frame a tenth of the
animation later has IoU 0.71 to 0.96 with the screenshot. The test asserts
IoU >= 0.985, counts within 2 %, and that the right time matches better than
the wrong one.

Needs Chromium (Debian: ``apt-get install -y chromium``) and the raster extra
(cairosvg, Pillow); skipped with the reason when either is missing.
"""

from __future__ import annotations

import io
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from regmorph_cli.main import main
from click.testing import CliRunner

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"
SVG_NS = "{http://www.w3.org/2000/svg}"
#: Horizontal distance between the copies on the page (px).
CELL = 440
FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
    "--hide-scrollbars", "--allow-file-access-from-files", "--force-device-scale-factor=1",
]


def _chromium() -> str | None:
    env = os.environ.get("REGMORPH_CHROMIUM")
    if env:
        return env
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


CHROMIUM = _chromium()
if CHROMIUM is None:
    pytest.skip("Chromium not found: install it with `apt-get install -y chromium` "
                "(or set REGMORPH_CHROMIUM)", allow_module_level=True)
cairosvg = pytest.importorskip("cairosvg", reason="the browser test compares with cairosvg: "
                               "pip install 'regmorph[raster]'")
Image = pytest.importorskip("PIL.Image", reason="the browser test needs Pillow: "
                            "pip install 'regmorph[raster]'")


# ----------------------------------------------------------------------------- SMIL, evaluated here


#: A number of path data: "12", "-3.5", ".25" (".5.25" is two numbers).
NUMBER = r"-?(?:\d+\.?\d*|\.\d+)(?:e-?\d+)?"


def _numbers(d: str) -> np.ndarray:
    return np.array([float(v) for v in re.findall(NUMBER, d)])


def _bezier(c1: float, c2: float, u: float) -> float:
    return 3 * (1 - u) ** 2 * u * c1 + 3 * (1 - u) * u * u * c2 + u ** 3


def _spline(x1, y1, x2, y2, x: float) -> float:
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _bezier(x1, x2, mid) < x else (lo, mid)
    return _bezier(y1, y2, (lo + hi) / 2)


class Animation:
    """The ``<animate attributeName="d">`` of an SVG file, evaluated at any time."""

    def __init__(self, text: str) -> None:
        root = ET.fromstring(text)
        self.root = root
        path = root.find(f"{SVG_NS}path")
        anim = path.find(f"{SVG_NS}animate[@attributeName='d']")
        self.path_attrs = {k: v for k, v in path.attrib.items() if k != "d"}
        self.values = anim.get("values").split(";")
        self.template = self.values[0]
        self.coords = [_numbers(v) for v in self.values]
        key_times = anim.get("keyTimes")  # none: evenly spaced (linear animation)
        self.key_times = ([float(v) for v in key_times.split(";")] if key_times
                          else np.linspace(0.0, 1.0, len(self.values)).tolist())
        self.splines = None
        if anim.get("calcMode") == "spline":
            self.splines = [[float(v) for v in s.split()] for s in anim.get("keySplines").split(";")]
        self.dur = float(anim.get("dur").rstrip("s"))
        self.repeat = anim.get("repeatCount")

    def at(self, seconds: float) -> np.ndarray:
        """Path coordinates drawn at ``seconds`` after the start."""
        if self.repeat == "indefinite":
            frac = (seconds % self.dur) / self.dur
        else:
            frac = min(seconds / (self.dur * float(self.repeat or 1)), 1.0)
            if frac >= 1.0:
                return self.coords[-1]  # fill="freeze": the last value stays
            frac = (seconds % self.dur) / self.dur
        kt = self.key_times
        i = max(0, min(len(kt) - 2, int(np.searchsorted(kt, frac, side="right")) - 1))
        local = (frac - kt[i]) / (kt[i + 1] - kt[i])
        if self.splines is not None:
            local = _spline(*self.splines[i], local)
        return (1 - local) * self.coords[i] + local * self.coords[i + 1]

    def static(self, coords: np.ndarray) -> str:
        """A static SVG with the same root and path style drawing ``coords``."""
        it = iter(f"{v:.6f}" for v in coords)
        # A space before each number: the template may join numbers with no separator
        # (".5.25", "3-4"), which other values would not keep apart.
        d = re.sub(NUMBER, lambda m: " " + next(it), self.template)
        attrs = " ".join(f'{k}="{self.root.get(k)}"' for k in ("width", "height", "viewBox"))
        style = " ".join(f'{k}="{v}"' for k, v in self.path_attrs.items())
        fill = "" if "fill" in self.path_attrs else ' fill="black"'
        return (f'<svg xmlns="http://www.w3.org/2000/svg" {attrs}>'
                f'<path d="{d}" {style}{fill}/></svg>')

    @property
    def size(self) -> tuple[int, int]:
        return int(float(self.root.get("width"))), int(float(self.root.get("height")))


# ----------------------------------------------------------------------------- rendering


def _mask(png: bytes | Image.Image) -> np.ndarray:
    im = png if isinstance(png, Image.Image) else Image.open(io.BytesIO(png))
    grey = np.asarray(im.convert("L"), dtype=np.float64)
    return grey < 128


def _cairo_mask(svg: str, size) -> np.ndarray:
    png = cairosvg.svg2png(bytestring=svg.encode(), output_width=size[0], output_height=size[1],
                           background_color="white")
    return _mask(png)


def _screenshot(tmp_path: Path, svg_name: str, times: list[float], size) -> list[np.ndarray]:
    """Chromium's drawing of ``svg_name`` paused at each of ``times`` (one mask per time)."""
    objects = "\n".join(
        f'<object id="o{i}" data="{svg_name}" type="image/svg+xml" '
        f'style="position:absolute;top:0;left:{i * CELL}px"></object>'
        for i in range(len(times)))
    page = tmp_path / "page.html"
    page.write_text(f"""<!doctype html>
<html><head><style>body {{ margin: 0; background: #fff; }}</style></head><body>
{objects}
<script>
const TIMES = {list(times)};
window.addEventListener("load", () => {{
  TIMES.forEach((t, i) => {{
    const svg = document.getElementById("o" + i).contentDocument.documentElement;
    svg.pauseAnimations();
    svg.setCurrentTime(t);
  }});
}});
</script></body></html>
""")
    shot = tmp_path / "shot.png"
    cmd = [CHROMIUM, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}",
           f"--window-size={len(times) * CELL},{size[1] + 40}", "--virtual-time-budget=5000",
           f"--screenshot={shot}", page.as_uri()]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert shot.exists(), f"Chromium wrote no screenshot (exit {proc.returncode}):\n{proc.stderr[-2000:]}"
    grey = Image.open(shot)
    w, h = size
    return [_mask(grey.crop((i * CELL, 0, i * CELL + w, h))) for i in range(len(times))]


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    return float((a & b).sum() / max(1, (a | b).sum()))


# ----------------------------------------------------------------------------- the test

CASES = [
    # (options, times in seconds, animation length in seconds)
    (["--frames", "13"], [0.0, 0.37, 0.9, 1.5, 1.95]),
    (["--frames", "9", "--easing", "ease-in-out", "--loop", "once"], [0.3, 1.0, 1.7, 2.5]),
    (["--frames", "9", "--loop", "pingpong", "--duration", "1"], [0.4, 1.0, 1.3, 1.8]),
]


@pytest.mark.parametrize("options,times", CASES, ids=["linear", "ease-once", "pingpong"])
def test_chromium_draws_the_frame_of_each_time(tmp_path, options, times):
    out = tmp_path / "anim.svg"
    # The output takes the source's width and height (issue 11): a 400 px copy of
    # the 16 px icon gives silhouettes large enough to compare pixel by pixel.
    star = tmp_path / "star.svg"
    star.write_text((SAMPLES / "bootstrap-star-fill.svg").read_text()
                    .replace('width="16" height="16"', 'width="400" height="400"'))
    result = CliRunner().invoke(main, ["morph", str(star),
                                       str(SAMPLES / "bootstrap-pentagon-fill.svg"), "-o", str(out),
                                       "-q", *options])
    assert result.exit_code == 0, result.output
    anim = Animation(out.read_text())
    shots = _screenshot(tmp_path, out.name, times, anim.size)
    rows = []
    for t, seen in zip(times, shots):
        want = _cairo_mask(anim.static(anim.at(t)), anim.size)
        # A wrong time, a tenth of the animation away, as a control.
        wrong = _cairo_mask(anim.static(anim.at(t + 0.1 * anim.dur + 0.05)), anim.size)
        iou, control = _iou(seen, want), _iou(seen, wrong)
        count = seen.sum() / want.sum()
        rows.append((t, iou, count, control))
        assert want.sum() > 0.2 * want.size, "the expected frame should fill a good part of the image"
        assert iou >= 0.985, f"t = {t} s: silhouette IoU {iou:.4f} (control at a wrong time {control:.4f})"
        assert abs(count - 1) <= 0.02, f"t = {t} s: Chromium filled {count:.4f} x the expected pixels"
        assert iou >= control, f"t = {t} s: a wrong time matches better ({control:.4f} > {iou:.4f})"
    print("\n".join(f"t = {t:5.2f} s  IoU {i:.4f}  filled ratio {c:.4f}  wrong-time IoU {w:.4f}"
                    for t, i, c, w in rows))
    # The comparison can tell times apart (when the shape moves at all in 0.1 x duration).
    assert any(i > w + 0.01 for _, i, _, w in rows)
