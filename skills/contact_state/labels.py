"""The 12 contact-state classes of 004 Fig. 3 and their torque set-points (004 Table 4).

Class k is the direction in which the peg must turn to line up with the hole. The admittance
law (004 eq. 9) turns a torque set-point t_d into an angular velocity -t_d / B_d in free motion,
so class k is the sector around the direction opposite to (t_dx, t_dy)_k of Table 4."""

from __future__ import annotations

import numpy as np

# 004 Table 4: (t_dx, t_dy) in N m for classes 0..11
TABLE4_TORQUES = np.array(
    [
        [-0.5, -0.1],
        [-0.5, -0.5],
        [-0.1, -0.5],
        [0.1, -0.5],
        [0.5, -0.5],
        [0.5, -0.1],
        [0.5, 0.1],
        [0.5, 0.5],
        [0.1, 0.5],
        [-0.1, 0.5],
        [-0.5, 0.5],
        [-0.5, 0.1],
    ]
)
N_CLASSES = len(TABLE4_TORQUES)
_TURN_DIRECTIONS = -TABLE4_TORQUES / np.linalg.norm(TABLE4_TORQUES, axis=1, keepdims=True)


def turn_direction(class_index: int) -> np.ndarray:
    """Unit direction (x, y in tcp) of the rotation vector the class's torques produce."""
    return _TURN_DIRECTIONS[class_index].copy()


def correction_rotation(hole_axis_in_tcp: np.ndarray) -> np.ndarray:
    """Rotation vector (x, y in tcp; its z is zero) turning the peg axis (+z of tcp) onto the
    hole axis: axis z x h, angle between them."""
    h = np.asarray(hole_axis_in_tcp, float) / np.linalg.norm(hole_axis_in_tcp)
    axis = np.array([-h[1], h[0]])
    sin = float(np.linalg.norm(axis))
    if sin < 1e-12:
        return np.zeros(2)
    return axis / sin * float(np.arctan2(sin, h[2]))


def label_from_geometry(hole_axis_in_tcp: np.ndarray) -> int:
    """The class whose Table 4 torques turn the peg most nearly onto the hole axis."""
    rotation = correction_rotation(hole_axis_in_tcp)
    return int(np.argmax(_TURN_DIRECTIONS @ rotation))


def torques(class_index: int) -> np.ndarray:
    """(t_dx, t_dy) of 004 Table 4 for a class."""
    return TABLE4_TORQUES[class_index].copy()
