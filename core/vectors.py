"""Small vector helpers the controllers and leaves share: 6-vectors [linear(3), angular(3)]."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def vector6(values: Sequence[float] | np.ndarray, name: str) -> np.ndarray:
    """`values` as a float 6-vector [x, y, z, rx, ry, rz]; ValueError naming `name` otherwise."""
    array = np.asarray(values, float).reshape(-1)
    if array.shape != (6,):
        raise ValueError(f"{name} needs 6 components [x, y, z, rx, ry, rz], got {array.shape[0]}")
    return array


def clip_norm(vector: np.ndarray, limit: float) -> np.ndarray:
    """`vector` scaled down to length `limit` when it is longer; itself otherwise."""
    norm = float(np.linalg.norm(vector))
    return vector * (limit / norm) if norm > limit else vector


def rotate6(rotation: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """A wrench or twist re-expressed by `rotation` (3x3), both parts about the same point."""
    return np.concatenate([rotation @ vector[:3], rotation @ vector[3:]])
