"""The built-in `clock` cell: only a clock, for logic trees and their tests. No physics."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pegbt.core.diagnostics import InputError
from pegbt.core.fields import Field, check_mapping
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


class ClockEpisode:
    robot = None

    def __init__(self, period: float, time_limit: float) -> None:
        self.clock = TickClock(period)
        self.control_period = period
        self.time_limit = time_limit

    def advance(self) -> None:
        self.clock.ticks += 1

    def abort_reason(self) -> str | None:
        return None

    def wrist_force(self) -> float | None:
        return None

    def sample(self) -> dict[str, Any] | None:
        return None

    def close(self) -> None:
        pass


class ClockCell:
    name = "clock"
    has_robot = False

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
