"""ZigZagSearch: press onto the plate with 003's hybrid law and sweep a square around the
perceived hole row by row (a boustrophedon) until the tip drops into the hole. An example of a
skill package: the leaf reuses pegbt's PressingSkill (the law, the surface contact, the
centring while the tip sinks) and adds only its path."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.skills.leaves.pressing import PressingSkill
from pegbt.skills.registry import register


@register
class ZigZagSearch(PressingSkill):
    """Sweep rows `pitch` apart over a square of side `2 half_width` centred on the perceived
    hole, at `speed`, pressing with `push_force`, until the tip is `drop` below
    `contact_height` (the surface ForceApproach found)."""

    params = {
        **PressingSkill.params,
        "half_width": Field(float, "length", default=0.004, range=(1e-4, 0.05), doc="half the side of the square"),
        "pitch": Field(float, "length", default=0.001, range=(1e-4, 0.02), doc="distance between rows"),
        "speed": Field(float, "velocity", default=0.01, range=(1e-4, 0.1), doc="speed along a row"),
        "drop": Field(float, "length", default=0.001, range=(1e-5, 0.05), doc="fall below the surface that ends it"),
    }
    reads = ("contact_height",)
    paper = "an example plug-in, on 003 sec. 4's pressing law"

    def initialise(self) -> None:
        super().initialise()
        a = self.args
        self.surface = float(self.read("contact_height"))
        centre = self.contact.tip()[:2]
        w = a["half_width"]
        rows = np.arange(-w, w + 1e-12, a["pitch"])
        # each row's far end, alternating direction: the corners of the zig-zag
        self.waypoints = [centre + np.array([w if k % 2 == 0 else -w, y]) for k, y in enumerate(rows)]
        self.waypoints.insert(0, centre + np.array([-w, rows[0]]))
        self.next = 0

    def update(self) -> Status:
        tip = self.contact.tip()
        sunk = self.surface - tip[2]
        if sunk >= self.args["drop"]:
            return Status.SUCCESS
        while self.next < len(self.waypoints) and np.linalg.norm(self.waypoints[self.next] - tip[:2]) < 2e-4:
            self.next += 1
        if self.next == len(self.waypoints):
            return self.fail(f"no hole within the {2e3 * self.args['half_width']:g} mm square")
        step = self.waypoints[self.next] - tip[:2]
        self.move(self.args["speed"] * step / max(float(np.linalg.norm(step)), 1e-9), sunk)
        return Status.RUNNING
