"""The classifier's input: the last 25 wrist readings (0.2 s at 125 Hz, 004 Table 1), each the
mean of the last few raw readings (004 sec. 3.3 filters the F/T data by a moving mean)."""

from __future__ import annotations

from collections import deque

import numpy as np


class WrenchWindow:
    def __init__(self, length: int = 25, mean_of: int = 5) -> None:
        self.length = length
        self._raw: deque[np.ndarray] = deque(maxlen=mean_of)
        self._filtered: deque[np.ndarray] = deque(maxlen=length)

    def push(self, wrench: np.ndarray) -> None:
        self._raw.append(np.asarray(wrench, float).copy())
        self._filtered.append(np.mean(self._raw, axis=0))

    @property
    def full(self) -> bool:
        return len(self._filtered) == self.length

    def array(self) -> np.ndarray:
        """(length, 6), oldest first."""
        return np.array(self._filtered)

    def clear(self) -> None:
        self._raw.clear()
        self._filtered.clear()
