"""Hybrid force-position control of 001 (eq. 27-28) without a robot."""

from __future__ import annotations

import math

import numpy as np

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_from_tilt
from pegbt.skills.controllers.force_position import HybridForcePosition

CONTROL = HybridForcePosition(
    stiffness=np.array([500.0, 500.0, 800.0, 2.0, 2.0, 2.0]), damping=np.array([100.0] * 3 + [0.2] * 3)
)
TILTED_HOLE = Pose(np.array([0.5, 0.1, 0.1]), quat_from_tilt(0.4, 1.0))


def test_omega_is_sigma_rotated_into_world() -> None:  # eq. 28
    omega = CONTROL.omega(TILTED_HOLE.rotation)
    np.testing.assert_allclose(omega @ TILTED_HOLE.z_axis, 0.0, atol=1e-12)  # the push axis is free
    x_axis = TILTED_HOLE.rotation[:, 0]
    np.testing.assert_allclose(omega @ x_axis, x_axis, atol=1e-12)
    np.testing.assert_allclose(omega @ omega, omega, atol=1e-12)  # a projection


def test_no_position_force_along_the_push_axis() -> None:  # eq. 27, first term
    tcp = Pose(TILTED_HOLE.transform_point(np.array([0.002, -0.001, 0.004])), TILTED_HOLE.quaternion)
    force = CONTROL.task_wrench(TILTED_HOLE, TILTED_HOLE, tcp, np.zeros(6), np.zeros(6))[:3]
    local = TILTED_HOLE.rotation.T @ force
    np.testing.assert_allclose(local, [-500.0 * 0.002, 500.0 * 0.001, 0.0], atol=1e-9)


def test_the_perturbation_is_fed_forward_in_the_hole_frame() -> None:  # eq. 27, second term
    w = np.array([0.0, 0.0, -10.0, 0.0, 0.0, 0.3])
    wrench = CONTROL.task_wrench(TILTED_HOLE, TILTED_HOLE, TILTED_HOLE, np.zeros(6), w)
    np.testing.assert_allclose(wrench[:3], -10.0 * TILTED_HOLE.z_axis, atol=1e-12)
    np.testing.assert_allclose(wrench[3:], 0.3 * TILTED_HOLE.z_axis, atol=1e-12)


def test_orientation_is_regulated_on_every_axis() -> None:  # eq. 27, the identity block
    turned = Pose(TILTED_HOLE.position, quat_from_axis_angle(np.array([0, 0, 1.0]), 0.1))
    target = Pose(TILTED_HOLE.position, np.array([1.0, 0, 0, 0]))
    torque = CONTROL.task_wrench(TILTED_HOLE, target, turned, np.zeros(6), np.zeros(6))[3:]
    np.testing.assert_allclose(torque, [0, 0, -0.2], atol=1e-12)


def test_the_robot_command_realises_eq_27() -> None:
    """K diag(Sigma k_p, k_r) in the hole frame, D likewise, w in the hole frame: the wrench an arm
    applies from the command equals eq. 27's task wrench."""
    w = np.array([0.5, -0.2, -10.0, 0.01, 0.02, 0.3])
    target = Pose(TILTED_HOLE.transform_point(np.array([0.0, 0.0, 0.01])), TILTED_HOLE.quaternion)
    tcp = Pose(TILTED_HOLE.transform_point(np.array([0.001, 0.002, 0.0])), TILTED_HOLE.quaternion)
    twist = np.array([0.01, -0.02, 0.03, 0.1, 0.0, -0.1])
    command = CONTROL.command(TILTED_HOLE, target, w)
    r = command.frame.rotation
    k_lin, k_rot = np.diag(command.stiffness[:3]), np.diag(command.stiffness[3:])
    d_lin, d_rot = np.diag(command.damping[:3]), np.diag(command.damping[3:])
    force = r @ (command.wrench[:3] + k_lin @ r.T @ (target.position - tcp.position) - d_lin @ r.T @ twist[:3])
    torque = r @ (command.wrench[3:] - d_rot @ r.T @ twist[3:]) + r @ k_rot @ r.T @ np.zeros(3)
    expected = CONTROL.task_wrench(TILTED_HOLE, target, tcp, twist, w)
    np.testing.assert_allclose(np.concatenate([force, torque]), expected, atol=1e-12)
    assert command.stiffness[2] == 0.0 and math.isclose(command.stiffness[0], 500.0)  # Sigma frees z
