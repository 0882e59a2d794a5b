"""The classifier's input: the last 25 wrist readings (0.2 s at 125 Hz, 004 Table 1), each the
mean of the last few raw readings (004 sec. 3.3 filters the F/T data by a moving mean).

Both histories are fixed arrays kept oldest first, shifted by one row per reading: the mean is
np.mean's arithmetic (the rows summed in the same order, then divided by their count), at a
fraction of the cost of building a list of readings into an array every tick (issue 11).

A reading is the wrist's F/T (Table 1's input) followed by the tcp twist at the same tick, which
a model may take as well (issue 14's input study): `INPUTS` names how many leading channels of a
row each input is."""

from __future__ import annotations

import numpy as np

LENGTH = 25
"""Readings in a window: 0.2 s at 125 Hz (004 Table 1)."""

INPUTS = {"ft": 6, "ft_twist": 12}
"""The classifier inputs: the leading channels of a window row each takes (F/T, then tcp twist)."""


class WrenchWindow:
    def __init__(self, length: int = LENGTH, mean_of: int = 5, channels: int = 6) -> None:
        self.length = length
        self._raw = np.zeros((mean_of, channels))
        self._filtered = np.zeros((length, channels))
        self._raw_count = 0
        self._count = 0

    @staticmethod
    def _append(history: np.ndarray, count: int, row: np.ndarray) -> int:
        """Put `row` after the `count` rows held (dropping the oldest when full); the new count."""
        if count == len(history):
            history[:-1] = history[1:]
            count -= 1
        history[count] = row
        return count + 1

    def push(self, wrench: np.ndarray) -> None:
        self._raw_count = self._append(self._raw, self._raw_count, np.asarray(wrench, float))
        mean = self._raw[: self._raw_count].sum(axis=0) / self._raw_count  # np.mean's sum, then divide
        self._count = self._append(self._filtered, self._count, mean)

    @property
    def full(self) -> bool:
        return self._count == self.length

    def array(self) -> np.ndarray:
        """(length, channels), oldest first."""
        return self._filtered[: self._count].copy()

    def clear(self) -> None:
        self._raw_count = 0
        self._count = 0
