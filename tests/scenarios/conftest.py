"""Observers the scenario tests share. MuJoCo is bit-exact only within one release, so a scenario
test states what a mechanism guarantees over a small block of seeds (with it against without
it, where that lets the test fail) and reads the ground truth it needs from the task through
these; one seed's exact trajectory is a golden (`@pytest.mark.golden(mujoco=...)`, the pegbt
plug-in), skipped on any other release than the one it was recorded on."""

from __future__ import annotations

import fnmatch
from collections.abc import Callable
from typing import Any

from py_trees.common import Status

from pegbt.trees.engine.observers import Observer, PeakForce, Run
from pegbt.trees.results.result import EpisodeResult


class TaskAtEnd(Observer):
    """The true insertion depth (m) and the angle between the peg's and the hole's axes (rad) as
    the episode left them."""

    depth: float
    axis_angle: float

    def episode_started(self, run: Run) -> None:
        self._task = run.episode.task

    def episode_ended(self, run: Run, result: EpisodeResult) -> None:
        self.depth, self.axis_angle = self._task.insertion_depth(), self._task.axis_angle()


class AtStart(Observer):
    """`measure(task)` each time a node whose path matches `pattern` starts, in `values`."""

    def __init__(self, pattern: str, measure: Callable[[Any], float]) -> None:
        self.pattern, self.measure = pattern, measure
        self.values: list[float] = []

    def episode_started(self, run: Run) -> None:
        self._task = run.episode.task

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        if new == Status.RUNNING and fnmatch.fnmatchcase(path, self.pattern):
            self.values.append(self.measure(self._task))


class StopAfter(Observer):
    """Ends the episode (as the time limit does) once a node whose path matches `pattern` has
    left RUNNING `runs` times, or started them with `started`: a test that asks about the
    first tries pays for no more."""

    def __init__(self, pattern: str, runs: int = 1, *, started: bool = False) -> None:
        self.pattern, self.runs, self.started = pattern, runs, started
        self.count = 0

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        changed = new == Status.RUNNING if self.started else old == Status.RUNNING
        if changed and fnmatch.fnmatchcase(path, self.pattern):
            self.count += 1

    def should_stop(self, run: Run) -> str | None:
        event = "started" if self.started else "finished"
        return f"{self.pattern} {event} {self.runs} times" if self.count >= self.runs else None


class PeakForceDuring(PeakForce):
    """`PeakForce` over the runs of the nodes whose paths match `pattern` alone (None: none ran)."""

    def __init__(self, pattern: str) -> None:
        super().__init__()
        self.pattern = pattern
        self._running: set[str] = set()

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        if fnmatch.fnmatchcase(path, self.pattern):
            (self._running.add if new == Status.RUNNING else self._running.discard)(path)

    def advanced(self, run: Run) -> None:
        if self._running:
            super().advanced(run)
