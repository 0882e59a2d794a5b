"""002 sec. 3.1 and 3.3: the pose adjustment delta = [dx, dy, dRx, dRy] (eq. 1, Fig. 3), the
start poses it is defined on, applying a delta to the peg, and the corrected data set of a
successful sequence of adjustments (eq. 8).

A start pose is given by OA, OB and alpha: the tip centre A lies OA from the hole centre O in
the entry plane, towards alpha, and the peg axis runs from B, OB below O on the hole axis,
through A (Fig. 3). Eq. 1 is then the exact move to the successful pose (tip over O, axis along
the hole's): a translation -OA (cos alpha, sin alpha) and the turns about the hole's x and y that
bring the axis upright, each in the hole frame (002's O-X1Y1Z1)."""

from __future__ import annotations

import math

import numpy as np

from pegbt.core.pose import Pose, quat_between, quat_from_axis_angle, quat_mul


def delta(oa: float, alpha: float, ob: float) -> np.ndarray:
    """002 eq. 1: [dx, dy, dRx, dRy] from the start pose (OA, OB, alpha) to the successful one."""
    dx, dy = -oa * math.cos(alpha), -oa * math.sin(alpha)
    return np.array([dx, dy, -math.atan(dy / ob), -math.atan(-dx / ob)])


def start_pose(hole: Pose, oa: float, alpha: float, ob: float, height: float) -> Pose:
    """The pose eq. 1 starts from, the tip raised `height` along the hole axis: tip A, OA
    from O towards alpha, the peg axis along B -> A (B lies OB below O on the hole axis)."""
    a = np.array([oa * math.cos(alpha), oa * math.sin(alpha), 0.0])
    axis = hole.rotation @ (a - np.array([0.0, 0.0, -ob]))
    tip = hole.transform_point(a + np.array([0.0, 0.0, height]))
    return Pose(tip, quat_mul(quat_between(hole.z_axis, axis), hole.quaternion))


def apply(tcp: Pose, hole: Pose, step: np.ndarray) -> Pose:
    """The peg moved by `step` = [dx, dy, dRx, dRy]: the tip shifted by (dx, dy) in the hole
    frame, then the peg turned about the tip by dRx about the hole's x and then dRy about its
    y (the order eq. 1's angles are worked out in: the x turn leaves the x component)."""
    x, y = hole.rotation[:, 0], hole.rotation[:, 1]
    turn = quat_mul(quat_from_axis_angle(y, float(step[3])), quat_from_axis_angle(x, float(step[2])))
    position = tcp.position + step[0] * x + step[1] * y
    return Pose(position, quat_mul(turn, tcp.quaternion))


def corrected_samples(wrenches: list[np.ndarray], actions: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """002 eq. 8: after the k-th adjustment succeeded, each earlier contact i < k, with the sum
    of the actions a_i..a_(k-1) that took the peg from there to the successful pose as its
    target: (X_a, Y_a). `wrenches` and `actions` are the k-1 contacts and the moves after them."""
    if len(wrenches) != len(actions):
        raise ValueError(f"{len(wrenches)} contacts but {len(actions)} actions")
    if not wrenches:
        return np.zeros((0, 6)), np.zeros((0, 4))
    targets = np.cumsum(np.array(actions)[::-1], axis=0)[::-1]  # row i: sum over j >= i
    return np.array(wrenches), targets
