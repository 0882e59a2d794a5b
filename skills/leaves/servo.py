"""Position-controlled leaves (a velocity servo, a UR's speedL): free-space motion to the
perceived hole (004 S1), the guarded move that finds the surface (004 S2's exit, C2), and the
lift-and-turn that takes back a key's axial error with the wrist (001's reorientation, done by
the wrist instead of the hand)."""

from __future__ import annotations

import math

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.core.pose import Pose, quat_from_axis_angle, quat_mul
from pegbt.skills.base import Skill
from pegbt.skills.controllers.pose_servo import PoseServo
from pegbt.skills.entries import CONTACT_HEIGHT, SLOT_OFFSET
from pegbt.skills.geometry import estimated_axial_error, tilted_onto, upright
from pegbt.skills.registry import register


class ServoToPose(Skill):
    """Base of the leaves that move the peg to a pose under position control and succeed within
    a position and an orientation tolerance. Subclasses set the goal in `goal()`, called once
    when the leaf starts."""

    params = {
        "tolerance": Field(float, "length", default=0.0003, range=(1e-6, 0.05), doc="position error to reach"),
        "angle_tolerance": Field(float, "angle", default=0.01, range=(1e-5, 0.5), doc="orientation error to reach"),
        "gain": Field(float, "frequency", default=8.0, range=(0.1, 100.0), doc="position servo gain"),
        "max_speed": Field(float, "velocity", default=0.05, range=(1e-4, 1.0), doc="linear speed limit"),
        "max_angular_speed": Field(
            float, "angular_velocity", default=1.0, range=(1e-3, 20.0), doc="rotation speed limit"
        ),
    }
    needs = frozenset({"arm", "perception"})

    def goal(self) -> Pose:
        raise NotImplementedError

    def initialise(self) -> None:
        a = self.args
        self.servo = PoseServo(a["gain"], a["gain"], a["max_speed"], a["max_angular_speed"])
        self.target = self.goal()

    def update(self) -> Status:
        tcp = self.arm.tcp_pose()
        position_error, angle_error = self.servo.errors(tcp, self.target)
        if position_error <= self.args["tolerance"] and angle_error <= self.args["angle_tolerance"]:
            return Status.SUCCESS
        self.arm.command_twist(self.servo.twist(tcp, self.target))
        return Status.RUNNING


@register
class ApproachHole(ServoToPose):
    """Move above the perceived hole, the peg axis along the hole axis (004 S1, exit C1)."""

    paper = "004 Fig. 4, S1"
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
        hole = self.perception.perceived_hole_pose()
        tcp = self.arm.tcp_pose()
        if a["orientation"] == "vertical":
            axis = np.array([0.0, 0.0, 1.0])
            position = hole.position + a["height"] * axis
        else:
            axis = hole.z_axis
            position = hole.transform_point(np.array([0.0, 0.0, a["height"]]))
        return Pose(position, tilted_onto(tcp, axis))


@register
class Touch(Skill):
    """Move down the perceived hole axis until the wrist feels `contact_force`; records the
    contact height."""

    paper = "004 Fig. 4, C2"
    params = {
        "speed": Field(float, "velocity", default=0.01, range=(1e-4, 0.2), doc="approach speed"),
        "contact_force": Field(float, "force", default=3.0, range=(0.05, 100.0), doc="axial force that means contact"),
        "max_travel": Field(float, "length", default=0.02, range=(1e-4, 1.0), doc="fail without contact after this"),
    }
    writes = (CONTACT_HEIGHT,)
    needs = frozenset({"arm", "wrist", "perception"})

    def initialise(self) -> None:
        self.hole = self.perception.perceived_hole_pose()
        self.start = self.arm.tcp_pose().relative_to(self.hole).position[2]

    def update(self) -> Status:
        height = self.arm.tcp_pose().relative_to(self.hole).position[2]
        if self.wrist.wrench()[2] >= self.args["contact_force"]:  # the surface pushes the tip up along +z_tcp
            self.write("contact_height", float(height))
            return Status.SUCCESS
        if self.start - height > self.args["max_travel"]:
            return self.fail(f"no contact within {self.args['max_travel'] * 1e3:g} mm")
        self.arm.command_twist(np.array([0.0, 0.0, -self.args["speed"], 0.0, 0.0, 0.0]), self.hole)
        return Status.RUNNING


@register
class Reorient(ServoToPose):
    """Lift clear of the hole and turn the peg about its own axis by the estimated axial error,
    with the wrist, within the wrist range the arm has (001 section III does it in the hand)."""

    paper = "001 sec. III (by the wrist)"
    params = {
        **ServoToPose.params,
        "height": Field(float, "length", default=0.004, range=(0.0, 0.1), doc="tip height above the entry to turn at"),
        "gain": Field(float, "frequency", default=10.0, range=(0.1, 100.0), doc="pose servo gain"),
        "max_angular_speed": Field(float, "angular_velocity", default=6.0, range=(1e-3, 20.0), doc="turn rate limit"),
        "angle_tolerance": Field(float, "angle", default=0.005, range=(1e-5, 0.5), doc="axial error left when done"),
    }
    reads = (SLOT_OFFSET,)
    defaults = {SLOT_OFFSET.name: 0.0}

    def goal(self) -> Pose:
        hole = self.perception.perceived_hole_pose()
        tcp = self.arm.tcp_pose()
        self.error = estimated_axial_error(tcp, hole, self.read(SLOT_OFFSET.name))
        turn = quat_from_axis_angle(hole.z_axis, -self.error)
        return Pose(hole.transform_point(np.array([0.0, 0.0, self.args["height"]])), quat_mul(turn, upright(tcp, hole)))

    def update(self) -> Status:
        # the turn is counted from here; a wrist already turned has less left, which the
        # arm's clipping then shows as a turn that never reaches the tolerance (a timeout)
        reach = self.arm.wrist_range
        if abs(self.error) > reach:
            return self.fail(
                f"axial error {math.degrees(self.error):.0f} deg beyond the wrist range {math.degrees(reach):.0f} deg"
            )
        return super().update()


@register
class MoveBy(ServoToPose):
    """Move the tcp by `offset` in `world`, keeping its orientation: lift a grasped part off the
    table (001 Fig. 1), or move out of a fixed camera's view of the hole before it looks (002
    Fig. 1)."""

    paper = "001 Fig. 1 (lift), 002 Fig. 1"
    params = {
        **ServoToPose.params,
        "offset": Field(list, "length", default=[0.0, 0.0, 0.05], range=(-1.0, 1.0), length=3, doc="x, y, z in world"),
    }
    needs = frozenset({"arm"})

    def goal(self) -> Pose:
        tcp = self.arm.tcp_pose()
        return Pose(tcp.position + np.asarray(self.args["offset"], float), tcp.quaternion)


@register
class Tare(Skill):
    """Take the wrist's present reading as zero, out of contact: after picking a part up, so that
    its weight, which the sensor feels through the hand, reads as no contact."""

    paper = "004 eq. 1-2 (F_0, T_0)"
    needs = frozenset({"wrist"})
    finishes_at_once = True

    def update(self) -> Status:
        self.wrist.zero()
        return Status.SUCCESS
