"""Perception leaves: the hole located in a camera frame (002 sec. 2), the first step of 002's
framework (Fig. 1) before the force-guided adjustment."""

from __future__ import annotations

import math

from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.core.units import UnitError
from pegbt.skills.base import Skill
from pegbt.skills.capabilities import LocatedHole
from pegbt.skills.entries import HOLE_CONFIDENCE, HOLE_DIAMETER, HOLE_ESTIMATE
from pegbt.skills.registry import register


def _increasing(bounds: list[float]) -> list[float]:
    """`diameter_range`'s parser: [low, high] with low below high, checked when the tree loads."""
    low, high = bounds
    if low >= high:
        raise UnitError(f"diameter_range: low {low * 1e3:g} mm is not below high {high * 1e3:g} mm")
    return bounds


@register
class LocateHole(Skill):
    """Locate the hole in one RGB-D frame: a region detector on depth, the Hough-gradient circle
    fit (002 sec. 2.2) and the hole normal by PCA of local plane normals (sec. 2.3); writes the
    pose and a confidence, and on a cell whose perception is its camera, makes it the estimate
    every later leaf works from."""

    paper = "002 sec. 2, Fig. 2"
    params = {
        "diameter_range": Field(
            list,
            "length",
            default=[0.01, 0.06],
            range=(1e-3, 1.0),
            doc="hole diameters sought [low, high]",
            length=2,
            parse=_increasing,
        ),
        "min_confidence": Field(
            float,
            "dimensionless",
            default=0.4,
            range=(0.0, 1.0),
            doc="fail below this confidence (the circle's edge support times the share of the "
            "surrounding points on one plane)",
        ),
    }
    writes = (HOLE_ESTIMATE, HOLE_CONFIDENCE, HOLE_DIAMETER)
    needs = frozenset({"camera"})
    provides = frozenset({"perception"})  # on a `sensors.perception.kind: camera` cell, the estimate is this leaf's
    finishes_at_once = True

    def update(self) -> Status:
        from pegbt.skills.vision.locate import NotFound, locate_hole  # OpenCV only once a camera looks

        low, high = self.args["diameter_range"]
        frame = self.capability("camera").frame()
        try:
            location = locate_hole(frame, (low, high))
        except NotFound as exc:
            return self.fail(f"no hole found: {exc}")
        if location.confidence < self.args["min_confidence"]:
            return self.fail(
                f"hole found with confidence {location.confidence:.2f}, below {self.args['min_confidence']:g}"
            )
        self.write(HOLE_ESTIMATE.name, location.pose)
        self.write(HOLE_CONFIDENCE.name, location.confidence)
        self.write(HOLE_DIAMETER.name, location.diameter)
        self.provide("perception", LocatedHole(location.pose))
        tilt = math.degrees(math.acos(min(1.0, float(location.pose.z_axis[2]))))
        self.reason = f"hole of {location.diameter * 1e3:.1f} mm, {tilt:.1f} deg from vertical"
        return Status.SUCCESS
