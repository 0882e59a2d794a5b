"""Conditions on the robot's readings, for success checks and guards."""

from __future__ import annotations

import numpy as np

from pegbt.core.fields import Field
from pegbt.skills.base import Condition
from pegbt.skills.registry import register


@register
class Inserted(Condition):
    """The cell's success predicate: depth reached and axes aligned within its tolerances."""

    needs_robot = True

    def check(self) -> bool | str:
        return self.robot.inserted() or f"not inserted (depth {self.robot.insertion_depth() * 1e3:.2f} mm)"


@register
class ForceBelow(Condition):
    """The wrist force stays below `limit`: a root guard that stops the episode on a hard contact."""

    params = {"limit": Field(float, "force", default=50.0, range=(0.0, 1e4), doc="largest force allowed")}
    needs_robot = True

    def check(self) -> bool | str:
        force = float(np.linalg.norm(self.robot.wrench()[:3]))
        limit = self.args["limit"]
        return force < limit or f"wrist force {force:.1f} N above the {limit:g} N limit"
