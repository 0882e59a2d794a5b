"""The built-in `clock` cell: only a clock, for logic trees and their tests. No physics, no
capabilities, so a tree whose leaves need any is refused on it (unless they are stood in for),
and a task that judges by the tree alone (docs/design.md, "The loop")."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from pegbt.core.diagnostics import InputError
from pegbt.core.fields import Field, check_mapping
from pegbt.core.verdict import Outcome, Verdict
from pegbt.core.yamlnodes import Node, from_plain

CLOCK_FIELDS = {
    "control_period": Field(float, "time", default=0.008, range=(1e-4, 1.0), doc="tick period"),
    "time_limit": Field(float, "time", default=60.0, range=(1e-3, 1e6), doc="episode time limit"),
}


class TickClock:
    """Simulation time as a tick count times the period, so that it never drifts."""

    def __init__(self, period: float) -> None:
        self.period = period
        self.ticks = 0

    @property
    def time(self) -> float:
        return self.ticks * self.period


class ClockTask:
    """The judge of a logic tree: there is no world to look at, so the tree's own outcome is
    the episode's, nothing ends the episode early, and there is no ground truth to report."""

    def should_terminate_episode(self) -> str | None:
        return None

    def judge(self, tree_status: Outcome) -> Verdict:
        succeeded = tree_status == Outcome.SUCCESS
        return Verdict(succeeded, "" if succeeded else f"the tree ended {tree_status}")

    def metrics(self) -> dict[str, Any]:
        return {}


class ClockEpisode:
    """One episode of the clock cell: a tick count and nothing else."""

    capabilities: Mapping[str, Any] = MappingProxyType({})

    def __init__(self, period: float, time_limit: float) -> None:
        self.clock = TickClock(period)
        self.control_period = period
        self.time_limit = time_limit
        self.task = ClockTask()

    def advance(self) -> None:
        self.clock.ticks += 1

    def close(self) -> None:
        pass


class ClockCell:
    name = "clock"
    capabilities: frozenset[str] = frozenset()

    def __init__(self, overrides: Mapping[str, Any] | None = None) -> None:
        diagnostics: list = []
        site = Node({}, "--cell-param", 0, 0)
        for key, value in (overrides or {}).items():
            site.value[key] = site.keys[key] = from_plain(value, Node(None, f"--cell-param {key}", 0, 0))
        values = check_mapping(site, CLOCK_FIELDS, diagnostics, "clock cell parameter")
        if diagnostics:
            raise InputError(diagnostics)
        self.period: float = values["control_period"]
        self.time_limit: float = values["time_limit"]

    def episode(self, seed: int) -> ClockEpisode:
        return ClockEpisode(self.period, self.time_limit)
