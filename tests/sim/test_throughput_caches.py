"""What the per-tick shortcuts of issue 11 must keep: the arm's tcp pose is read once per physics
state and never served stale, and the servo gains a twist needs come back after a wrench
command changed them."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.core.pose import Pose
from pegbt.sim import load_cell
from pegbt.sim.handles import site_pose


def test_the_tcp_pose_is_shared_within_a_state_and_fresh_after_a_step_or_a_teleport() -> None:
    ep = load_cell("round_hole").episode(0)
    arm = ep.capabilities["arm"]
    pose = arm.tcp_pose()
    assert arm.tcp_pose() is pose
    with pytest.raises(ValueError):
        pose.position[0] = 0.0  # shared by every caller of this state: read-only
    arm.command_twist(np.array([0.0, 0.0, -0.01, 0.0, 0.0, 0.0]))
    ep.advance()
    moved = arm.tcp_pose()
    assert moved is not pose and np.array_equal(moved.position, site_pose(ep.data, ep._ids.tcp).position)
    target = Pose(moved.position + np.array([0.0, 0.0, 0.002]), moved.quaternion)
    ep.set_tcp_pose(target)  # no step, the same time: the pose must still be read afresh
    assert np.allclose(arm.tcp_pose().position, target.position, atol=1e-9)


def test_a_twist_after_a_wrench_command_servos_with_the_servo_gains_again() -> None:
    ep = load_cell("round_hole").episode(0)
    arm, model, driver = ep.capabilities["arm"], ep.model, ep._driver
    arm.command_twist(np.zeros(6))
    servo = model.actuator_gainprm[driver.servo, 0].copy()
    arm.command_wrench(np.zeros(6), arm.tcp_pose(), np.full(6, 7.0), np.full(6, 3.0))
    assert np.array_equal(model.actuator_gainprm[driver.servo, 0], np.full(6, 7.0))
    arm.command_twist(np.zeros(6))
    assert np.array_equal(model.actuator_gainprm[driver.servo, 0], servo)
    assert np.array_equal(servo, driver.servo_k)
