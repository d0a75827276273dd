"""svgpathtools without scipy.integrate (and svgwrite) at import time.

``svgpathtools.path`` runs ``from scipy.integrate import quad`` when it is
imported, and scipy.integrate (which pulls in scipy.optimize, scipy.special
and scipy.linalg) costs about half a second: most of a small morph's run.
regmorph never measures a curve through svgpathtools (``io_svg.sample`` has
its own arc-length tables), so ``quad`` is only needed if a caller uses
svgpathtools' own ``length()``.

:func:`install` adds an import hook that, while svgpathtools is being loaded
and only then, lets ``scipy.integrate`` resolve to a stand-in module whose
``quad`` imports the real scipy.integrate on its first call and forwards to it.
The stand-in is removed as soon as svgpathtools is loaded, so any later
``import scipy.integrate`` gets the real module.

The same hook gives ``svgpathtools.paths2svg`` (svgpathtools' own SVG writer,
which regmorph never calls: it writes through :mod:`io_svg.svgtree`) a
stand-in ``svgwrite`` whose ``Drawing`` and ``text`` import the real svgwrite
on first use: svgwrite pulls in urllib, ssl and email, about 0.2 s.
"""

from __future__ import annotations

import importlib
import importlib.abc
import sys
import types

__all__ = ["install"]


def _quad(*args, **kwargs):
    """scipy.integrate.quad, imported on first use (the stand-in is gone by then)."""
    return importlib.import_module("scipy.integrate").quad(*args, **kwargs)


class _StandIn(types.ModuleType):
    """What ``from scipy.integrate import quad`` sees while svgpathtools loads."""


def _integrate_stand_in() -> types.ModuleType:
    stand_in = _StandIn("scipy.integrate")
    stand_in.quad = _quad
    return stand_in


def _svgwrite_drawing(*args, **kwargs):
    """svgwrite.Drawing, imported on first use."""
    return importlib.import_module("svgwrite").Drawing(*args, **kwargs)


class _LazyModule:
    """A module imported when one of its attributes is first asked for."""

    def __init__(self, name: str) -> None:
        self._name = name

    def __getattr__(self, attr):
        return getattr(importlib.import_module(self._name), attr)


def _svgwrite_stand_in() -> types.ModuleType:
    stand_in = _StandIn("svgwrite")
    stand_in.Drawing = _svgwrite_drawing
    stand_in.text = _LazyModule("svgwrite.text")
    return stand_in


#: svgpathtools module -> (the module it imports at load time, its stand-in's maker).
_STAND_INS = {
    "svgpathtools.path": ("scipy.integrate", _integrate_stand_in),
    "svgpathtools.paths2svg": ("svgwrite", _svgwrite_stand_in),
}


class _Finder(importlib.abc.MetaPathFinder):
    """Wraps the loading of ``svgpathtools.path`` and ``.paths2svg`` with their stand-ins."""

    def find_spec(self, name, path=None, target=None):
        if name not in _STAND_INS or _STAND_INS[name][0] in sys.modules:
            return None
        for finder in sys.meta_path:
            if finder is self or not hasattr(finder, "find_spec"):
                continue
            spec = finder.find_spec(name, path, target)
            if spec is not None and spec.loader is not None:
                spec.loader = _Loader(spec.loader, *_STAND_INS[name])
                return spec
        return None


class _Loader(importlib.abc.Loader):
    def __init__(self, real, replaced: str, make) -> None:
        self.real = real
        self.replaced = replaced
        self.make = make

    def create_module(self, spec):
        return self.real.create_module(spec)

    def exec_module(self, module):
        stand_in = self.make()
        sys.modules[self.replaced] = stand_in
        try:
            self.real.exec_module(module)
        finally:
            if sys.modules.get(self.replaced) is stand_in:
                del sys.modules[self.replaced]


_FINDER = _Finder()


def install() -> None:
    """Add the hook (once); it acts only if svgpathtools is not loaded yet."""
    if _FINDER not in sys.meta_path and "svgpathtools" not in sys.modules:
        sys.meta_path.insert(0, _FINDER)
