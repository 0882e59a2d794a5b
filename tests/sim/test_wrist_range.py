"""The wrist range about the peg axis (embodiment.wrist_range): commands beyond it are clipped."""

from __future__ import annotations

import math

import numpy as np

from pegbt import sim
from pegbt.core.pose import Pose, quat_from_axis_angle, quat_from_tilt, quat_mul
from pegbt.sim.wrist_range import WristLimit, turn_about_axis

Z = np.array([0.0, 0.0, 1.0])


def test_the_turn_about_the_axis_ignores_the_tilt() -> None:
    start = quat_from_tilt(0.3, 1.0)
    turned = quat_mul(quat_mul(start, quat_from_axis_angle(Z, 0.7)), quat_from_tilt(0.1, 2.0))
    assert math.isclose(turn_about_axis(start, quat_mul(start, quat_from_axis_angle(Z, 0.7))), 0.7)
    assert abs(turn_about_axis(start, turned) - 0.7) < 0.02  # a small swing barely changes the twist


def test_a_target_beyond_the_range_is_clipped_to_it() -> None:
    limit = WristLimit(np.array([1.0, 0, 0, 0]), math.radians(30))
    target = Pose(np.zeros(3), quat_from_axis_angle(Z, math.radians(-80)))
    assert math.isclose(turn_about_axis(limit.start, limit.clip_target(target).quaternion), math.radians(-30))
    inside = Pose(np.zeros(3), quat_from_axis_angle(Z, math.radians(20)))
    assert limit.clip_target(inside) is inside


def test_at_the_limit_only_the_outward_turn_is_removed() -> None:
    limit = WristLimit(np.array([1.0, 0, 0, 0]), math.radians(30))
    at_limit = quat_from_axis_angle(Z, math.radians(30))
    np.testing.assert_allclose(limit.clip_angular(at_limit, np.array([0.1, 0.0, 0.5]), np.eye(3)), [0.1, 0, 0])
    np.testing.assert_allclose(limit.clip_angular(at_limit, np.array([0.0, 0.0, -0.5]), np.eye(3)), [0, 0, -0.5])


def test_the_sim_arm_stops_at_the_wrist_range() -> None:
    cell = sim.load_cell("keyhole", {"embodiment.wrist_range": "30 deg", "random.peg_axial": ["0 deg", "0 deg"]})
    episode = cell.episode(0)
    arm = episode.capabilities["arm"]
    assert math.isclose(arm.wrist_range, math.radians(30))
    start = arm.tcp_pose()
    target = Pose(start.position, quat_mul(start.quaternion, quat_from_axis_angle(Z, math.radians(90))))
    for _ in range(100):
        arm.command_wrench(np.zeros(6), target, np.full(6, 500.0), np.array([200.0] * 3 + [0.2] * 3))
        episode.advance()
    turn = turn_about_axis(start.quaternion, arm.tcp_pose().quaternion)
    assert math.radians(25) < turn < math.radians(31)
