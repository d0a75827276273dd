"""Shared helpers and tolerances for the io_svg tests."""

import numpy as np

#: Coordinates read back from SVG agree to this (absolute, document units).
COORD_TOL = 1e-9
#: Arc-length parameters agree to this (fraction of the perimeter).
S_TOL = 1e-6


def svg(body: str, attrs: str = 'viewBox="0 0 100 100"') -> bytes:
    """A minimal SVG document around ``body``."""
    return f'<svg xmlns="http://www.w3.org/2000/svg" {attrs}>{body}</svg>'.encode()


def path_svg(d: str, extra: str = "") -> bytes:
    return svg(f'<path id="p" d="{d}" {extra}/>')


def vertices(path) -> np.ndarray:
    """Start points of every segment, as an (m, 2) array."""
    return np.array([[s.start.real, s.start.imag] for s in path])
