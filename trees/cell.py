"""The interface between the runner and a cell: what any cell (the built-in clock, the MuJoCo
cell in `sim`, later a real cell) must offer. Structural: cells never import `trees`."""

from __future__ import annotations

from typing import Any, Protocol

from pegbt.skills.robot import Clock, Robot


class Episode(Protocol):
    """One seeded episode of a cell. The runner ticks the tree once per control period and then
    calls `advance()`, which applies the latest command and moves the world on by one period."""

    clock: Clock
    robot: Robot | None  # None on cells without a robot (the clock cell)
    control_period: float  # s
    time_limit: float  # s of simulation time

    def advance(self) -> None: ...

    def abort_reason(self) -> str | None:
        """Why the episode must end now regardless of the tree (`physics: ...`, `safety: ...`)."""
        ...

    def wrist_force(self) -> float | None:
        """Norm (N) of the force the wrist sensor reads now; None without a sensor."""
        ...

    def sample(self) -> dict[str, Any] | None:
        """Sensor data for the trace at this instant (JSON-serialisable); None without sensors."""
        ...

    def close(self) -> None: ...


class Cell(Protocol):
    name: str
    has_robot: bool  # False: trees with robot skills are refused before anything ticks

    def episode(self, seed: int) -> Episode: ...
