"""Conditions on what a real cell can read (wrist, tcp, perceived hole), for success checks,
stage switches and guards. None reads the simulator's truth: the episode's success is the task's
word (docs/design.md, "The task and judge"), and a tree's own `Inserted` is what a cell could
check for itself."""

from __future__ import annotations

import math

import numpy as np

from pegbt.core.fields import WRENCH, Field
from pegbt.core.vectors import norm
from pegbt.skills.base import Condition
from pegbt.skills.geometry import inserted, insertion_depth, tilt
from pegbt.skills.registry import register
from pegbt.skills.timing import HeldFor

DEPTH = Field(float, "length", range=(-0.05, 0.5), doc="tip depth below the perceived hole entry")
MAX_TILT = Field(
    float, "angle", default=math.radians(3.0), range=(0.0, 0.5), doc="peg axis within this of the perceived hole's"
)


@register
class Inserted(Condition):
    """The tip `depth` below the perceived hole entry with the peg axis within `max_tilt` of
    the perceived hole axis."""

    params = {"depth": DEPTH, "max_tilt": MAX_TILT}
    needs = frozenset({"arm", "perception"})

    def check(self) -> bool | str:
        tcp, hole = self.arm.tcp_pose(), self.perception.perceived_hole_pose()
        if inserted(tcp, hole, self.args["depth"], self.args["max_tilt"]):
            return True
        depth, angle = insertion_depth(tcp, hole), math.degrees(tilt(tcp, hole))
        return f"not inserted (tip {depth * 1e3:.2f} mm deep, {angle:.1f} deg off the axis)"


@register
class DepthAtLeast(Condition):
    """The peg tip is at least `depth` below the perceived hole entry: a stage switch."""

    params = {"depth": Field(float, "length", default=0.0003, range=(-0.05, 0.5), doc=DEPTH.doc)}
    needs = frozenset({"arm", "perception"})

    def check(self) -> bool | str:
        depth = insertion_depth(self.arm.tcp_pose(), self.perception.perceived_hole_pose())
        return depth >= self.args["depth"] or f"tip {depth * 1e3:.2f} mm deep, not {self.args['depth'] * 1e3:g} mm"


@register
class ForceBelow(Condition):
    """The wrist force stays below `max_force`: a root guard that stops the episode on a hard contact."""

    params = {"max_force": Field(float, "force", default=50.0, range=(0.0, 1e4), doc="largest force allowed")}
    needs = frozenset({"wrist"})

    def check(self) -> bool | str:
        force = norm(self.wrist.wrench()[:3])
        limit = self.args["max_force"]
        return force < limit or f"wrist force {force:.1f} N above the {limit:g} N limit"


@register
class NoPersistentWrenchError(Condition):
    """The wrench stays near its expected value (003 eq. 12-13, 16: the force/torque error of
    the nominal insertion): false once ||F - F_d|| > `force_tolerance` or ||M - M_d|| >
    `torque_tolerance` has held for `persistence` without a break. Used as a guard, it stops a
    nominal insertion that has hit the plate instead of the hole, so a fallback can take over."""

    paper = "003 sec. 3-4"
    params = {
        "expected": Field(
            list, WRENCH, default=[0.0] * 6, length=6, doc="F_d, M_d in the tcp frame (forces N, torques N m)"
        ),
        "force_tolerance": Field(float, "force", default=5.0, range=(0.0, 1e3), doc="largest force error"),
        "torque_tolerance": Field(float, "torque", default=0.3, range=(0.0, 1e2), doc="largest torque error"),
        "persistence": Field(float, "time", default=0.3, range=(0.0, 60.0), doc="how long an error must last"),
    }
    needs = frozenset({"wrist"})

    def reset(self) -> None:
        self.erring = HeldFor()  # kept across ticks: a condition is initialised on every tick

    def check(self) -> bool | str:
        a = self.args
        error = self.wrist.wrench() - np.asarray(a["expected"], float)
        force_error, torque_error = norm(error[:3]), norm(error[3:])
        erring = force_error > a["force_tolerance"] or torque_error > a["torque_tolerance"]
        lasted = self.erring.update(erring, self.now)
        if not erring or lasted < a["persistence"]:
            return True
        return f"persistent F/T error for {lasted:.2f} s: force {force_error:.1f} N, torque {torque_error:.2f} N m"
