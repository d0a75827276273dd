"""The paper-figure fixtures of tests/data/fixtures, loaded once (see make_fixtures.py there)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

FIXTURES = Path(__file__).resolve().parents[1] / "data" / "fixtures"
_DATA = json.loads((FIXTURES / "figures.json").read_text())


def pair(name: str) -> tuple[np.ndarray, np.ndarray]:
    """(P0, P1) of a vertex fixture in figures.json: "fig8_vertices" or "fig9_hexagons"."""
    d = _DATA[name]
    return np.array(d["P0"], dtype=np.float64), np.array(d["P1"], dtype=np.float64)


def limacon(b: float, n: int = 60) -> np.ndarray:
    """r = b + cos(s) at n points: turning number 1 for b > 1, 2 (an inner loop) for b < 1."""
    s = np.arange(n) * (2 * np.pi / n)
    r = b + np.cos(s)
    return np.c_[r * np.cos(s), r * np.sin(s)]


def figure_eight(n: int = 80) -> np.ndarray:
    """An asymmetric figure-eight: turning number 0."""
    s = np.arange(n) * (2 * np.pi / n)
    return np.c_[np.cos(s) * (1 + 0.3 * np.sin(s)), 0.5 * np.sin(2 * s) * (1 + 0.25 * np.cos(s))]


SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64)
