"""000's assembly-angle (sec. 2.3): the orientation of a round peg as the direction-cosine angles
{a, b, c} of its axis in the hole frame, with the conversions the demonstrations and the
controller need. Pure numpy; nothing here reads the simulator.

    R = R_X(alpha) R_Y(beta) R_Z(gamma)                                  (000 eq. 3-4)
    OP = [s beta, -s alpha c beta, c alpha c beta]                        (000 eq. 7)
    a = arccos(s beta), b = arccos(-s alpha c beta), c = arccos(c alpha c beta)   (000 eq. 8)
    alpha = atan2(-cos b, cos c), beta = atan2(cos a, ...), gamma = 0     (000 eq. 9)

The peg axis is the tcp's +z (docs/design.md, "Frames, units, signs": +z along the peg away from
the tip); c is its angle to the hole axis, a and b to the hole's x and y axes. The constraints
(000 sec. 3.2.1) are

    Constraint 1: c + b >= pi/2 and c - b >= -pi/2, i.e. pi/2 - c <= b <= pi/2 + c
    Constraint 2: cos a = +-sqrt(1 - cos^2 b - cos^2 c)

so (b, c) and the sign of cos a (the side of the hole's yz plane the axis leans to) fix the axis.
Unlike Euler angles, {a, b, c} are the axis' direction cosines and so have no gimbal lock: where
X-Y-Z Euler angles lose alpha + gamma (beta = +-90 deg), the axis and its angles are smooth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import Pose, quat_between, quat_mul, quat_to_matrix

HALF_PI = math.pi / 2


@dataclass(frozen=True)
class AssemblyAngle:
    """{a, b, c} in rad, each in [0, pi]."""

    a: float
    b: float
    c: float

    @classmethod
    def of_axis(cls, axis: np.ndarray) -> AssemblyAngle:
        """The angles of a direction (000 eq. 8: the arccos of its direction cosines)."""
        u = np.asarray(axis, float) / np.linalg.norm(axis)
        a, b, c = np.arccos(np.clip(u, -1.0, 1.0))
        return cls(float(a), float(b), float(c))

    @classmethod
    def of_bc(cls, b: float, c: float, side: float) -> AssemblyAngle:
        """The angle a that constraint 2 leaves for (b, c), on the side `side` (the sign of cos a:
        000 takes the solution the current pose lies on). (b, c) outside constraint 1 has no
        real a; it is clipped onto the boundary, where cos a = 0."""
        rest = 1.0 - math.cos(b) ** 2 - math.cos(c) ** 2
        cos_a = math.copysign(math.sqrt(max(rest, 0.0)), side)
        return cls(math.acos(cos_a), b, c)

    @property
    def axis(self) -> np.ndarray:
        """The unit axis [cos a, cos b, cos c] (renormalised: rounding leaves it a hair off)."""
        u = np.cos([self.a, self.b, self.c])
        return u / np.linalg.norm(u)

    def feasible(self, tolerance: float = 1e-9) -> bool:
        """Constraint 1 and 2 both hold."""
        c1 = self.c + self.b >= HALF_PI - tolerance and self.c - self.b >= -HALF_PI - tolerance
        c2 = abs(float(np.sum(np.cos([self.a, self.b, self.c]) ** 2)) - 1.0) <= 1e-6
        return c1 and c2

    def euler(self) -> tuple[float, float, float]:
        """(alpha, beta, gamma) of X-Y-Z Euler angles with gamma = 0 (000 eq. 9), the form a
        controller takes. 000 writes beta = atan2(-sin alpha cos a, cos b), which is beta only
        where sin alpha < 0; the denominator c beta = cos alpha cos c - sin alpha cos b (eq. 7
        again) holds on every side."""
        ca, cb, cc = np.cos([self.a, self.b, self.c])
        alpha = math.atan2(-cb, cc)
        beta = math.atan2(ca, math.cos(alpha) * cc - math.sin(alpha) * cb)
        return alpha, beta, 0.0


def euler_matrix(alpha: float, beta: float, gamma: float) -> np.ndarray:
    """R_X(alpha) R_Y(beta) R_Z(gamma) (000 eq. 3)."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    cg, sg = math.cos(gamma), math.sin(gamma)
    rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rz = np.array([[cg, -sg, 0], [sg, cg, 0], [0, 0, 1]])
    return rx @ ry @ rz


def euler_of_matrix(rotation: np.ndarray) -> tuple[float, float, float]:
    """X-Y-Z Euler angles of a rotation (eq. 4 inverted); at beta = +-90 deg only alpha + gamma
    (or alpha - gamma) is defined, and this returns gamma = 0 there: the singularity."""
    r = np.asarray(rotation, float)
    beta = math.asin(max(-1.0, min(1.0, r[0, 2])))
    if abs(r[0, 2]) > 1.0 - 1e-12:
        return math.atan2(r[2, 1], r[1, 1]), beta, 0.0
    return math.atan2(-r[1, 2], r[2, 2]), beta, math.atan2(-r[0, 1], r[0, 0])


def of_matrix(rotation: np.ndarray) -> AssemblyAngle:
    """The assembly-angle of a peg orientation given as a rotation in the hole frame (eq. 5-8)."""
    return AssemblyAngle.of_axis(np.asarray(rotation, float)[:, 2])


def of_quaternion(quaternion: np.ndarray) -> AssemblyAngle:
    """The assembly-angle of a peg orientation given as a unit quaternion in the hole frame."""
    return of_matrix(quat_to_matrix(np.asarray(quaternion, float)))


def of_pose(tcp: Pose, hole: Pose) -> AssemblyAngle:
    """The assembly-angle of the peg at `tcp` in the (perceived) `hole` frame."""
    return AssemblyAngle.of_axis(hole.rotation.T @ tcp.z_axis)


def to_matrix(angle: AssemblyAngle) -> np.ndarray:
    """The rotation in the hole frame with gamma = 0 (000 eq. 9 into eq. 3)."""
    return euler_matrix(*angle.euler())


def orientation_along(angle: AssemblyAngle, hole: Pose, current: np.ndarray) -> np.ndarray:
    """A world tcp quaternion whose axis has `angle` in the `hole` frame, reached from `current`
    by the smallest tilt. 000 sets gamma = 0 (a round peg does not care); keeping the present
    turn about the axis instead spares the wrist a spin it would otherwise command each time the
    axis passes near the hole's x axis (gamma = 0 differs from the start's turn)."""
    axis = hole.rotation @ angle.axis
    current_axis = quat_to_matrix(current)[:, 2]
    return quat_mul(quat_between(current_axis, axis), current)
