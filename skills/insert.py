"""Pushing the peg home once it is in the hole, compliant so the walls can align it."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from core.fields import Field
from core.pose import Pose
from skills.base import Skill
from skills.registry import register


@register
class Insert(Skill):
    """Push along the hole axis with lateral and angular compliance until the cell says inserted."""

    params = {
        "force": Field(float, "force", default=10.0, range=(0.0, 100.0), doc="axial push"),
        "stiffness": Field(float, "stiffness", default=200.0, range=(0.0, 1e6), doc="lateral spring"),
        "rot_stiffness": Field(float, "rotational_stiffness", default=2.0, range=(0.0, 1e4), doc="angular spring"),
        "damping": Field(float, "damping", default=150.0, range=(0.0, 1e5), doc="linear damping"),
    }
    needs_robot = True

    def initialise(self) -> None:
        a = self.args
        self.hole = self.robot.perceived_hole_pose()
        tcp = self.robot.tcp_pose()
        self.target = Pose(tcp.position, tcp.quaternion)
        k, kr, d = a["stiffness"], a["rot_stiffness"], a["damping"]
        self.stiffness = np.array([k, k, 0.0, kr, kr, kr])
        self.damping = np.array([d, d, d, 0.1, 0.1, 0.1])
        self.push = np.array([0.0, 0.0, -a["force"], 0.0, 0.0, 0.0])

    def update(self) -> Status:
        if self.robot.inserted():
            return Status.SUCCESS
        self.robot.command_wrench(self.push, self.target, self.stiffness, self.damping, self.hole)
        return Status.RUNNING
