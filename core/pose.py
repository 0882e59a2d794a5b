"""Rigid poses and quaternion algebra (w-x-y-z, Hamilton convention), numpy only.

These run many times per control period on 3- and 4-vectors, so they unpack to Python floats
(`tolist`) instead of indexing numpy arrays element by element: the same IEEE operations in
the same order, bit for bit the results the numpy expressions gave, at a fraction of the cost
(issue 11). Norms are `core.vectors.norm`, numpy's own; sin, cos and arctan2 stay numpy's."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pegbt.core.vectors import cross3, norm

_IDENTITY = (1.0, 0.0, 0.0, 0.0)


def _floats(q: np.ndarray) -> list[float]:
    values: list[float] = q.tolist() if type(q) is np.ndarray else np.asarray(q, float).tolist()
    return values


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = _floats(a)
    bw, bx, by, bz = _floats(b)
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def quat_conj(q: np.ndarray) -> np.ndarray:
    w, x, y, z = _floats(q)
    return np.array([w, -x, -y, -z])


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    q = np.asarray(q, float)
    w, x, y, z = (q / norm(q)).tolist()
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_axis_angle(axis: ArrayLike, angle: float) -> np.ndarray:
    axis = np.asarray(axis, dtype=float)
    length = norm(axis)
    if length == 0.0 or angle == 0.0:
        return np.array(_IDENTITY)
    half = 0.5 * angle
    sin = float(np.sin(half))
    return np.array([float(np.cos(half)), *(sin * a / length for a in axis.tolist())])


def quat_to_rotvec(q: np.ndarray) -> np.ndarray:
    """Rotation vector (axis * angle, rad) of a unit quaternion, shortest way round."""
    q = np.asarray(q, float)
    q = q / norm(q)
    if q[0] < 0:
        q = -q
    s = norm(q[1:])
    w, x, y, z = q.tolist()
    if s < 1e-12:
        return np.array([2.0 * x, 2.0 * y, 2.0 * z])
    turn = 2.0 * float(np.arctan2(s, w))
    return np.array([turn * x / s, turn * y / s, turn * z / s])


def orientation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Rotation vector (rad, in world) of target * current^-1: the turn that takes the current
    orientation onto the target, the orientation part of a pose error."""
    return quat_to_rotvec(quat_mul(target, quat_conj(current)))


def rotvec_to_quat(v: np.ndarray) -> np.ndarray:
    angle = norm(np.asarray(v, float))
    return quat_from_axis_angle(v, angle) if angle > 0 else np.array(_IDENTITY)


def quat_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The shortest rotation taking direction `a` onto direction `b`."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    a, b = a / norm(a), b / norm(b)
    axis = cross3(a, b)
    sin, cos = norm(axis), float(a @ b)
    if sin < 1e-12:
        if cos > 0:
            return np.array(_IDENTITY)
        other = np.eye(3)[np.argmin(np.abs(a))]  # half a turn about any axis normal to a
        return quat_from_axis_angle(cross3(a, other), np.pi)
    return quat_from_axis_angle(axis, float(np.arctan2(sin, cos)))


def quat_from_tilt(tilt: float, azimuth: float) -> np.ndarray:
    """Rotation that tilts +z by `tilt` rad towards the direction `azimuth` rad in the x-y plane."""
    axis = np.array([-np.sin(azimuth), np.cos(azimuth), 0.0])
    return quat_from_axis_angle(axis, tilt)


@dataclass(frozen=True)
class Pose:
    """A frame's pose: position (m) and unit quaternion (w, x, y, z) in its parent frame.

    A value: its rotation matrix and its inverse are computed once, on first use (a perceived
    hole pose is asked for its axes and poses are expressed in it every tick), and the matrix
    is handed out read-only, so neither array may be changed in place once the pose is made.
    The cache is a plain attribute, not `functools.cached_property`, whose lock costs as much
    as the matrix."""

    position: np.ndarray
    quaternion: np.ndarray

    @staticmethod
    def identity() -> Pose:
        return Pose(np.zeros(3), np.array(_IDENTITY))

    @property
    def rotation(self) -> np.ndarray:
        matrix = self.__dict__.get("_rotation")
        if matrix is None:
            matrix = quat_to_matrix(self.quaternion)
            matrix.setflags(write=False)
            object.__setattr__(self, "_rotation", matrix)
        return matrix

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
        inverse = self.__dict__.get("_inverse")
        if inverse is None:
            inverse = Pose(-self.rotation.T @ self.position, quat_conj(self.quaternion))
            object.__setattr__(self, "_inverse", inverse)
        return inverse

    def transform_point(self, point: np.ndarray) -> np.ndarray:
        moved: np.ndarray = self.position + self.rotation @ point
        return moved

    def relative_to(self, frame: Pose) -> Pose:
        """This pose expressed in `frame` (both given in the same parent)."""
        return frame.inverse().compose(self)
