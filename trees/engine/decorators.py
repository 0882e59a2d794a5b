"""The modifiers as decorators, with BehaviorTree.CPP 4's semantics and on the cell's clock
(py_trees' own Timeout uses wall time). Each wraps one child; skipped children pass through
as skipped (see pegbt.trees.engine.composites)."""

from __future__ import annotations

from collections.abc import Iterator

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.skills.base import Context, Skill
from pegbt.trees.engine.composites import Outcomes, skipped
from pegbt.trees.engine.spec import FOREVER

_RUNNING, _SUCCESS, _FAILURE, _INVALID = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID
_EPSILON = 5e-10  # half a nanosecond absorbs the rounding of sums of control periods


class Decorator(Outcomes, Behaviour):
    """One child; stopping the decorator stops the child if it is running (or, when halted from
    above, if it ran at all)."""

    def __init__(self, name: str, child: Behaviour) -> None:
        super().__init__(name)
        self.decorated = child
        self.children = [child]
        child.parent = self

    def stop(self, new_status: Status) -> None:
        child = self.decorated
        if child.status is _RUNNING or (new_status is _INVALID and child.status is not _INVALID):
            child.stop(_INVALID)
        self.terminate(new_status)
        self.status = new_status

    def tick(self) -> Iterator[Behaviour]:
        """Tick the child and take `outcome()` of its status."""
        if self.status is not _RUNNING:
            self.initialise()
        child = self.decorated
        yield from child.tick()
        yield from self.skip() if skipped(child) else self.finish(self.outcome(child.status))

    def outcome(self, status: Status) -> Status:
        return status

    def update(self) -> Status:  # py_trees' abstract hook; tick() decides instead
        return self.status


class Invert(Decorator):
    """SUCCESS <-> FAILURE (BT.CPP Inverter)."""

    def outcome(self, status: Status) -> Status:
        return _FAILURE if status is _SUCCESS else _SUCCESS if status is _FAILURE else status


class Force(Decorator):
    """`force: success | failure`: the child's finished outcome replaced (BT.CPP ForceSuccess,
    ForceFailure)."""

    def __init__(self, name: str, child: Behaviour, status: Status) -> None:
        super().__init__(name, child)
        self.forced = status

    def outcome(self, status: Status) -> Status:
        return status if status is _RUNNING else self.forced


class KeepRunningUntilFailure(Decorator):
    """RUNNING while the child succeeds (it starts again on the next tick), FAILURE when it fails."""

    def outcome(self, status: Status) -> Status:
        return _FAILURE if status is _FAILURE else _RUNNING


class SimTimeout(Decorator):
    """FAILURE when the child is still RUNNING after `duration` s of simulation time. As BT.CPP
    4.10's Timeout (its timer halts the child when the time is up, and the next tick fails
    without ticking it), the first tick at or after the deadline stops the child and fails
    before ticking it: a child that would have finished in that tick has still timed out."""

    def __init__(self, name: str, child: Behaviour, duration: float, ctx: Context, path: str) -> None:
        super().__init__(name, child)
        self.duration, self.ctx, self.path = duration, ctx, path
        self.started = 0.0

    def initialise(self) -> None:
        self.started = self.ctx.clock.time

    def tick(self) -> Iterator[Behaviour]:
        if self.status is _RUNNING and self.ctx.clock.time - self.started >= self.duration - _EPSILON:
            self.ctx.report_failure(self.path, f"timeout after {self.duration:g} s")
            yield from self.finish(_FAILURE)  # stops the running child
            return
        yield from super().tick()


class Delay(Decorator):
    """RUNNING for `duration` s of simulation time, then the child is ticked in the same tick the
    time is up (BT.CPP Delay)."""

    def __init__(self, name: str, child: Behaviour, duration: float, ctx: Context) -> None:
        super().__init__(name, child)
        self.duration, self.ctx = duration, ctx
        self.started = 0.0

    def tick(self) -> Iterator[Behaviour]:
        child = self.decorated
        if self.status is not _RUNNING:
            self.started = self.ctx.clock.time
        if child.status is not _RUNNING and self.ctx.clock.time - self.started < self.duration - _EPSILON:
            yield from self.finish(_RUNNING)
            return
        yield from child.tick()
        yield from self.skip() if skipped(child) else self.finish(child.status)


class RunOnce(Decorator):
    """The child runs to completion once per episode; afterwards the node is skipped (BT.CPP
    RunOnce with then_skip)."""

    def __init__(self, name: str, child: Behaviour) -> None:
        super().__init__(name, child)
        self.done = False

    def tick(self) -> Iterator[Behaviour]:
        if self.done:
            yield from self.skip()
            return
        yield from super().tick()
        self.done = self.status is not _RUNNING


class Loop(Decorator):
    """`retry: N` (BT.CPP RetryUntilSuccessful: a failed attempt starts again) and `repeat: N`
    (BT.CPP Repeat: a success starts again), N or FOREVER. The next cycle starts in the tick the
    last one ended, as in BT.CPP, so no control period passes with no leaf commanding the arm.
    Forever loops start at most one cycle per tick that was not running before the tick, so a
    child that finishes at once cannot spin a tick without end."""

    def __init__(self, name: str, child: Behaviour, count: int, again: Status) -> None:
        super().__init__(name, child)
        self.count, self.again = count, again  # `again`: the child's status that starts another cycle
        self.cycles = 0

    def tick(self) -> Iterator[Behaviour]:
        child = self.decorated
        if self.status is not _RUNNING:
            self.cycles = 0
        resumed = child.status is _RUNNING  # this cycle began in an earlier tick
        while True:
            yield from child.tick()
            status = child.status
            if skipped(child):
                yield from self.skip()
                return
            if status is not self.again:
                yield from self.finish(status)
                return
            self.cycles += 1
            if self.count != FOREVER and self.cycles >= self.count:
                yield from self.finish(status)
                return
            if self.count == FOREVER and not resumed:
                yield from self.finish(_RUNNING)
                return
            resumed = False


class Guard(Decorator):
    """Ticks `condition` before the child on every tick; when it fails, the child is stopped and
    the guarded node fails (py_trees' EternalGuard; BT.CPP's `_while` skips instead)."""

    def __init__(self, name: str, child: Behaviour, condition: Behaviour, ctx: Context, path: str) -> None:
        super().__init__(name, child)
        self.condition, self.ctx, self.path = condition, ctx, path
        condition.parent = self

    def tick(self) -> Iterator[Behaviour]:
        if self.status is not _RUNNING and isinstance(self.condition, Skill):
            self.condition.reset()  # a new activation of the guarded node starts afresh
        yield from self.condition.tick()
        if self.condition.status is not _SUCCESS:
            why = getattr(self.condition, "reason", "")
            self.ctx.report_failure(
                self.path, f"guard '{self.condition.name}' turned false" + (f": {why}" if why else "")
            )
            yield from self.finish(_FAILURE)
            return
        yield from super().tick()

    def stop(self, new_status: Status) -> None:
        if self.condition.status is _RUNNING:
            self.condition.stop(_INVALID)
        super().stop(new_status)


class Precondition(Decorator):
    """`skip_if`, `success_if`, `failure_if`: `condition` is ticked when the node is about to
    start (not while it runs); when it holds, the node is skipped, succeeds or fails without
    starting (BT.CPP `_skipIf`, `_successIf`, `_failureIf`)."""

    def __init__(self, name: str, child: Behaviour, condition: Behaviour, kind: str, ctx: Context, path: str) -> None:
        super().__init__(name, child)
        self.condition, self.kind, self.ctx, self.path = condition, kind, ctx, path
        condition.parent = self

    def tick(self) -> Iterator[Behaviour]:
        if self.status is not _RUNNING:
            if isinstance(self.condition, Skill):
                self.condition.reset()
            yield from self.condition.tick()
            if self.condition.status is _SUCCESS:
                if self.kind == "skip_if":
                    yield from self.skip()
                    return
                if self.kind == "failure_if":
                    self.ctx.report_failure(self.path, f"failure_if '{self.condition.name}' held")
                yield from self.finish(_SUCCESS if self.kind == "success_if" else _FAILURE)
                return
        yield from super().tick()
