"""The four assembly stages of paper 001 (section IV.C, Fig. 6) as leaves, each a perturbation
pattern (eq. 23-26) fed forward under hybrid force-position control (eq. 27-28), and the
conditions that switch between them by themselves (the paper's operator switched by hand):

- Approaching (push) ends on contact: the push is felt and the peg has stopped;
- Searching (push + spiral) ends when the tip drops into the bore: caught at the entrance;
- Aligning (push + wiggle + rub) ends when the key tab is in its slot: past the entrance;
- Inserting (push) ends when the cell's success predicate holds: depth reached, key seated.

`DepthAtLeast` is the switching condition a tree puts before Searching (the tip is already in
the bore: no search) and before Aligning (already past the entrance: no aligning).
The axial (key) error is estimated from perception (`axial_error`, corrected by a `slot_offset`
that `TurnToKey` measures with the torque about the peg axis) and taken back by `Reorient`.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.core.pose import Pose, quat_from_axis_angle, quat_mul
from pegbt.skills.base import Condition, Skill
from pegbt.skills.controllers.force_position import HybridForcePosition
from pegbt.skills.controllers.perturbation_patterns import Perturbation, push, rub, spiral, wiggle
from pegbt.skills.leaves.servo import ServoToPose, tilted_onto
from pegbt.skills.registry import register
from pegbt.skills.robot import Robot


def upright(tcp: Pose, hole: Pose) -> np.ndarray:
    """The tcp orientation tilted onto the hole axis, keeping its turn about its own axis."""
    return tilted_onto(tcp, hole.z_axis)


def axial_error(tcp: Pose, hole: Pose) -> float:
    """Angle (rad, in (-pi, pi]) from the hole's key slot (+x of the hole frame) to the peg's key
    tab (+x of tcp), about the hole axis: the turn of the peg that Reorient takes back."""
    key = hole.rotation.T @ tcp.rotation[:, 0]
    return math.atan2(key[1], key[0])


def tilt(tcp: Pose, hole: Pose) -> float:
    """Angle (rad) between the peg axis and the perceived hole axis."""
    return float(np.arccos(np.clip(tcp.z_axis @ hole.z_axis, -1.0, 1.0)))


def past_entrance(robot: Robot, depth: float, max_tilt: float) -> bool:
    """The tip is `depth` into the bore with the peg upright: the key tab is below the entry,
    in its slot. Upright matters: a peg tilted about its tab's edge dips its tip as deep."""
    return robot.insertion_depth() >= depth and tilt(robot.tcp_pose(), robot.perceived_hole_pose()) <= max_tilt


REST = {"rest_speed": Field(float, "velocity", default=0.003, range=(1e-5, 1.0), doc="axial speed that means stopped")}
PAST_ENTRANCE = {
    "past_depth": Field(float, "length", default=0.0015, range=(0.0, 0.05), doc="tip depth past the entrance"),
    "max_tilt": Field(float, "angle", default=0.035, range=(0.0, 0.5), doc="peg axis within this of the hole's"),
}


SLOT_OFFSET = "slot_offset"  # blackboard: the key slot's turn from the perceived hole's +x (rad)


def estimated_axial_error(tcp: Pose, hole: Pose, slot_offset: float) -> float:
    """The axial error from the perceived hole pose, corrected by a measured slot offset."""
    return math.remainder(axial_error(tcp, hole) - slot_offset, math.tau)


class PerturbationStage(Skill):
    """A stage of 001: a perturbation pattern in the perceived hole frame, fed forward under
    hybrid force-position control that holds the lateral position and the orientation with low
    gains. Subclasses give the pattern (eq. 23-26), the position held and the exit."""

    common: ClassVar[dict[str, Field]] = {
        "f_push": Field(float, "force", default=10.0, range=(0.0, 100.0), doc="001 eq. 19: push into the hole"),
        "position_gain": Field(
            float, "stiffness", default=500.0, range=(0.0, 1e5), doc="001 eq. 27 K_p on the lateral axes (low)"
        ),
        "rotation_gain": Field(
            float, "rotational_stiffness", default=2.0, range=(0.0, 1e3), doc="001 eq. 27 K_p on the rotations"
        ),
        "damping": Field(float, "damping", default=200.0, range=(0.0, 1e5), doc="translational damping"),
        "rotation_damping": Field(
            float, "rotational_damping", default=0.05, range=(0.0, 100.0), doc="rotational damping"
        ),
    }
    needs_robot = True
    hold_perceived_centre: ClassVar[bool] = True  # else: hold where the stage began

    def pattern(self) -> Perturbation:
        raise NotImplementedError

    def done(self) -> bool:
        raise NotImplementedError

    def at_rest(self) -> bool:
        """No longer moving along the hole axis: the push is held by a contact."""
        return abs(float(self.hole.z_axis @ self.robot.tcp_twist()[:3])) <= self.args["rest_speed"]

    def initialise(self) -> None:
        a = self.args
        self.control = HybridForcePosition(a["position_gain"], a["rotation_gain"], a["damping"], a["rotation_damping"])
        self.hole = self.robot.perceived_hole_pose()
        tcp = self.robot.tcp_pose()
        centre = self.hole.position if self.hold_perceived_centre else tcp.position
        self.target = Pose(centre, upright(tcp, self.hole))
        self.perturbation = self.pattern()
        self.started = self.now

    def update(self) -> Status:
        if self.done():
            return Status.SUCCESS
        w = self.perturbation.wrench(self.now - self.started)
        c = self.control.command(self.hole, self.target, w)
        self.robot.command_wrench(c.wrench, c.target, c.stiffness, c.damping, c.frame)
        return Status.RUNNING


@register
class Approaching(PerturbationStage):
    """001 eq. 23: push towards the perceived hole until contact (push felt, peg stopped)."""

    params = {
        **PerturbationStage.common,
        "contact_force": Field(float, "force", default=3.0, range=(0.05, 100.0), doc="axial force that means contact"),
        **REST,
    }

    def pattern(self) -> Perturbation:
        return push(self.args["f_push"])

    def done(self) -> bool:
        return self.robot.wrench()[2] >= self.args["contact_force"] and self.at_rest()


@register
class Searching(PerturbationStage):
    """001 eq. 24: push + spiral on the surface until the tip drops `caught_depth` into the bore."""

    params = {
        **PerturbationStage.common,
        "alpha": Field(float, "force", default=1.5, range=(0.0, 100.0), doc="001 eq. 22: spiral force variation"),
        "beta": Field(float, "force", default=4.0, range=(0.0, 100.0), doc="001 eq. 22: mean spiral force"),
        "v_spiral": Field(
            float, "angular_velocity", default=6.0, range=(0.0, 1e3), doc="001 eq. 22: turn rate of the force"
        ),
        "v_amplitude": Field(
            float, "angular_velocity", default=1.0, range=(0.0, 1e3), doc="rate of the amplitude's sine (001: v_spiral)"
        ),
        "caught_depth": Field(float, "length", default=0.0003, range=(0.0, 0.05), doc="tip depth that means caught"),
        **REST,
        **PAST_ENTRANCE,
    }

    def pattern(self) -> Perturbation:
        a = self.args
        return push(a["f_push"]) + spiral(a["alpha"], a["beta"], a["v_spiral"], a["v_amplitude"])

    def done(self) -> bool:
        """In the bore and either held there (caught at the entrance, three-point contact) or
        already past it: so the switch to aligning waits until the drop is over."""
        a = self.args
        if self.robot.insertion_depth() < a["caught_depth"]:
            return False
        return self.at_rest() or past_entrance(self.robot, a["past_depth"], a["max_tilt"])


@register
class Aligning(PerturbationStage):
    """001 eq. 25: push + wiggle + rub at the entrance until the key tab drops into its slot."""

    params = {
        **PerturbationStage.common,
        "f_wiggle": Field(float, "torque", default=0.15, range=(0.0, 10.0), doc="001 eq. 21: wiggle torque"),
        "v_wiggle": Field(float, "angular_velocity", default=8.0, range=(0.0, 1e3), doc="001 eq. 21: wiggle rate"),
        "f_rub": Field(float, "torque", default=0.3, range=(0.0, 10.0), doc="001 eq. 20: rub torque about the axis"),
        "v_rub": Field(float, "angular_velocity", default=3.0, range=(0.0, 1e3), doc="001 eq. 20: rub rate"),
        **PAST_ENTRANCE,
    }
    hold_perceived_centre = False  # the bore holds the tip now: do not pull it to the perceived centre

    def pattern(self) -> Perturbation:
        a = self.args
        return push(a["f_push"]) + wiggle(a["f_wiggle"], a["v_wiggle"]) + rub(a["f_rub"], a["v_rub"])

    def done(self) -> bool:
        return past_entrance(self.robot, self.args["past_depth"], self.args["max_tilt"])


@register
class Inserting(PerturbationStage):
    """001 eq. 26: push home until the cell's success predicate holds (depth reached, key seated)."""

    params = dict(PerturbationStage.common)
    hold_perceived_centre = False

    def pattern(self) -> Perturbation:
        return push(self.args["f_push"])

    def done(self) -> bool:
        return self.robot.inserted()


@register
class TurnToKey(PerturbationStage):
    """When rubbing has not seated the key: the axial error from the torque about the peg axis.
    Under the push, the peg is turned about its axis, first the way perception says, out to
    `sweep` and over to the other side; while the key tab slides on the face the torque is the
    friction's, and when the tab drops into its slot the slot's wall stops the turn and the
    torque jumps. The turn there is held while the tab goes past the entrance; a jump that does
    not let the tab in within `hold` is a snag on the face, and the sweep goes on. Where the
    slot caught the tab, against the perceived hole's +x, is written as `slot_offset`: what
    perception's axial estimate was off by, for any later `Reorient` or `AxialErrorBelow`."""

    params = {
        **PerturbationStage.common,
        "sweep": Field(float, "angle", default=0.7, range=(0.0, math.pi), doc="turn out to either side"),
        "rate": Field(float, "angular_velocity", default=0.5, range=(1e-3, 10.0), doc="turn rate of the sweep"),
        "catch_torque": Field(float, "torque", default=0.12, range=(0.0, 10.0), doc="torque that means caught"),
        "hold": Field(float, "time", default=0.3, range=(0.0, 10.0), doc="time a catch has to let the tab in"),
        **PAST_ENTRANCE,
    }
    reads = (SLOT_OFFSET,)
    writes = (SLOT_OFFSET,)
    defaults = {SLOT_OFFSET: 0.0}
    hold_perceived_centre = False

    def pattern(self) -> Perturbation:
        return push(self.args["f_push"])

    def initialise(self) -> None:
        super().initialise()
        self.base = self.target.quaternion
        estimate = estimated_axial_error(self.robot.tcp_pose(), self.hole, self.read(SLOT_OFFSET))
        self.direction = -1.0 if estimate > 0 else 1.0
        self.travel = 0.0  # sweep progress, advanced only while not caught
        self.caught: tuple[float, float, float] | None = None  # (turn, time, tab angle in the hole frame)

    def done(self) -> bool:
        return past_entrance(self.robot, self.args["past_depth"], self.args["max_tilt"])

    def sweep_angle(self) -> float | None:
        """Out to `sweep` one way, then over to the other side; None once the sweep is over."""
        sweep, travel = self.args["sweep"], self.travel
        if travel <= sweep:
            return self.direction * travel
        if travel <= 3 * sweep:
            return self.direction * (2 * sweep - travel)
        return None

    def turn(self) -> float:
        """The peg's turn about the hole axis since the stage began."""
        tcp = self.robot.tcp_pose()
        return math.remainder(
            axial_error(tcp, self.hole) - axial_error(Pose(tcp.position, self.base), self.hole), math.tau
        )

    def update(self) -> Status:
        a = self.args
        if self.done():
            if self.caught is not None:
                self.write(SLOT_OFFSET, self.caught[2])
            return Status.SUCCESS
        if self.caught is not None and self.now - self.caught[1] > a["hold"]:
            self.caught = None  # a snag, not the slot
        elif self.caught is None and abs(self.robot.wrench()[5]) >= a["catch_torque"]:
            self.caught = (self.turn(), self.now, axial_error(self.robot.tcp_pose(), self.hole))
        if self.caught is None:
            self.travel += a["rate"] * self.robot.control_period
        angle = self.caught[0] if self.caught is not None else self.sweep_angle()
        if angle is None:
            return self.fail(f"no key slot within {math.degrees(a['sweep']):.0f} deg either way")
        self.target = Pose(self.target.position, quat_mul(quat_from_axis_angle(self.hole.z_axis, angle), self.base))
        return super().update()


@register
class DepthAtLeast(Condition):
    """The peg tip is at least `depth` below the hole entry: a stage switch (caught, past the entrance)."""

    params = {"depth": Field(float, "length", default=0.0003, range=(-0.05, 0.5), doc="tip depth below the entry")}
    needs_robot = True

    def check(self) -> bool | str:
        depth = self.robot.insertion_depth()
        return depth >= self.args["depth"] or f"tip {depth * 1e3:.2f} mm deep, not {self.args['depth'] * 1e3:g} mm"


@register
class PastEntrance(Condition):
    """The key tab is below the entry: the tip `past_depth` deep with the peg upright."""

    params = PAST_ENTRANCE
    needs_robot = True

    def check(self) -> bool | str:
        if past_entrance(self.robot, self.args["past_depth"], self.args["max_tilt"]):
            return True
        return f"not past the entrance (tip {self.robot.insertion_depth() * 1e3:.2f} mm deep)"


@register
class AxialErrorBelow(Condition):
    """The estimated axial (key) error is within `limit`: what rubbing can absorb."""

    params = {"limit": Field(float, "angle", default=0.26, range=(0.0, math.pi), doc="largest axial error to rub out")}
    reads = (SLOT_OFFSET,)
    defaults = {SLOT_OFFSET: 0.0}
    needs_robot = True

    def check(self) -> bool | str:
        robot = self.robot
        error = estimated_axial_error(robot.tcp_pose(), robot.perceived_hole_pose(), self.read(SLOT_OFFSET))
        limit = self.args["limit"]
        return abs(error) <= limit or f"axial error {math.degrees(error):.1f} deg beyond {math.degrees(limit):g} deg"


@register
class Reorient(ServoToPose):
    """Lift clear of the hole and turn the peg about its own axis by the estimated axial error,
    with the wrist, within the wrist range the robot has (001 section III does it in the hand)."""

    params = {
        **ServoToPose.params,
        "height": Field(float, "length", default=0.004, range=(0.0, 0.1), doc="tip height above the entry to turn at"),
        "gain": Field(float, "frequency", default=10.0, range=(0.1, 100.0), doc="pose servo gain"),
        "max_rot_speed": Field(float, "angular_velocity", default=6.0, range=(1e-3, 20.0), doc="turn rate limit"),
        "angle_tolerance": Field(float, "angle", default=0.005, range=(1e-5, 0.5), doc="axial error left when done"),
    }
    reads = (SLOT_OFFSET,)
    defaults = {SLOT_OFFSET: 0.0}

    def goal(self) -> Pose:
        hole = self.robot.perceived_hole_pose()
        tcp = self.robot.tcp_pose()
        self.error = estimated_axial_error(tcp, hole, self.read(SLOT_OFFSET))
        turn = quat_from_axis_angle(hole.z_axis, -self.error)
        return Pose(hole.transform_point(np.array([0.0, 0.0, self.args["height"]])), quat_mul(turn, upright(tcp, hole)))

    def update(self) -> Status:
        # the turn is counted from here; a wrist already turned has less left, which the
        # robot's clipping then shows as a turn that never reaches the tolerance (a timeout)
        reach = self.robot.wrist_range
        if abs(self.error) > reach:
            return self.fail(
                f"axial error {math.degrees(self.error):.0f} deg beyond the wrist range {math.degrees(reach):.0f} deg"
            )
        return super().update()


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
