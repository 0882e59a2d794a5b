"""Free-space motion and first contact: position control to the perceived hole (004 S1) and a
guarded move along the hole axis until the wrist feels the surface (004 S2's exit, C2)."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.core.pose import Pose, quat_between, quat_mul
from pegbt.skills.base import Skill
from pegbt.skills.controllers.pose_servo import PoseServo
from pegbt.skills.registry import register


def tilted_onto(tcp: Pose, axis: np.ndarray) -> np.ndarray:
    """The tcp orientation with its z axis tilted onto `axis`, keeping its turn about itself."""
    return quat_mul(quat_between(tcp.z_axis, axis), tcp.quaternion)


class ServoToPose(Skill):
    """Base of the leaves that move the peg to a pose under position control (a velocity
    servo, speedL) and succeed within a position and an orientation tolerance. Subclasses set
    the goal in `goal()`, called once when the leaf starts."""

    params = {
        "tolerance": Field(float, "length", default=0.0003, range=(1e-6, 0.05), doc="position error to reach"),
        "angle_tolerance": Field(float, "angle", default=0.01, range=(1e-5, 0.5), doc="orientation error to reach"),
        "gain": Field(float, "frequency", default=8.0, range=(0.1, 100.0), doc="position servo gain"),
        "max_speed": Field(float, "velocity", default=0.05, range=(1e-4, 1.0), doc="linear speed limit"),
        "max_rot_speed": Field(float, "angular_velocity", default=1.0, range=(1e-3, 20.0), doc="rotation speed limit"),
    }
    needs_robot = True

    def goal(self) -> Pose:
        raise NotImplementedError

    def initialise(self) -> None:
        a = self.args
        self.servo = PoseServo(a["gain"], a["gain"], a["max_speed"], a["max_rot_speed"])
        self.target = self.goal()

    def update(self) -> Status:
        tcp = self.robot.tcp_pose()
        position_error, angle_error = self.servo.errors(tcp, self.target)
        if position_error <= self.args["tolerance"] and angle_error <= self.args["angle_tolerance"]:
            self.robot.command_twist(np.zeros(6))
            return Status.SUCCESS
        self.robot.command_twist(self.servo.twist(tcp, self.target))
        return Status.RUNNING


@register
class ApproachHole(ServoToPose):
    """Move above the perceived hole, the peg axis along the hole axis (004 S1, exit C1)."""

    params = {
        **ServoToPose.params,
        "height": Field(float, "length", default=0.005, range=(0.0, 0.5), doc="tip height above the hole entry"),
        "tolerance": Field(float, "length", default=0.0003, range=(1e-6, 0.05), doc="C1: position error to reach"),
        "orientation": Field(
            str,
            default="hole",
            choices=("hole", "vertical"),
            doc="peg axis onto the perceived hole axis, or vertical above the perceived hole position "
            "when vision gives position only (004 S1: the hole's inclination is left to Align)",
        ),
    }

    def goal(self) -> Pose:
        a = self.args
        hole = self.robot.perceived_hole_pose()
        tcp = self.robot.tcp_pose()
        if a["orientation"] == "vertical":
            axis = np.array([0.0, 0.0, 1.0])
            position = hole.position + a["height"] * axis
        else:
            axis = hole.z_axis
            position = hole.transform_point(np.array([0.0, 0.0, a["height"]]))
        return Pose(position, tilted_onto(tcp, axis))


@register
class Touch(Skill):
    """Move down the perceived hole axis until the wrist feels `force`; records the contact height."""

    params = {
        "speed": Field(float, "velocity", default=0.01, range=(1e-4, 0.2), doc="approach speed"),
        "force": Field(float, "force", default=3.0, range=(0.05, 100.0), doc="axial force that means contact"),
        "max_travel": Field(float, "length", default=0.02, range=(1e-4, 1.0), doc="fail without contact after this"),
    }
    writes = ("contact_height",)
    needs_robot = True

    def initialise(self) -> None:
        self.hole = self.robot.perceived_hole_pose()
        self.start = self.robot.tcp_pose().relative_to(self.hole).position[2]

    def update(self) -> Status:
        height = self.robot.tcp_pose().relative_to(self.hole).position[2]
        if self.robot.wrench()[2] >= self.args["force"]:  # the surface pushes the tip up along +z_tcp
            self.robot.command_twist(np.zeros(6))
            self.write("contact_height", float(height))
            return Status.SUCCESS
        if self.start - height > self.args["max_travel"]:
            return self.fail(f"no contact within {self.args['max_travel'] * 1e3:g} mm")
        self.robot.command_twist(np.array([0.0, 0.0, -self.args["speed"], 0.0, 0.0, 0.0]), self.hole)
        return Status.RUNNING
