"""The holding arm's family: the arm that holds the part with the hole as a compliant fixture
under task-space position control with a medium gain (001 sec. IV, eq. 15), over the
`holding_arm` capability. Its hand (the `left` hand of the hand leaves) grasps the part; these
leaves move it. The holder's last command stays in force when a leaf finishes, as a hand's
does: eq. 15 keeps regulating to the last target while the other arm works."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.core.pose import Pose
from pegbt.skills.base import Skill
from pegbt.skills.capabilities import HoldingArm
from pegbt.skills.registry import register


@register
class LiftPart(Skill):
    """Lift the held part by `offset` in `world` (001 Fig. 1: the left hand grasps and lifts
    the part with the hole): the holding arm's eq. 15 target moves there at `max_speed`, its
    orientation kept, and the leaf succeeds once the target has arrived and the grasp frame
    follows within `tolerance` (k_p 500-1000 N/m: the part's weight leaves it a few millimetres
    low)."""

    paper = "001 sec. IV, eq. 15; Fig. 1"
    needs = frozenset({"holding_arm"})
    params = {
        "offset": Field(list, "length", default=[0.0, 0.0, 0.06], range=(-1.0, 1.0), length=3, doc="x, y, z in world"),
        "max_speed": Field(float, "velocity", default=0.05, range=(1e-4, 1.0), doc="linear speed limit"),
        "tolerance": Field(
            float, "length", default=0.006, range=(1e-4, 0.05), doc="the grasp frame's distance from the target"
        ),
    }

    @property
    def holder(self) -> HoldingArm:
        return self.capability("holding_arm")

    def initialise(self) -> None:
        start = self.holder.held_target()
        self.start, self.quaternion = start.position.copy(), start.quaternion.copy()
        self.offset = np.asarray(self.args["offset"], float)
        self.started = self.now

    def update(self) -> Status:
        distance = float(np.linalg.norm(self.offset))
        travelled = min(distance, self.args["max_speed"] * (self.now - self.started))
        fraction = 1.0 if distance == 0.0 else travelled / distance
        goal = self.start + fraction * self.offset
        self.holder.hold_at(Pose(goal, self.quaternion))
        arrived = fraction >= 1.0
        if arrived and float(np.linalg.norm(self.holder.tcp_pose().position - goal)) <= self.args["tolerance"]:
            return Status.SUCCESS
        return Status.RUNNING
