"""Blind hole search under force control: an Archimedean spiral in the surface plane while the
hybrid velocity/force law of 003 (eq. 19-22) keeps a constant contact force, until the peg drops
into the hole."""

from __future__ import annotations

from py_trees.common import Status

from core.fields import Field
from skills.controllers.spiral import ArchimedeanSpiral
from skills.exceptions import PressingSkill
from skills.registry import register


@register
class SpiralSearch(PressingSkill):
    """Spiral on the surface under a constant push until the tip drops `drop` below the contact."""

    params = {
        **PressingSkill.params,
        "pitch": Field(float, "length", default=0.0008, range=(1e-5, 0.05), doc="distance between turns"),
        "speed": Field(float, "velocity", default=0.01, range=(1e-4, 0.2), doc="speed along the spiral"),
        "radius": Field(float, "length", default=0.006, range=(1e-4, 0.1), doc="give up beyond this radius"),
        "drop": Field(float, "length", default=0.001, range=(1e-5, 0.05), doc="fall below the contact height"),
        "tracking_gain": Field(float, "frequency", default=10.0, range=(0.0, 1e3), doc="pull back onto the path"),
    }
    reads = ("contact_height",)

    def initialise(self) -> None:
        super().initialise()
        a = self.args
        self.spiral = ArchimedeanSpiral(a["pitch"], a["speed"], a["radius"])
        self.surface = float(self.read("contact_height"))
        self.centre = self.contact.tip()[:2]

    def update(self) -> Status:
        tip = self.contact.tip()
        if self.surface - tip[2] >= self.args["drop"]:
            self.contact.hold()
            return Status.SUCCESS
        t = self.now - self.started
        if self.spiral.exhausted(t):
            return self.fail(f"no hole within {self.args['radius'] * 1e3:g} mm of the perceived one")
        # v_v of 003 eq. 19 in x, y: the path's own velocity plus a pull back onto it
        dt = self.robot.control_period
        ahead = self.centre + self.spiral.offset(t + dt)
        feed_forward = (ahead - (self.centre + self.spiral.offset(t))) / dt
        self.move(feed_forward + self.args["tracking_gain"] * (ahead - tip[:2]), self.surface - tip[2])
        return Status.RUNNING
