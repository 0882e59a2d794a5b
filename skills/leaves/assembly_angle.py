"""The assembly-angle family: 000's tilted insertion. `ThreePointContact` is its hole search
(sec. 2.1, eq. 1-2): from the perceived hole, the tilted peg goes to the initial searching state
and moves along its own axis under radial admittance until it rests on the hole edge in a
three-point contact. `GeneraliseInsertion` (skills/leaves/generalise.py) takes it from there."""

from __future__ import annotations

import math

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import DAMPING, INERTIA, Field
from pegbt.core.pose import Pose
from pegbt.skills.assembly_angle import AssemblyAngle, of_pose
from pegbt.skills.base import Skill
from pegbt.skills.controllers.admittance import Admittance
from pegbt.skills.controllers.pose_servo import PoseServo
from pegbt.skills.registry import register
from pegbt.skills.timing import HeldFor


def searching_state(angle: AssemblyAngle, diameter: float) -> np.ndarray:
    """The tip position of 000's initial searching state in the hole frame (eq. 1-2): the peg's
    lowest rim point over the hole edge on the side the axis leans to,

        k = D/2 - D cos(c)/2,  z = D/2 sin(c)                              (000 eq. 1)
        x = k sin d,  y = k cos d,  tan d = cos a / cos b                  (000 eq. 2)
    """
    k = diameter / 2 * (1.0 - math.cos(angle.c))
    z = diameter / 2 * math.sin(angle.c)
    d = math.atan2(math.cos(angle.a), math.cos(angle.b))
    return np.array([k * math.sin(d), k * math.cos(d), z])


def lowest_rim_point(tcp: Pose, diameter: float, down: np.ndarray) -> np.ndarray:
    """The point of the tip face's rim furthest along `down`, in world."""
    u = tcp.z_axis
    towards = down - (down @ u) * u  # in the face plane
    size = float(np.linalg.norm(towards))
    return tcp.position if size < 1e-12 else tcp.position + diameter / 2 * towards / size


@register
class ThreePointContact(Skill):
    """From the perceived hole, place the tilted peg at 000's initial searching state (eq. 1-2)
    and move it along its axis under radial admittance until it rests in three-point contact."""

    paper = "000 sec. 2.1, eq. 1-2"
    params = {
        "diameter": Field(float, "length", default=0.025, range=(1e-3, 0.5), doc="D of eq. 1: the peg's, ~ the hole's"),
        "clearance": Field(
            float, "length", default=0.003, range=(0.0, 0.05), doc="start this far back along the peg axis"
        ),
        "push_force": Field(float, "force", default=6.0, range=(0.1, 100.0), doc="axial force the search presses with"),
        "contact_force": Field(
            float, "force", default=4.0, range=(0.05, 100.0), doc="axial force that means the peg rests on the edge"
        ),
        "inertia": Field(
            list,
            INERTIA,
            default=[0.5, 0.5, 0.5, 0.0, 0.0, 0.0],
            length=6,
            doc="M_d of the admittance in tcp (004 eq. 9's law)",
        ),
        "damping": Field(
            list,
            DAMPING,
            default=[300.0, 300.0, 1200.0, 1e9, 1e9, 1e9],
            length=6,
            doc="B_d in tcp: low radially (the vision error), axially the push's speed, rigid in rotation",
        ),
        "drop": Field(
            float,
            "length",
            default=0.001,
            range=(0.0, 0.05),
            doc="the tip's lowest rim point this far below the plate: in the mouth, not on the plate beside it",
        ),
        "settle": Field(
            float, "time", default=0.15, range=(0.0, 10.0), doc="how long the contact force must hold in the mouth"
        ),
        "max_travel": Field(
            float, "length", default=0.03, range=(1e-3, 0.5), doc="fail without contact after this along the axis"
        ),
        "tolerance": Field(float, "length", default=0.0005, range=(1e-6, 0.05), doc="placing: position error to reach"),
        "angle_tolerance": Field(float, "angle", default=0.01, range=(1e-5, 0.5), doc="placing: orientation error"),
        "max_speed": Field(float, "velocity", default=0.05, range=(1e-4, 1.0), doc="placing: speed limit"),
    }
    writes = ("contact_tilt",)
    needs = frozenset({"arm", "wrist", "perception"})

    def initialise(self) -> None:
        a = self.args
        self.hole = hole = self.perception.perceived_hole_pose()
        tcp = self.arm.tcp_pose()
        angle = of_pose(tcp, hole)
        # the tilt the task set is kept: the searching state is where this peg, so tilted, meets the edge
        local = searching_state(angle, a["diameter"]) + a["clearance"] * angle.axis
        self.target = Pose(hole.transform_point(local), tcp.quaternion)
        self.servo = PoseServo(8.0, 8.0, a["max_speed"], 1.0)
        self.admittance = Admittance(np.array(a["inertia"]), np.array(a["damping"]), self.arm.control_period)
        self.stage, self.start_travel = "place", 0.0
        self.pressed = HeldFor()
        self.write("contact_tilt", angle.c)

    def update(self) -> Status:
        a, tcp = self.args, self.arm.tcp_pose()
        if self.stage == "place":
            position_error, angle_error = self.servo.errors(tcp, self.target)
            if position_error > a["tolerance"] or angle_error > a["angle_tolerance"]:
                self.arm.command_twist(self.servo.twist(tcp, self.target))
                return Status.RUNNING
            self.stage, self.origin = "search", tcp.position.copy()
        wrench = self.wrist.wrench()
        travel = float((self.origin - tcp.position) @ tcp.z_axis)
        # resting on the edge, not on the plate beside the hole (a vision error outwards), which
        # the radial admittance slides it off (the perceived depth is the true one: the error lies
        # in the table plane)
        low = lowest_rim_point(tcp, a["diameter"], -self.hole.z_axis) - self.hole.position
        resting = wrench[2] >= a["contact_force"] and float(-low @ self.hole.z_axis) >= a["drop"]
        if self.pressed.update(resting, self.now) >= a["settle"] and resting:
            self.arm.hold()
            return Status.SUCCESS
        if travel > a["max_travel"]:
            return self.fail(f"no contact within {a['max_travel'] * 1e3:g} mm along the peg axis")
        # F_d: press along -z of tcp; zero radially, so the edge's push moves the peg (000 sec. 2.1)
        desired = np.array([0.0, 0.0, a["push_force"], 0.0, 0.0, 0.0])
        self.arm.command_twist(self.admittance.step(wrench, desired), "tcp")
        return Status.RUNNING
