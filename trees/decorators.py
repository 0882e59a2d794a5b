"""Decorators that run on the cell's clock (py_trees' own Timeout uses wall time)."""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.common import Status

from pegbt.skills.base import Context, Skill


class SimTimeout(py_trees.decorators.Decorator):
    """FAILURE when the child is still RUNNING after `duration` s of simulation time."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, duration: float, ctx: Context, path: str):
        super().__init__(name=name, child=child)
        self.duration, self.ctx, self.path = duration, ctx, path
        self.started = 0.0

    def initialise(self) -> None:
        self.started = self.ctx.clock.time

    def update(self) -> Status:
        if self.decorated.status != Status.RUNNING:
            return self.decorated.status
        if self.ctx.clock.time - self.started >= self.duration - 5e-10:
            self.ctx.report_failure(self.path, f"timeout after {self.duration:g} s")
            return Status.FAILURE
        return Status.RUNNING


class Guard(py_trees.decorators.Decorator):
    """Ticks `condition` before the child on every tick; when it fails, the child is stopped
    and the guarded node fails (BehaviorTree.CPP's `_while` precondition, py_trees' EternalGuard)."""

    def __init__(
        self,
        name: str,
        child: py_trees.behaviour.Behaviour,
        condition: py_trees.behaviour.Behaviour,
        ctx: Context,
        path: str,
    ):
        super().__init__(name=name, child=child)
        self.condition, self.ctx, self.path = condition, ctx, path
        condition.parent = self

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING and isinstance(self.condition, Skill):
            self.condition.reset()  # a new activation of the guarded node starts afresh
        yield from self.condition.tick()
        if self.condition.status != Status.SUCCESS:
            why = getattr(self.condition, "reason", "")
            self.ctx.report_failure(
                self.path, f"guard '{self.condition.name}' turned false" + (f": {why}" if why else "")
            )
            self.stop(Status.FAILURE)
            yield self
            return
        yield from super().tick()

    def update(self) -> Status:
        return self.decorated.status

    def stop(self, new_status: Status) -> None:
        if self.condition.status == Status.RUNNING:
            self.condition.stop(Status.INVALID)
        super().stop(new_status)
