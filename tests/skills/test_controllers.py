"""The controllers leaves wrap, checked against their equations without a robot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pegbt.core.pose import Pose, quat_between, quat_from_axis_angle, quat_to_matrix, quat_to_rotvec
from pegbt.skills.controllers.pose_servo import PoseServo
from pegbt.skills.controllers.spiral import ArchimedeanSpiral


def test_spiral_radius_grows_one_pitch_per_turn_at_constant_path_speed() -> None:
    spiral = ArchimedeanSpiral(pitch=0.001, speed=0.01, max_radius=0.005)
    ts = np.linspace(1.0, 2.0, 2001)
    points = np.array([spiral.offset(t) for t in ts])
    radii = np.linalg.norm(points, axis=1)
    angles = np.array([spiral.angle(t) for t in ts])
    assert radii == pytest.approx(spiral.pitch * angles / (2 * math.pi))  # r = pitch theta / 2 pi
    path_speed = np.linalg.norm(np.diff(points, axis=0), axis=1).sum() / (ts[-1] - ts[0])
    assert path_speed == pytest.approx(0.01, rel=0.01)
    assert not spiral.exhausted(spiral.duration() * 0.99)
    assert spiral.exhausted(spiral.duration() * 1.01)


def test_pose_servo_is_proportional_and_saturates() -> None:
    servo = PoseServo(gain=5.0, rot_gain=2.0, max_speed=0.05, max_angular_speed=0.5)
    here = Pose.identity()
    near = Pose(np.array([0.001, 0.0, -0.002]), quat_from_axis_angle([0, 0, 1], 0.1))
    twist = servo.twist(here, near)
    assert twist[:3] == pytest.approx([0.005, 0.0, -0.01])
    assert twist[3:] == pytest.approx([0.0, 0.0, 0.2])
    far = Pose(np.array([1.0, 0.0, 0.0]), quat_from_axis_angle([1, 0, 0], 2.0))
    twist = servo.twist(here, far)
    assert np.linalg.norm(twist[:3]) == pytest.approx(0.05)
    assert np.linalg.norm(twist[3:]) == pytest.approx(0.5)
    assert servo.errors(here, near) == pytest.approx((math.hypot(0.001, 0.002), 0.1))


def test_quat_between_takes_one_direction_onto_another() -> None:
    for a, b in [([0, 0, 1], [0, 1, 1]), ([1, 0, 0], [-1, 0, 0]), ([0, 0, 1], [0, 0, 1])]:
        q = quat_between(np.array(a, float), np.array(b, float))
        assert quat_to_matrix(q) @ np.array(a, float) == pytest.approx(np.array(b, float) / np.linalg.norm(b))
    q = quat_between(np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 1.0]))
    assert np.linalg.norm(quat_to_rotvec(q)) == pytest.approx(math.pi / 4)
