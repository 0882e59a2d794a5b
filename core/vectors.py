"""Small vector helpers the controllers and leaves share: 6-vectors [linear(3), angular(3)], and
3-vector products without numpy's per-call overhead.

Controllers and sensors work on 3- and 6-vectors, where a numpy call costs microseconds of
argument handling for nanoseconds of arithmetic (`np.cross` alone was 5-15 us, several times a
tick; issue 11). The helpers here do the same IEEE operations in the same order as the numpy
functions they replace, so results are bit for bit those numpy gave: `norm` is numpy's own
sqrt(x . x) (`np.linalg.norm` of a real vector), `cross3` the separately rounded products and
differences of `np.cross`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def vector6(values: Sequence[float] | np.ndarray, name: str) -> np.ndarray:
    """`values` as a float 6-vector [x, y, z, rx, ry, rz]; ValueError naming `name` otherwise."""
    array = np.asarray(values, float).reshape(-1)
    if array.shape != (6,):
        raise ValueError(f"{name} needs 6 components [x, y, z, rx, ry, rz], got {array.shape[0]}")
    return array


def norm(vector: np.ndarray) -> float:
    """Euclidean length: `np.linalg.norm(vector)` (sqrt of the dot product of the values as
    floats, as numpy computes it for a real vector) without most of its argument handling."""
    if type(vector) is not np.ndarray or vector.dtype != np.float64:
        vector = np.asarray(vector, float)
    flat = vector.ravel()
    return math.sqrt(flat.dot(flat))


def clip_norm(vector: np.ndarray, limit: float) -> np.ndarray:
    """`vector` scaled down to length `limit` when it is longer; itself otherwise."""
    length = norm(vector)
    return vector * (limit / length) if length > limit else vector


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors, as `np.cross` computes it (a1 b2 - a2 b1, ...)."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def rotate6(rotation: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """A wrench or twist re-expressed by `rotation` (3x3), both parts about the same point."""
    return np.concatenate([rotation @ vector[:3], rotation @ vector[3:]])
