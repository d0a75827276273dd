"""svgpathtools without scipy.integrate at import time.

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


class _Finder(importlib.abc.MetaPathFinder):
    """Wraps the loading of ``svgpathtools.path`` with the stand-in."""

    def find_spec(self, name, path=None, target=None):
        if name != "svgpathtools.path" or "scipy.integrate" in sys.modules:
            return None
        for finder in sys.meta_path:
            if finder is self or not hasattr(finder, "find_spec"):
                continue
            spec = finder.find_spec(name, path, target)
            if spec is not None and spec.loader is not None:
                spec.loader = _Loader(spec.loader)
                return spec
        return None


class _Loader(importlib.abc.Loader):
    def __init__(self, real):
        self.real = real

    def create_module(self, spec):
        return self.real.create_module(spec)

    def exec_module(self, module):
        stand_in = _StandIn("scipy.integrate")
        stand_in.quad = _quad
        sys.modules["scipy.integrate"] = stand_in
        try:
            self.real.exec_module(module)
        finally:
            if sys.modules.get("scipy.integrate") is stand_in:
                del sys.modules["scipy.integrate"]


_FINDER = _Finder()


def install() -> None:
    """Add the hook (once); it acts only if svgpathtools is not loaded yet."""
    if _FINDER not in sys.meta_path and "svgpathtools.path" not in sys.modules:
        sys.meta_path.insert(0, _FINDER)
