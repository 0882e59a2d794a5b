"""The interface between the runner and a cell: what any cell (the built-in clock, the MuJoCo
cell in `pegbt.sim`, later a real cell) offers. Structural: cells never import `pegbt.trees`.

A cell opens seeded episodes. An episode gives the tree a clock and its capabilities (the
protocols of `pegbt.skills.capabilities`), advances the world by one control period per tick,
and owns a task: the judge (dm_control's Task is the model), which alone may read ground truth.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

from pegbt.core.verdict import Verdict
from pegbt.skills.capabilities import Clock

__all__ = ["Cell", "Episode", "Task", "Verdict"]


class Task(Protocol):
    """The judge of one episode: termination, success and privileged ground truth. The runner,
    benchmarks, data generators and a Gymnasium env ask it; skills never see it."""

    def should_terminate_episode(self) -> str | None:
        """Why the episode must end now regardless of the tree (`physics: ...`), else None."""
        ...

    def judge(self, tree_status: str) -> Verdict:
        """The episode's outcome once the tree has finished with `tree_status` (SUCCESS,
        FAILURE, or RUNNING when the episode was cut short)."""
        ...

    def metrics(self) -> dict[str, Any]:
        """Ground truth at this instant for traces and reports (JSON-serialisable)."""
        ...


class Episode(Protocol):
    """One seeded episode of a cell. The runner ticks the tree once per control period and then
    calls `advance()`, which applies the latest command and moves the world on by one period."""

    clock: Clock
    capabilities: Mapping[str, Any]  # capability name (pegbt.skills.capabilities.CAPABILITIES) -> provider
    task: Task
    control_period: float  # s
    time_limit: float  # s of simulation time

    def advance(self) -> None: ...

    def close(self) -> None: ...


class Cell(Protocol):
    name: str
    capabilities: frozenset[str]  # what its episodes provide: checked against the tree before anything ticks

    def episode(self, seed: int) -> Episode:
        """A new episode; episodes of one cell are independent and may advance side by side."""
        ...
