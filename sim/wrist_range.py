"""The wrist's range about the peg axis (`embodiment.wrist_range`): a commanded turn about the
peg axis beyond the range, counted from the episode's start orientation, is clipped, as a real
wrist joint stops at its limit (001 section II: the wrist alone cannot take back 0-180 deg)."""

from __future__ import annotations

import math

import numpy as np

from pegbt.core.pose import Pose, quat_conj, quat_from_axis_angle, quat_mul


def turn_about_axis(start: np.ndarray, quat: np.ndarray) -> float:
    """The twist (rad, in (-pi, pi]) about the start's own z axis that takes `start` to `quat`:
    the twist part of a swing-twist split of start^-1 quat. Counted modulo a full turn, so a
    range of 180 deg or more never clips."""
    aw, ax, ay, az = quat_conj(start).tolist()
    bw, bx, by, bz = quat.tolist() if type(quat) is np.ndarray else np.asarray(quat, float).tolist()
    # the w and z components of quat_mul(start^-1, quat), term for term
    w = aw * bw - ax * bx - ay * by - az * bz
    z = aw * bz + ax * by - ay * bx + az * bw
    angle = 2.0 * math.atan2(z, w)
    return math.remainder(angle, 2.0 * math.pi)


class WristLimit:
    def __init__(self, start: np.ndarray, limit: float) -> None:
        self.start = np.asarray(start, float)
        self.limit = limit

    def clip_target(self, target: Pose) -> Pose:
        """The target with its turn about the peg axis clipped to the range."""
        turn = turn_about_axis(self.start, target.quaternion)
        if abs(turn) <= self.limit:
            return target
        back = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), math.copysign(self.limit, turn) - turn)
        return Pose(target.position, quat_mul(target.quaternion, back))

    def clip_angular(self, current: np.ndarray, vector: np.ndarray, axes: np.ndarray) -> np.ndarray:
        """A command's angular part (components along `axes`) without what would turn the peg
        further past the limit about its axis."""
        turn = turn_about_axis(self.start, current)
        if abs(turn) < self.limit:
            return vector
        peg_axis = Pose(np.zeros(3), current).z_axis
        world = axes @ vector
        outward = math.copysign(1.0, turn) * float(peg_axis @ world)
        if outward <= 0.0:
            return vector
        return axes.T @ (world - outward * math.copysign(1.0, turn) * peg_axis)
