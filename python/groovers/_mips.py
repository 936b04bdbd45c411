"""Mip chains of baked maps (docs/maps.md "Mip chain"): area-weighted box filtering of any size.

Each level halves both sides (rounding down, never below 1) until the map is 1 x 1. An output
texel averages exactly the part of the level above that its square covers: for an even side the
two texels under it, for an odd side three, weighted by how much of each it covers (a texel of
the level above lies partly under two output texels). The filter is separable, so each axis is
filtered on its own.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["box_down", "majority_down", "mip_sizes", "renormalised"]


def mip_sizes(rows: int, cols: int) -> list[tuple[int, int]]:
    """(rows, cols) of each level below (rows, cols), down to (1, 1).

    Examples
    --------
    >>> mip_sizes(5, 8)
    [(2, 4), (1, 2), (1, 1)]
    """
    sizes = []
    while (rows, cols) != (1, 1):
        rows, cols = max(1, rows // 2), max(1, cols // 2)
        sizes.append((rows, cols))
    return sizes


def _axis_down(a: npt.NDArray[np.float64], axis: int) -> npt.NDArray[np.float64]:
    """`a` filtered to half its size along `axis` (area weights; at most three taps)."""
    n = a.shape[axis]
    m = max(1, n // 2)
    if m == n:
        return a
    width = n / m  # in [2, 3): the input texels under one output texel
    start = np.arange(m) * width
    out = np.zeros(a.shape[:axis] + (m,) + a.shape[axis + 1:], np.float64)
    shape = [1] * a.ndim
    shape[axis] = m
    for tap in range(3):
        idx = np.floor(start).astype(np.int64) + tap
        lo = np.maximum(start, idx)
        hi = np.minimum(start + width, idx + 1)
        weight = np.clip(hi - lo, 0.0, None) / width
        out += np.take(a, np.minimum(idx, n - 1), axis=axis) * weight.reshape(shape)
    return out


def box_down(a: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """The next level of an (H, W) or (H, W, C) map: area average over each output texel.

    Examples
    --------
    >>> box_down(np.array([[0.0, 1.0, 2.0]])).tolist()  # three texels into one
    [[1.0]]
    >>> box_down(np.arange(4.0).reshape(2, 2)).tolist()
    [[1.5]]
    """
    x = np.asarray(a, np.float64)
    return _axis_down(_axis_down(x, 0), 1)


def renormalised(n: npt.NDArray[np.float64]) -> npt.NDArray[np.float32]:
    """Unit vectors along (H, W, 3) `n`; +z where the average cancelled to (nearly) zero."""
    length = np.linalg.norm(n, axis=-1, keepdims=True)
    flat = length[..., 0] < 1e-12
    out = n / np.where(length < 1e-12, 1.0, length)
    out[flat] = (0.0, 0.0, 1.0)
    return out.astype(np.float32)


def majority_down(index: npt.NDArray[np.int32]) -> npt.NDArray[np.int32]:
    """The next level of an index map: the index covering the largest area of each output
    texel (the same weights as :func:`box_down`); a tie goes to the lower index.

    Examples
    --------
    >>> majority_down(np.array([[2, 2], [1, 3]], np.int32)).tolist()
    [[2]]
    >>> majority_down(np.array([[3, 1]], np.int32)).tolist()  # a tie: the lower index
    [[1]]
    """
    values = np.unique(index)
    rows, cols = index.shape
    best = np.full((max(1, rows // 2), max(1, cols // 2)), values[0], np.int32)
    best_area = np.full(best.shape, -1.0)
    for v in values:  # ascending: a later value wins only with strictly more area
        area = box_down((index == v).astype(np.float64))
        better = area > best_area + 1e-12
        best[better] = v
        best_area[better] = area[better]
    return best
