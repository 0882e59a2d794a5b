"""Leaves that are always registered, for logic trees and tests."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from py_trees.common import Status

from pegbt.core.entries import Entry
from pegbt.core.fields import Field
from pegbt.skills.base import Condition, Skill, declared
from pegbt.skills.registry import register


@register
class Wait(Skill):
    """RUNNING until `duration` of simulation time has passed, then SUCCESS."""

    params = {"duration": Field(float, "time", range=(0.0, float("inf")), doc="how long to wait")}

    def initialise(self) -> None:
        self.started = self.now

    def update(self) -> Status:
        # half a nanosecond absorbs the rounding of sums of control periods
        return Status.SUCCESS if self.now - self.started >= self.args["duration"] - 5e-10 else Status.RUNNING


@register
class Succeed(Skill):
    """SUCCESS at once."""

    finishes_at_once = True

    def update(self) -> Status:
        return Status.SUCCESS


@register
class Fail(Skill):
    """FAILURE at once, with an optional reason."""

    finishes_at_once = True

    params = {"reason": Field(str, default="Fail leaf reached", doc="reason reported for the failure")}

    def update(self) -> Status:
        return self.fail(self.args["reason"])


def _type_of(params: Mapping[str, Any], name: str) -> type:
    """The type of the entry a YAML value stands for (any, while the value is missing)."""
    return type(params[name]) if name in params else object


@register
class SetBlackboard(Skill):
    """Write `value` under `key` on the blackboard, then SUCCESS."""

    finishes_at_once = True

    params = {
        "key": Field(str, doc="blackboard key to write"),
        "value": Field(object, doc="any YAML value"),
    }

    @classmethod
    def entries_written(cls, params: Mapping[str, Any]) -> dict[str, Entry]:
        return declared([Entry(params["key"], _type_of(params, "value"))])  # a string value: a string entry

    def update(self) -> Status:
        self.write(self.args["key"], self.args["value"])
        return Status.SUCCESS


@register
class CheckBlackboard(Condition):
    """SUCCESS when the blackboard holds `equals` under `key`."""

    params = {
        "key": Field(str, doc="blackboard key to read"),
        "equals": Field(object, doc="the value the key must hold"),
    }

    @classmethod
    def entries_read(cls, params: Mapping[str, Any]) -> dict[str, Entry]:
        return declared([Entry(params["key"], _type_of(params, "equals"))])

    def check(self) -> bool | str:
        key, expected = self.args["key"], self.args["equals"]
        value = self.read(key, None)
        return value == expected or f"blackboard '{key}' is {value!r}, not {expected!r}"
