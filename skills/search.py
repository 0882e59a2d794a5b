"""Blind hole search under force control: an Archimedean spiral in the surface plane while a
constant force presses the peg onto the surface, until the peg drops into the hole."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from core.fields import Field
from core.pose import Pose
from skills.base import Skill
from skills.controllers.spiral import ArchimedeanSpiral
from skills.registry import register


@register
class SpiralSearch(Skill):
    """Spiral on the surface under a constant push until the tip drops `drop` below the contact."""

    params = {
        "force": Field(float, "force", default=10.0, range=(0.0, 100.0), doc="push onto the surface"),
        "pitch": Field(float, "length", default=0.0008, range=(1e-5, 0.05), doc="distance between turns"),
        "speed": Field(float, "velocity", default=0.01, range=(1e-4, 0.2), doc="speed along the spiral"),
        "radius": Field(float, "length", default=0.006, range=(1e-4, 0.1), doc="give up beyond this radius"),
        "drop": Field(float, "length", default=0.001, range=(1e-5, 0.05), doc="fall below the contact height"),
        "stiffness": Field(float, "stiffness", default=2000.0, range=(1.0, 1e6), doc="lateral spring to the path"),
        "rot_stiffness": Field(float, "rotational_stiffness", default=20.0, range=(0.01, 1e4), doc="holds the tilt"),
        "damping": Field(float, "damping", default=100.0, range=(0.0, 1e5), doc="lateral damping"),
        "axial_damping": Field(float, "damping", default=400.0, range=(0.0, 1e5), doc="slows the drop into the hole"),
    }
    reads = ("contact_height",)
    needs_robot = True

    def initialise(self) -> None:
        a = self.args
        self.spiral = ArchimedeanSpiral(a["pitch"], a["speed"], a["radius"])
        self.hole = self.robot.perceived_hole_pose()
        self.orientation = self.robot.tcp_pose().quaternion
        self.surface = float(self.read("contact_height"))
        self.started = self.now
        k, kr, d = a["stiffness"], a["rot_stiffness"], a["damping"]
        self.stiffness = np.array([k, k, 0.0, kr, kr, kr])
        self.damping = np.array([d, d, a["axial_damping"], 0.05 * kr, 0.05 * kr, 0.05 * kr])
        self.push = np.array([0.0, 0.0, -a["force"], 0.0, 0.0, 0.0])

    def update(self) -> Status:
        height = self.robot.tcp_pose().relative_to(self.hole).position[2]
        if self.surface - height >= self.args["drop"]:
            return Status.SUCCESS
        t = self.now - self.started
        if self.spiral.exhausted(t):
            return self.fail(f"no hole within {self.args['radius'] * 1e3:g} mm of the perceived one")
        x, y = self.spiral.offset(t)
        target = Pose(self.hole.transform_point(np.array([x, y, self.surface])), self.orientation)
        self.robot.command_wrench(self.push, target, self.stiffness, self.damping, self.hole)
        return Status.RUNNING
