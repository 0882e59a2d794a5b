"""The interface between the runner and a cell: what any cell (the built-in clock, the MuJoCo
cell in `pegbt.sim`, later a real cell) offers. Structural: cells never import `pegbt.trees`.

A cell opens seeded episodes. An episode gives the tree a clock and its capabilities (the
protocols of `pegbt.skills.capabilities`), advances the world by one control period per tick,
and owns a task: the judge (dm_control's Task is the model), which alone may read ground truth.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol, TypeVar, runtime_checkable

from pegbt.core.pose import Pose
from pegbt.core.verdict import Outcome, Verdict
from pegbt.skills.capabilities import Clock

__all__ = ["Cell", "Episode", "EpisodeT_co", "HoleTask", "Outcome", "Task", "Verdict"]


class Task(Protocol):
    """The judge of one episode: termination, success and privileged ground truth. The runner,
    benchmarks, data generators and a Gymnasium env ask it; skills never see it."""

    def should_terminate_episode(self) -> str | None:
        """Why the episode must end now regardless of the tree (`physics: ...`), else None."""
        ...

    def judge(self, tree_status: Outcome) -> Verdict:
        """The episode's outcome once the tree has finished with `tree_status` (SUCCESS,
        FAILURE, or RUNNING when the episode was cut short)."""
        ...

    def metrics(self) -> dict[str, Any]:
        """Ground truth at this instant for traces and reports (JSON-serialisable)."""
        ...


@runtime_checkable
class HoleTask(Task, Protocol):
    """A task that knows where its hole truly is (the MuJoCo cell's; the clock's has none):
    traces record it beside the perceived hole."""

    def true_hole_pose(self) -> Pose:
        """The hole's frame now (its `position` in world, m)."""
        ...


class Episode(Protocol):
    """One seeded episode of a cell. The runner ticks the tree once per control period and then
    calls `advance()`, which applies the latest command and moves the world on by one period.

    Its parts are read, never replaced, by the runner: read-only here, so that an episode may
    hold its own kinds (a simulated clock, a task with ground truth beyond `Task`)."""

    @property
    def clock(self) -> Clock: ...

    @property
    def capabilities(self) -> Mapping[str, Any]:
        """Capability name (pegbt.skills.capabilities.CAPABILITIES) -> provider."""
        ...

    @property
    def task(self) -> Task: ...

    @property
    def control_period(self) -> float:
        """Seconds of simulation time per tick."""
        ...

    @property
    def time_limit(self) -> float:
        """Seconds of simulation time the episode may last."""
        ...

    def advance(self) -> None: ...

    def close(self) -> None: ...


EpisodeT_co = TypeVar("EpisodeT_co", bound=Episode, covariant=True)
"""The kind of episode a cell opens: what a caller that needs more than `Episode` (a MuJoCo
episode's model, its task's ground truth) is typed by, through the runner and its observers."""


class Cell(Protocol[EpisodeT_co]):
    @property
    def name(self) -> str: ...

    @property
    def capabilities(self) -> frozenset[str]:
        """What its episodes provide: checked against the tree before anything ticks."""
        ...

    def episode(self, seed: int) -> EpisodeT_co:
        """A new episode; episodes of one cell are independent and may advance side by side."""
        ...
