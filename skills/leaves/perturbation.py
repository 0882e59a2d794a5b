"""The perturbation family: the four assembly stages of paper 001 (section IV.C, Fig. 6) as
leaves, each a perturbation pattern (eq. 23-26) fed forward under hybrid force-position control
(eq. 27-28), and the conditions that switch between them by themselves (the paper's operator
switched by hand):

- Approaching (push) ends on contact: the push is felt and the peg has stopped;
- Searching (push + spiral) ends when the tip drops into the bore: caught at the entrance;
- Aligning (push + wiggle + rub) ends when the key tab is in its slot: past the entrance;
- Insert (push, 001's "inserting") ends when the tip is `depth` down the perceived hole axis
  with the peg upright; it is also the plain compliant push of any other tree.

`DepthAtLeast` (pegbt.skills.leaves.conditions) is the switch a tree puts before Searching (the
tip is already in the bore: no search); `PastEntrance` the one before Aligning. The axial (key)
error is estimated from perception (corrected by a `slot_offset` that `TurnToKey` measures with
the torque about the peg axis) and taken back by `Reorient` (pegbt.skills.leaves.servo).
Depths and tilts are measured against the perceived hole (pegbt.skills.geometry).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import DAMPING, STIFFNESS, Field
from pegbt.core.pose import Pose, quat_from_axis_angle, quat_mul
from pegbt.skills.base import Condition, Skill
from pegbt.skills.controllers.force_position import HybridForcePosition
from pegbt.skills.controllers.perturbation_patterns import Perturbation, push, rub, spiral, wiggle
from pegbt.skills.entries import SLOT_OFFSET
from pegbt.skills.geometry import axial_error, estimated_axial_error, inserted, insertion_depth, upright
from pegbt.skills.leaves.conditions import MAX_TILT
from pegbt.skills.registry import register

REST = {"rest_speed": Field(float, "velocity", default=0.003, range=(1e-5, 1.0), doc="axial speed that means stopped")}
PAST_ENTRANCE = {
    "past_depth": Field(float, "length", default=0.0015, range=(0.0, 0.05), doc="tip depth past the entrance"),
    "max_tilt": Field(float, "angle", default=0.035, range=(0.0, 0.5), doc="peg axis within this of the hole's"),
}


class PerturbationStage(Skill):
    """A stage of 001: a perturbation pattern in the perceived hole frame, fed forward under
    hybrid force-position control that holds the lateral position and the orientation with low
    gains. Subclasses give the pattern (eq. 23-26), the position held and the exit."""

    common: ClassVar[dict[str, Field]] = {
        "push_force": Field(float, "force", default=10.0, range=(0.0, 100.0), doc="001 eq. 19 f_push: into the hole"),
        "stiffness": Field(
            list,
            STIFFNESS,
            default=[500.0, 500.0, 0.0, 2.0, 2.0, 2.0],
            length=6,
            doc="001 eq. 27 K_p in the hole frame (low); Sigma frees z",
        ),
        "damping": Field(
            list,
            DAMPING,
            default=[200.0, 200.0, 200.0, 0.05, 0.05, 0.05],
            length=6,
            doc="001 eq. 27 D in the hole frame",
        ),
    }
    needs = frozenset({"arm", "wrist", "perception"})
    paper = "001 sec. IV.C-D, eq. 16-28"
    hold_perceived_centre: ClassVar[bool] = True  # else: hold where the stage began

    def pattern(self) -> Perturbation:
        raise NotImplementedError

    def done(self) -> bool:
        raise NotImplementedError

    def depth(self) -> float:
        return insertion_depth(self.arm.tcp_pose(), self.hole)

    def past_entrance(self) -> bool:
        """The tip `past_depth` into the bore with the peg upright: the key tab is below the
        entry, in its slot. Upright matters: a peg tilted about its tab's edge dips its tip as deep."""
        return inserted(self.arm.tcp_pose(), self.hole, self.args["past_depth"], self.args["max_tilt"])

    def at_rest(self) -> bool:
        """No longer moving along the hole axis: the push is held by a contact."""
        return abs(float(self.hole.z_axis @ self.arm.tcp_twist()[:3])) <= self.args["rest_speed"]

    def initialise(self) -> None:
        a = self.args
        self.control = HybridForcePosition(np.array(a["stiffness"]), np.array(a["damping"]))
        self.hole = self.perception.perceived_hole_pose()
        tcp = self.arm.tcp_pose()
        centre = self.hole.position if self.hold_perceived_centre else tcp.position
        self.target = Pose(centre, upright(tcp, self.hole))
        self.perturbation = self.pattern()
        self.started = self.now

    def update(self) -> Status:
        # A held or compliantly mounted part moves under the push, perception following it: the
        # depth and the frame are the hole's now. Against the hole where the stage began, a
        # part yielding a centimetre to the push (001 eq. 15's holder at 1000 N/m) reads as the
        # tip going in and passes a key tab still resting on the face. The held target stays
        # where the stage set it: making it follow the part was measured and not kept (docs/papers/
        # embodiments.md).
        self.hole = self.perception.perceived_hole_pose()
        if self.done():
            return Status.SUCCESS
        w = self.perturbation.wrench(self.now - self.started)
        c = self.control.command(self.hole, self.target, w)
        self.arm.command_wrench(c.wrench, c.target, c.stiffness, c.damping, c.frame)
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
        return push(self.args["push_force"])

    def done(self) -> bool:
        return self.wrist.wrench()[2] >= self.args["contact_force"] and self.at_rest()


@register
class Searching(PerturbationStage):
    """001 eq. 24: push + spiral on the surface until the tip drops `caught_depth` into the bore."""

    params = {
        **PerturbationStage.common,
        "spiral_force_variation": Field(float, "force", default=1.5, range=(0.0, 100.0), doc="001 eq. 22 alpha"),
        "spiral_force": Field(float, "force", default=4.0, range=(0.0, 100.0), doc="001 eq. 22 beta: mean force"),
        "spiral_rate": Field(
            float, "angular_velocity", default=6.0, range=(0.0, 1e3), doc="001 eq. 22 v_spiral: turn rate of the force"
        ),
        "spiral_amplitude_rate": Field(
            float,
            "angular_velocity",
            default=1.0,
            range=(0.0, 1e3),
            doc="rate of the sine of alpha (001 takes v_spiral)",
        ),
        "caught_depth": Field(float, "length", default=0.0003, range=(0.0, 0.05), doc="tip depth that means caught"),
        **REST,
        **PAST_ENTRANCE,
    }

    def pattern(self) -> Perturbation:
        a = self.args
        return push(a["push_force"]) + spiral(
            a["spiral_force_variation"], a["spiral_force"], a["spiral_rate"], a["spiral_amplitude_rate"]
        )

    def done(self) -> bool:
        """In the bore and either held there (caught at the entrance, three-point contact) or
        already past it: so the switch to aligning waits until the drop is over."""
        if self.depth() < self.args["caught_depth"]:
            return False
        return self.at_rest() or self.past_entrance()


@register
class Aligning(PerturbationStage):
    """001 eq. 25: push + wiggle + rub at the entrance until the key tab drops into its slot."""

    params = {
        **PerturbationStage.common,
        "wiggle_torque": Field(float, "torque", default=0.15, range=(0.0, 10.0), doc="001 eq. 21 f_wiggle"),
        "wiggle_rate": Field(float, "angular_velocity", default=8.0, range=(0.0, 1e3), doc="001 eq. 21 v_wiggle"),
        "rub_torque": Field(float, "torque", default=0.3, range=(0.0, 10.0), doc="001 eq. 20 f_rub: about the axis"),
        "rub_rate": Field(float, "angular_velocity", default=3.0, range=(0.0, 1e3), doc="001 eq. 20 v_rub"),
        **PAST_ENTRANCE,
    }
    hold_perceived_centre = False  # the bore holds the tip now: do not pull it to the perceived centre

    def pattern(self) -> Perturbation:
        a = self.args
        return (
            push(a["push_force"]) + wiggle(a["wiggle_torque"], a["wiggle_rate"]) + rub(a["rub_torque"], a["rub_rate"])
        )

    def done(self) -> bool:
        return self.past_entrance()


@register
class Insert(PerturbationStage):
    """001 eq. 26: push along the perceived hole axis, compliant sideways and in tilt so that the
    walls align the peg, until the tip is `depth` in with the peg within `max_tilt` of the axis."""

    params = {
        **PerturbationStage.common,
        "depth": Field(float, "length", range=(0.0, 0.5), doc="tip depth below the perceived hole entry to reach"),
        "max_tilt": MAX_TILT,
    }
    hold_perceived_centre = False

    def pattern(self) -> Perturbation:
        return push(self.args["push_force"])

    def done(self) -> bool:
        return inserted(self.arm.tcp_pose(), self.hole, self.args["depth"], self.args["max_tilt"])


@register
class TurnToKey(PerturbationStage):
    """pegbt's own stage, not one of 001's: when rubbing has not seated the key, the axial error
    from the torque about the peg axis.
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
        "turn_rate": Field(float, "angular_velocity", default=0.5, range=(1e-3, 10.0), doc="turn rate of the sweep"),
        "catch_torque": Field(float, "torque", default=0.12, range=(0.0, 10.0), doc="torque that means caught"),
        "hold": Field(float, "time", default=0.3, range=(0.0, 10.0), doc="time a catch has to let the tab in"),
        **PAST_ENTRANCE,
    }
    reads = (SLOT_OFFSET,)
    writes = (SLOT_OFFSET,)
    defaults = {SLOT_OFFSET.name: 0.0}
    hold_perceived_centre = False
    # not a stage of 001: its four stages (eq. 23-26) leave the axial error to the in-hand
    # rotation before them (sec. III); this torque-caught turn is pegbt's own stage
    paper = "pegbt's own stage (001 sec. III names the axial error; eq. 19's push)"

    def pattern(self) -> Perturbation:
        return push(self.args["push_force"])

    def initialise(self) -> None:
        super().initialise()
        self.base = self.target.quaternion
        estimate = estimated_axial_error(self.arm.tcp_pose(), self.hole, self.read(SLOT_OFFSET.name))
        self.direction = -1.0 if estimate > 0 else 1.0
        self.travel = 0.0  # sweep progress, advanced only while not caught
        self.caught: tuple[float, float, float] | None = None  # (turn, time, tab angle in the hole frame)

    def done(self) -> bool:
        return self.past_entrance()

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
        tcp = self.arm.tcp_pose()
        return math.remainder(
            axial_error(tcp, self.hole) - axial_error(Pose(tcp.position, self.base), self.hole), math.tau
        )

    def update(self) -> Status:
        a = self.args
        if self.done():
            if self.caught is not None:
                self.write(SLOT_OFFSET.name, self.caught[2])
            return Status.SUCCESS
        if self.caught is not None and self.now - self.caught[1] > a["hold"]:
            self.caught = None  # a snag, not the slot
        elif self.caught is None and abs(self.wrist.wrench()[5]) >= a["catch_torque"]:
            self.caught = (self.turn(), self.now, axial_error(self.arm.tcp_pose(), self.hole))
        if self.caught is None:
            self.travel += a["turn_rate"] * self.arm.control_period
        angle = self.caught[0] if self.caught is not None else self.sweep_angle()
        if angle is None:
            return self.fail(f"no key slot within {math.degrees(a['sweep']):.0f} deg either way")
        self.target = Pose(self.target.position, quat_mul(quat_from_axis_angle(self.hole.z_axis, angle), self.base))
        return super().update()


@register
class PastEntrance(Condition):
    """The key tab is below the perceived entry: the tip `past_depth` deep with the peg upright."""

    params = PAST_ENTRANCE
    needs = frozenset({"arm", "perception"})
    paper = "001 sec. IV.C (stage switch)"

    def check(self) -> bool | str:
        tcp, hole = self.arm.tcp_pose(), self.perception.perceived_hole_pose()
        if inserted(tcp, hole, self.args["past_depth"], self.args["max_tilt"]):
            return True
        return f"not past the entrance (tip {insertion_depth(tcp, hole) * 1e3:.2f} mm deep)"


@register
class AxialErrorBelow(Condition):
    """The estimated axial (key) error is within `max_axial_error`: what rubbing can absorb."""

    params = {
        "max_axial_error": Field(
            float, "angle", default=0.26, range=(0.0, math.pi), doc="largest axial error to rub out"
        )
    }
    reads = (SLOT_OFFSET,)
    defaults = {SLOT_OFFSET.name: 0.0}
    needs = frozenset({"arm", "perception"})
    paper = "001 sec. III (when to reorient)"

    def check(self) -> bool | str:
        error = estimated_axial_error(
            self.arm.tcp_pose(), self.perception.perceived_hole_pose(), self.read(SLOT_OFFSET.name)
        )
        limit = self.args["max_axial_error"]
        return abs(error) <= limit or f"axial error {math.degrees(error):.1f} deg beyond {math.degrees(limit):g} deg"
