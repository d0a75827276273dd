"""Sorted distinct values and the median of an array: ``np.unique`` and ``np.median`` without their start-up cost.

numpy's ``unique`` (and ``median``) import ``numpy.ma`` on their first call,
about 25 ms of a ``regmorph morph`` process that uses no masked array; a
sort and a neighbour comparison give the same values.
"""

from __future__ import annotations

import numpy as np

__all__ = ["distinct", "distinct_rows", "median"]


def distinct(values) -> np.ndarray:
    """The sorted distinct values of ``values`` (flattened), as ``np.unique(values)``.

    >>> distinct(np.array([3, 1, 3, 2, 1])).tolist()
    [1, 2, 3]
    >>> distinct(np.array([0.5, 0.25, 0.5])).tolist()
    [0.25, 0.5]
    """
    a = np.sort(np.asarray(values).ravel())
    if a.size < 2:
        return a
    keep = np.empty(a.size, dtype=bool)
    keep[0] = True
    np.not_equal(a[1:], a[:-1], out=keep[1:])
    return a[keep]


def distinct_rows(rows) -> np.ndarray:
    """The distinct rows of a 2-D array in lexicographic order, as ``np.unique(rows, axis=0)``.

    >>> distinct_rows(np.array([[2, 1], [0, 5], [2, 1], [0, 3]])).tolist()
    [[0, 3], [0, 5], [2, 1]]
    """
    a = np.asarray(rows)
    if len(a) < 2:
        return a.copy()
    a = a[np.lexsort(a.T[::-1])]
    keep = np.empty(len(a), dtype=bool)
    keep[0] = True
    np.any(a[1:] != a[:-1], axis=1, out=keep[1:])
    return a[keep]


def median(x) -> float:
    """``np.median`` of a 1-D array, the same value, without the numpy.ma import np.median makes.

    >>> median(np.array([3.0, 1.0, 2.0, 10.0]))
    2.5
    """
    x = np.asarray(x)
    k = x.size // 2
    if x.size % 2:
        return float(np.partition(x, k)[k])
    part = np.partition(x, [k - 1, k])
    return float((part[k - 1] + part[k]) / 2)
