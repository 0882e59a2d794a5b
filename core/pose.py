"""Rigid poses and quaternion algebra (w-x-y-z, Hamilton convention), numpy only."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def quat_conj(q: np.ndarray) -> np.ndarray:
    return np.array([q[0], -q[1], -q[2], -q[3]])


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = np.asarray(axis, dtype=float)
    norm = np.linalg.norm(axis)
    if norm == 0.0 or angle == 0.0:
        return np.array([1.0, 0.0, 0.0, 0.0])
    half = 0.5 * angle
    return np.concatenate([[np.cos(half)], np.sin(half) * axis / norm])


def quat_to_rotvec(q: np.ndarray) -> np.ndarray:
    """Rotation vector (axis * angle, rad) of a unit quaternion, shortest way round."""
    q = q / np.linalg.norm(q)
    if q[0] < 0:
        q = -q
    s = np.linalg.norm(q[1:])
    if s < 1e-12:
        return 2.0 * q[1:]
    return 2.0 * np.arctan2(s, q[0]) * q[1:] / s


def orientation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Rotation vector (rad, in world) of target * current^-1: the turn that takes the current
    orientation onto the target, the orientation part of a pose error."""
    return quat_to_rotvec(quat_mul(target, quat_conj(current)))


def rotvec_to_quat(v: np.ndarray) -> np.ndarray:
    angle = float(np.linalg.norm(v))
    return quat_from_axis_angle(v, angle) if angle > 0 else np.array([1.0, 0.0, 0.0, 0.0])


def quat_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The shortest rotation taking direction `a` onto direction `b`."""
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    axis = np.cross(a, b)
    sin, cos = np.linalg.norm(axis), float(a @ b)
    if sin < 1e-12:
        if cos > 0:
            return np.array([1.0, 0.0, 0.0, 0.0])
        other = np.eye(3)[np.argmin(np.abs(a))]  # half a turn about any axis normal to a
        return quat_from_axis_angle(np.cross(a, other), np.pi)
    return quat_from_axis_angle(axis, float(np.arctan2(sin, cos)))


def quat_from_tilt(tilt: float, azimuth: float) -> np.ndarray:
    """Rotation that tilts +z by `tilt` rad towards the direction `azimuth` rad in the x-y plane."""
    axis = np.array([-np.sin(azimuth), np.cos(azimuth), 0.0])
    return quat_from_axis_angle(axis, tilt)


@dataclass(frozen=True)
class Pose:
    """A frame's pose: position (m) and unit quaternion (w, x, y, z) in its parent frame."""

    position: np.ndarray
    quaternion: np.ndarray

    @staticmethod
    def identity() -> Pose:
        return Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))

    @property
    def rotation(self) -> np.ndarray:
        return quat_to_matrix(self.quaternion)

    @property
    def z_axis(self) -> np.ndarray:
        return self.rotation[:, 2]

    def compose(self, other: Pose) -> Pose:
        """self * other: `other` expressed in self's parent frame."""
        return Pose(
            self.position + self.rotation @ other.position,
            quat_mul(self.quaternion, other.quaternion),
        )

    def inverse(self) -> Pose:
        rot_t = self.rotation.T
        return Pose(-rot_t @ self.position, quat_conj(self.quaternion))

    def transform_point(self, point: np.ndarray) -> np.ndarray:
        return self.position + self.rotation @ point

    def relative_to(self, frame: Pose) -> Pose:
        """This pose expressed in `frame` (both given in the same parent)."""
        return frame.inverse().compose(self)
