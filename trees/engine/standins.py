"""Scripted stand-ins for nodes, put in by path glob when a tree is built (BehaviorTree.CPP's
substitution rules): tree-level tests replace robot leaves with them to test the logic alone,
and data generators cut a tree short (`pegbt.trees.learning`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from py_trees.common import Status

from pegbt.skills.base import Context, Skill, declared
from pegbt.trees.engine.spec import NodeSpec


class _Scripted(Skill):
    """A leaf that plays a script: one status per tick of an activation, the last one held."""

    def __init__(self, spec: NodeSpec, ctx: Context, script: StandIn) -> None:
        super().__init__(spec.name, {}, ctx, spec.path, spec.key_map)
        self.script = script
        self.tick_index = 0
        # a stand-in's declaration is its script: it writes what the script names, reads nothing
        self._writable = declared(script.writes)
        self._readable = set(self._writable)

    def initialise(self) -> None:
        self.tick_index = 0

    def update(self) -> Status:
        statuses = self.script.statuses
        status = statuses[min(self.tick_index, len(statuses) - 1)]
        self.tick_index += 1
        if status == Status.RUNNING:
            return status
        for key, value in self.script.writes.items():
            self.write(key, value)
        return self.fail(self.script.reason) if status == Status.FAILURE else status


class StandIn:
    """A scripted replacement for a node: a status sequence, or RUNNING for `ticks` ticks and
    then `result`; writes `writes` to the blackboard when it finishes."""

    def __init__(
        self,
        statuses: Sequence[str] | None = None,
        *,
        ticks: int = 0,
        result: str = "SUCCESS",
        writes: Mapping[str, Any] | None = None,
        reason: str = "scripted failure",
    ) -> None:
        names = list(statuses) if statuses is not None else ["RUNNING"] * ticks + [result]
        if not names:
            raise ValueError("a stand-in needs at least one status")
        self.statuses = [Status[name.upper()] for name in names]
        self.writes = dict(writes or {})
        self.reason = reason

    @classmethod
    def succeed(cls, ticks: int = 0, writes: Mapping[str, Any] | None = None) -> StandIn:
        return cls(ticks=ticks, result="SUCCESS", writes=writes)

    @classmethod
    def fail(cls, ticks: int = 0, reason: str = "scripted failure") -> StandIn:
        return cls(ticks=ticks, result="FAILURE", reason=reason)

    @classmethod
    def running(cls) -> StandIn:
        return cls(["RUNNING"])

    def __call__(self, spec: NodeSpec, ctx: Context) -> Skill:
        return _Scripted(spec, ctx, self)
