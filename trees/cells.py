"""Which cell a run uses: the built-in clock, or a MuJoCo cell file (imported only when asked)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pegbt.trees.cell import Cell
from pegbt.trees.clock import ClockCell


def open_cell(ref: str | None, overrides: Mapping[str, Any] | None = None) -> Cell:
    """`clock` (the default without a cell) or a cell name / file for `sim.load_cell`."""
    if ref is None or ref == "clock":
        return ClockCell(overrides)
    from pegbt.sim import load_cell  # mujoco loads only for physics runs

    return load_cell(ref, dict(overrides or {}))
