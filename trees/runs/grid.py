"""A sweep's grid of cell parameters as a lazy sequence of combinations: its size is a product,
its combination i and the place of a combination are computed on demand, so that no grid is
ever listed (10 paths x 10 values is refused by its size at once, where listing it took 3.8 GB)
and the first episode of an accepted one starts at once."""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, overload

from pegbt.core.diagnostics import Diagnostic, InputError

MAX_GRID_POINTS = 100_000
"""The most combinations one sweep may have (docs/tutorials/sweep.md): beyond it a sweep is
refused before anything runs; split it into several sweeps, or sample it."""


def point_key(point: Mapping[str, Any]) -> str:
    """A sweep combination as text: with the seed, what makes an episode of a sweep unique."""
    return json.dumps(dict(point), sort_keys=True, default=str)


def _value_key(value: Any) -> str:
    return json.dumps(value, sort_keys=True, default=str)


class Grid(Sequence[dict[str, Any]]):
    """Every combination of `{path: [values]}`, the last path varying fastest; the empty grid
    has none. Duplicate values of a path are refused: they would name one combination twice."""

    def __init__(self, grid: Mapping[str, Sequence[Any]]) -> None:
        self.paths = list(grid)
        self.values = [list(values) for values in grid.values()]
        self._places: list[dict[str, int]] = []
        problems = []
        for path, values in zip(self.paths, self.values, strict=True):
            places: dict[str, int] = {}
            for value in values:
                key = _value_key(value)
                if key in places:
                    problems.append(Diagnostic(f"--grid {path}", 0, 0, f"the value {key} is given twice"))
                places.setdefault(key, len(places))
            self._places.append(places)
        if problems:
            raise InputError(problems)
        self._size = math.prod(len(values) for values in self.values) if self.values else 0

    def __len__(self) -> int:
        return self._size

    @overload
    def __getitem__(self, index: int) -> dict[str, Any]: ...
    @overload
    def __getitem__(self, index: slice) -> list[dict[str, Any]]: ...
    def __getitem__(self, index: int | slice) -> dict[str, Any] | list[dict[str, Any]]:
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(self._size))]
        if not -self._size <= index < self._size:
            raise IndexError(index)
        rest, point = index % self._size, {}
        for path, values in zip(reversed(self.paths), reversed(self.values), strict=True):
            rest, digit = divmod(rest, len(values))
            point[path] = values[digit]
        return {path: point[path] for path in self.paths}

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return (self[i] for i in range(self._size))

    def place(self, point: Mapping[str, Any]) -> int | None:
        """The index of combination `point`, or None if it is not one of this grid's."""
        if set(point) != set(self.paths) or not self.paths:
            return None
        index = 0
        for path, values, places in zip(self.paths, self.values, self._places, strict=True):
            digit = places.get(_value_key(point[path]))
            if digit is None:
                return None
            index = index * len(values) + digit
        return index

    def refuse_beyond(self, limit: int = MAX_GRID_POINTS) -> None:
        """Refuse a grid of more than `limit` combinations, naming its size."""
        if self._size > limit:
            shape = " x ".join(str(len(values)) for values in self.values)
            message = f"{shape} = {self._size:,} combinations, more than the limit of {limit:,}"
            raise InputError([Diagnostic("--grid", 0, 0, message)])
