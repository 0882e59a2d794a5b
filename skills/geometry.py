"""What a leaf can tell from the tcp pose and the perceived hole pose alone: depth, tilt, the
key's turn. A real cell has exactly these, so nothing here reads the simulator's truth; a
perception error shows in them as it would on a real cell."""

from __future__ import annotations

import math

import numpy as np

from pegbt.core.pose import Pose, quat_between, quat_mul


def insertion_depth(tcp: Pose, hole: Pose) -> float:
    """Depth (m) of the peg tip below the hole entry along the hole axis; negative above."""
    return float(-hole.z_axis @ (tcp.position - hole.position))


def tilt(tcp: Pose, hole: Pose) -> float:
    """Angle (rad) between the peg axis and the hole axis."""
    return float(np.arccos(np.clip(tcp.z_axis @ hole.z_axis, -1.0, 1.0)))


def inserted(tcp: Pose, hole: Pose, depth: float, max_tilt: float) -> bool:
    """The tip at least `depth` into the hole with the peg axis within `max_tilt` of its axis."""
    return insertion_depth(tcp, hole) >= depth and tilt(tcp, hole) <= max_tilt


def tilted_onto(tcp: Pose, axis: np.ndarray) -> np.ndarray:
    """The tcp orientation with its z axis tilted onto `axis`, keeping its turn about itself."""
    return quat_mul(quat_between(tcp.z_axis, axis), tcp.quaternion)


def upright(tcp: Pose, hole: Pose) -> np.ndarray:
    """The tcp orientation tilted onto the hole axis, keeping its turn about its own axis."""
    return tilted_onto(tcp, hole.z_axis)


def axial_error(tcp: Pose, hole: Pose) -> float:
    """Angle (rad, in (-pi, pi]) from the hole's key slot (+x of the hole frame) to the peg's key
    tab (+x of tcp), about the hole axis: the turn of the peg that Reorient takes back."""
    key = hole.rotation.T @ tcp.rotation[:, 0]
    return math.atan2(key[1], key[0])


def estimated_axial_error(tcp: Pose, hole: Pose, slot_offset: float) -> float:
    """The axial error from the perceived hole pose, corrected by a measured slot offset."""
    return math.remainder(axial_error(tcp, hole) - slot_offset, math.tau)
