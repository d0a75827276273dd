"""What a job computes from one input file alone, kept for the next job of a batch.

``regmorph batch`` runs many morphs in one worker process, and real batches use
the same files again and again (an icon set's morph matrix, one icon into many).
Inside :func:`per_file_caches` (each batch worker holds one) two things are kept:

- **shapes**: the :class:`io_svg.read.Shape` of an input, parsed, walked, outlined
  and grouped in layers, keyed by the SHA-256 of the file's bytes, its name (the
  shape's messages name it) and every option of the reading (``select``,
  ``subpath``, ``strokes``); at most :data:`MAX_SHAPES` shapes of at most
  :data:`MAX_SHAPE_SEGMENTS` path segments in all, least recently used dropped
  first (files above 1 MB, which the CLI reads by path, are never kept). A shape
  counts the outlined versions its reading builds too (``reading.built``, grown by
  later jobs' ``--strokes``): each is counted when it is added (:func:`built_grown`).
- **curves**: the :class:`io_svg.sample.Curve` of a subpath (arc-length table and
  exact turning number), keyed by the bytes of its segment arrays (what a Curve is
  made of: the same numbers give the same Curve, whichever file and fit they came
  from), at most :data:`MAX_CURVES` curves of :data:`MAX_CURVE_BYTES` of arrays in all.
  A kept curve's arrays are copies of their own (a job's curves are views into its
  shared tables, which one kept curve would otherwise keep alive), all counted.

The key of each is everything its result depends on, so a job gets the very
object it would have built: outputs stay byte-identical. A file changed between
two jobs has other bytes, hence another key. A reading that fails is not kept
(the next job meets the same error again, with the same line). What is handed out
is shared by later jobs: nothing downstream mutates a Shape or a Curve (a shape is
handed out as a shallow copy, and so is an outlined version of it; a curve's arrays,
its segments' and its turning's are made read-only, so that an
in-place change would raise instead of reaching the next job). Outside
:func:`per_file_caches` (``regmorph morph``, the library) nothing is kept.
"""

from __future__ import annotations

import contextlib
import hashlib
from collections import OrderedDict
from dataclasses import replace

import numpy as np

__all__ = ["MAX_SHAPES", "MAX_SHAPE_SEGMENTS", "MAX_CURVES", "MAX_CURVE_BYTES", "LRU", "per_file_caches", "cached_shape",
           "cached_curves", "stats"]

#: Most shapes a worker keeps (a shape of an icon is some tens of kB of Python objects).
MAX_SHAPES = 256
#: Most path segments of the shapes a worker keeps, in all: a shape takes about 1 kB of
#: memory per segment (900 subpaths of 15 segments each: 14 MB), so about 50 MB in all;
#: a shape with more segments alone is not kept (an icon has tens).
MAX_SHAPE_SEGMENTS = 50_000
#: Most curves a worker keeps (an icon has a few subpaths).
MAX_CURVES = 4096
#: Most bytes of curve arrays (arc-length tables, segments) a worker keeps, in all.
MAX_CURVE_BYTES = 64 << 20


class LRU:
    """A mapping bounded by a count and a total size, least recently used dropped first."""

    def __init__(self, count: int, size: float = float("inf")) -> None:
        self.count, self.size = count, size
        self._items: OrderedDict = OrderedDict()  # key -> (value, size)
        self.used = 0
        self.hits = self.misses = 0

    def __len__(self) -> int:
        return len(self._items)

    def get(self, key):
        """The value at ``key`` (now the most recently used), or None."""
        found = self._items.get(key)
        if found is None:
            self.misses += 1
            return None
        self.hits += 1
        self._items.move_to_end(key)
        return found[0]

    def put(self, key, value, size: float = 0) -> None:
        """Keep ``value`` at ``key`` unless it alone is over a bound; drop the oldest beyond them."""
        if key in self._items:
            self.used -= self._items.pop(key)[1]
        if size > self.size or self.count < 1:
            return
        self._items[key] = (value, size)
        self.used += size
        self._drop_oldest()

    def resize(self, key, size: float) -> None:
        """The value at ``key`` now takes ``size`` (it grew): :meth:`put` again."""
        found = self._items.get(key)
        if found is not None:
            self.put(key, found[0], size)

    def _drop_oldest(self) -> None:
        while len(self._items) > self.count or self.used > self.size:
            _, (_, dropped) = self._items.popitem(last=False)
            self.used -= dropped


_shapes: LRU | None = None
_curves: LRU | None = None


@contextlib.contextmanager
def per_file_caches(shapes: int = MAX_SHAPES, shape_segments: int = MAX_SHAPE_SEGMENTS,
                    curves: int = MAX_CURVES, curve_bytes: int = MAX_CURVE_BYTES):
    """Keep shapes and curves for the jobs run inside (a batch worker); the bounds as given."""
    global _shapes, _curves
    before = _shapes, _curves
    _shapes, _curves = LRU(shapes, shape_segments), LRU(curves, curve_bytes)
    try:
        yield
    finally:
        _shapes, _curves = before


def stats() -> dict:
    """Hits, misses and sizes of the caches in use (empty outside :func:`per_file_caches`)."""
    if _shapes is None or _curves is None:
        return {}
    return {"shapes": (_shapes.hits, _shapes.misses, len(_shapes), _shapes.used),
            "curves": (_curves.hits, _curves.misses, len(_curves), _curves.used)}


def cached_shape(data: bytes, name: str, options: tuple, read):
    """``read()``, the Shape of the file ``name`` whose bytes are ``data`` read with
    ``options`` (hashable), or the one read before with the same key (a shallow copy)."""
    if _shapes is None:
        return read()
    key = (hashlib.sha256(data).digest(), name, options)
    shape = _shapes.get(key)
    if shape is None:
        shape = read()
        _shapes.put(key, shape, shape_segments(shape))
    return replace(shape)


def shape_segments(shape) -> int:
    """Path segments a cached ``shape`` holds: its subpaths and those of every Shape its
    reading has built (outlined versions, :func:`io_svg.read.outline_strokes`), each path once."""
    shapes = [shape] + (list(shape.reading.built.values()) if shape.reading is not None else [])
    paths = {id(p): p for s in shapes for p in s.subpaths}
    return sum(len(p) for p in paths.values())


def built_grown(reading) -> None:
    """A Shape was added to ``reading.built``: the cached shape of that reading recounted
    (a later job outlining the strokes of a kept shape makes it hold more)."""
    if _shapes is None:
        return
    for key, (shape, _) in list(_shapes._items.items()):
        if shape.reading is reading:
            _shapes.resize(key, shape_segments(shape))


def _curve_key(path):
    """(the cache key of ``path``'s curve, its segment arrays), or (None, None)."""
    from .curve_turning import segment_arrays

    try:
        S = segment_arrays(path)
    except Exception:  # noqa: BLE001 - no curve: built (and refused) as without a cache
        return None, None
    return (S.kind.tobytes(), S.ctrl.tobytes(), S.arc.tobytes(), S.arc_delta.tobytes()), S


def _own(value, done: dict):
    """``value`` (an array, or a tuple of them) as arrays of their own (a view copied: it
    would keep the whole array it looks into alive), read-only. ``done``: the arrays met
    before, by the id of the original (an array held twice is copied and counted once)."""
    if isinstance(value, tuple):
        return tuple(_own(v, done) for v in value)
    if id(value) not in done:
        owned = value.copy() if value.base is not None else value
        owned.flags.writeable = False
        done[id(value)] = (value, owned)  # the original kept alive while ids are compared
    return done[id(value)][1]


def _freeze(curve) -> int:
    """Make ``curve`` keep only arrays of its own, read-only (those of its segments and its
    turning too, its lazy parts computed first so that nothing is added later); their bytes.

    Only curves that are kept pay for this: a job's curves share its tables (views)."""
    from morphcore.errors import RegmorphError

    curve.tangents()
    try:
        curve.turning  # noqa: B018 - a cached property, computed now
    except RegmorphError:  # not regular: no turning to keep (asked for again, it raises again)
        pass
    S = curve.segments
    S.beziers, S.columns  # noqa: B018 - cached properties, computed now
    done: dict = {}
    for holder in (S, curve._turning, curve):
        if holder is None:
            continue
        for name, value in list(vars(holder).items()):
            if isinstance(value, np.ndarray) or (isinstance(value, tuple) and value
                                                 and all(isinstance(v, np.ndarray) for v in value)):
                object.__setattr__(holder, name, _own(value, done))  # Segments, CurveTurning: frozen
    return sum(owned.nbytes for _, owned in done.values())


def cached_curves(paths: list, make) -> list:
    """``make(paths, segments)`` (a list of Curve, or of the error of a path that is none;
    ``segments``: each path's segment arrays when known, else None), the curves of paths
    seen before taken from the cache instead; the new ones kept."""
    if _curves is None:
        return make(paths)
    keys, segs = zip(*(_curve_key(p) for p in paths)) if paths else ((), ())
    out = [_curves.get(k) if k is not None else None for k in keys]
    todo = [i for i, c in enumerate(out) if c is None]
    if todo:
        for i, c in zip(todo, make([paths[i] for i in todo], [segs[i] for i in todo])):
            out[i] = c
            if keys[i] is not None and not isinstance(c, Exception):  # a curve, not why there is none
                _curves.put(keys[i], c, _freeze(c))
    return out
