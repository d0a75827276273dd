"""Issue 17, items 7 and 8: huge arc radii evaluated stably; an anchor just before the start."""

from __future__ import annotations

import numpy as np
import pytest

from io_svg.read import read_shape
from io_svg.sample import Curve
from morphcore.polygon import turning_number

from .iosvg_common import svg

pytestmark = pytest.mark.reliability

#: The flat side of the triangle may bulge by at most its sagitta c^2 / 8R plus rounding.
BULGE_TOL = 1e-9


def _triangle(R: str) -> bytes:
    return svg(f'<path d="M0 0 A {R} {R} 0 0 1 10 0 L10 10 Z"/>')


@pytest.mark.parametrize("R", ["1e6", "1e7", "1e8", "1e9", "1e20", "1e40", "1e60", "1e80", "1e154", "1e200",
                               "1e300"])
def test_a_huge_arc_radius_is_its_chord(R):
    shape = read_shape(_triangle(R), name="tri.svg")
    (path,) = shape.subpaths
    c = Curve(path)
    P = c.points(np.arange(400) / 400)
    assert turning_number(P) == 1
    # the side from (0, 0) to (10, 0) stays within its sagitta of the chord
    side = P[(P[:, 0] > 1) & (P[:, 0] < 9.9) & (np.abs(P[:, 1]) < 0.5)]  # not the diagonal y = x
    assert len(side) > 50
    assert np.max(np.abs(side[:, 1])) <= 100 / (8 * float(R)) + BULGE_TOL
    area = 0.5 * abs(np.sum(P[:, 0] * np.roll(P[:, 1], -1) - np.roll(P[:, 0], -1) * P[:, 1]))
    assert area == pytest.approx(50, rel=1e-3)


@pytest.mark.parametrize("sweep", [0, 1])
def test_a_moderately_flat_arc_bulges_to_the_same_side_as_svgpathtools(sweep):
    """R = 2e4 against a chord of 10: built as a cubic here; the arc of svgpathtools agrees."""
    from svgpathtools import Arc

    shape = read_shape(svg(f'<path d="M0 0 A 2e4 3e4 30 0 {sweep} 10 3 L10 10 Z"/>'), name="a.svg")
    seg = shape.subpaths[0][0]
    ref = Arc(0j, complex(2e4, 3e4), 30, False, bool(sweep), 10 + 3j)
    assert max(abs(seg.point(t) - ref.point(t)) for t in np.linspace(0, 1, 11)) < 1e-7


def test_an_anchor_just_before_the_start_stays_before_it():
    """Curve.nearest_s wraps round index 0: a point on the last side, 1e-3 before the start, is near s = 1."""
    shape = read_shape(svg('<path d="M2 2H18V18H2Z"/>'), name="sq.svg")
    c = Curve(shape.subpaths[0])
    s = c.nearest_s(np.array([2.0, 2.0 + 1e-3]))
    assert s == pytest.approx(1 - 1e-3 / 64, abs=1e-9)
    assert c.nearest_s(np.array([2.0 + 1e-3, 2.0])) == pytest.approx(1e-3 / 64, abs=1e-9)


# ----------------------------------------------------------------------------- items 6 and 16: GIF


def _square(size: float) -> str:
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50" viewBox="0 0 20 10">'
            f'<rect width="{size}" height="{size}"/></svg>')


@pytest.mark.parametrize("loop, shown", [("repeat", 6), ("once", 6), ("pingpong", 10)])
def test_gif_frames_are_streamed_one_at_a_time(loop, shown):
    """The writer asks for a frame only after the previous one is written: one frame in memory."""
    pytest.importorskip("cairosvg")
    import io

    from PIL import Image

    from io_svg.raster import write_gif

    events = []

    class Sink(io.BytesIO):
        def write(self, b):
            events.append("write")
            return super().write(b)

    def frames():
        for k in range(6):
            events.append(f"frame {k}")
            yield _square(2 + k)

    sink = Sink()
    write_gif(sink, frames(), count=6, frame_ms=1000 / 29.5, loop=loop, width=40)
    pulls = [i for i, e in enumerate(events) if e.startswith("frame")]
    assert all("write" in events[a:b] for a, b in zip(pulls, pulls[1:]))  # a write between two pulls
    with Image.open(io.BytesIO(sink.getvalue())) as im:
        assert im.n_frames == shown and im.size == (40, 20)
        assert ("loop" in im.info) is (loop != "once")
        delays = []
        for k in range(im.n_frames):
            im.seek(k)
            delays.append(im.info["duration"])
    assert set(delays) <= {30, 40}
    # the running total follows the exact times: frame k starts at round(k x 33.9 ms) to the centisecond
    starts = np.cumsum([0] + delays[:-1])
    assert np.all(np.abs(starts - np.arange(shown) * 1000 / 29.5) <= 5)


def test_a_gif_at_29_5_fps_lasts_its_duration():
    """--fps 29.5 over 2 s: 60 frames of 30 or 40 ms, the first 59 exactly 2 s (was 30 ms each: 1.8 s)."""
    pytest.importorskip("cairosvg")
    import tempfile
    from pathlib import Path

    from click.testing import CliRunner
    from PIL import Image

    from regmorph_cli.main import main

    root = Path(__file__).resolve().parents[2]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "a.gif"
        result = CliRunner().invoke(main, ["morph", str(root / "samples" / "bootstrap-star-fill.svg"),
                                           str(root / "samples" / "bootstrap-pentagon-fill.svg"),
                                           "--fps", "29.5", "--width", "40", "-q", "-o", str(out)])
        assert result.exit_code == 0, result.output
        with Image.open(out) as im:
            delays = []
            for k in range(im.n_frames):
                im.seek(k)
                delays.append(im.info["duration"])
    assert len(delays) == 60 and set(delays) == {30, 40}
    assert sum(delays[:-1]) == 2000
