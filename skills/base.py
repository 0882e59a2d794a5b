"""The leaf base class: declared parameters and blackboard keys, sim-time access, reasons."""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal

import py_trees
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.skills.robot import Clock, Robot

_MISSING: Any = object()


@dataclass
class Context:
    """What every node of one episode shares: the cell's clock, the robot (None on the clock
    cell), the blackboard, the episode seed, and the failures reported so far (sim time, node
    path, reason)."""

    clock: Clock
    robot: Robot | None
    blackboard: dict[str, Any] = field(default_factory=dict)
    seed: int = 0  # the episode's: leaves that draw random numbers mix it into their own seed
    # bounded: a condition failing on every tick of a long episode must not grow memory
    failures: deque[tuple[float, str, str]] = field(default_factory=lambda: deque(maxlen=256))

    def report_failure(self, path: str, reason: str) -> None:
        self.failures.append((self.clock.time, path, reason))


class Skill(py_trees.behaviour.Behaviour):
    """Base of every leaf. Subclasses declare `params` (core.fields.Field per name), the
    blackboard keys they read and write, and implement py_trees' initialise/update/terminate.

    A leaf never blocks or steps physics: it reads sensors and sends one command per tick.
    Blackboard keys go through the node's `remap` (declared name -> name on the blackboard)."""

    kind: ClassVar[Literal["skill", "condition"]] = "skill"
    params: ClassVar[Mapping[str, Field]] = {}
    reads: ClassVar[tuple[str, ...]] = ()
    writes: ClassVar[tuple[str, ...]] = ()
    defaults: ClassVar[Mapping[str, Any]] = {}  # read keys with a default need no writer
    needs_robot: ClassVar[bool] = False

    def __init__(self, name: str, params: Mapping[str, Any], ctx: Context, path: str, remap: Mapping[str, str]) -> None:
        super().__init__(name)
        self.args = dict(params)
        self.ctx = ctx
        self.path = path
        self.remap = dict(remap)
        self.reason = ""

    @classmethod
    def summary(cls) -> str:
        return (cls.__doc__ or "").strip().splitlines()[0] if cls.__doc__ else ""

    @classmethod
    def keys_read(cls, params: Mapping[str, Any]) -> set[str]:
        """Blackboard keys read, before remapping; override when a parameter names the key."""
        return set(cls.reads)

    @classmethod
    def keys_written(cls, params: Mapping[str, Any]) -> set[str]:
        return set(cls.writes)

    def reset(self) -> None:
        """Forget state kept across ticks; a guard calls it on its condition whenever the node
        it guards starts, since a condition is initialised on every tick."""

    @property
    def robot(self) -> Robot:
        assert self.ctx.robot is not None, "the loader refuses robot skills on cells without a robot"
        return self.ctx.robot

    @property
    def now(self) -> float:
        return self.ctx.clock.time

    def read(self, key: str, default: Any = _MISSING) -> Any:
        name = self.remap.get(key, key)
        if name in self.ctx.blackboard:
            return self.ctx.blackboard[name]
        if default is not _MISSING:
            return default
        if key in self.defaults:
            return self.defaults[key]
        raise KeyError(name)

    def write(self, key: str, value: Any) -> None:
        self.ctx.blackboard[self.remap.get(key, key)] = value

    def fail(self, reason: str) -> Status:
        """Return FAILURE from update() with a reason the runner reports."""
        self.reason = reason
        self.ctx.report_failure(self.path, reason)
        return Status.FAILURE


class Condition(Skill):
    """A leaf that only checks: SUCCESS when it holds, FAILURE otherwise, never RUNNING."""

    kind = "condition"

    def check(self) -> bool | str:
        """True when the condition holds; False or a reason string when it does not."""
        raise NotImplementedError

    def update(self) -> Status:
        verdict = self.check()
        if verdict is True:
            return Status.SUCCESS
        return self.fail(verdict if isinstance(verdict, str) else f"{self.name} does not hold")
