"""Shared drivers for the physics tests. They read the true hole pose from the episode's task,
which tests may do and skills may not, to check the cell rather than any strategy."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.core.pose import Pose
from pegbt.sim import load_cell
from pegbt.sim.episode import MujocoEpisode

QUIET = {"sensors.force_torque.force_noise": 0.0, "sensors.force_torque.torque_noise": 0.0}
SOFT = np.array([300.0, 300.0, 0.0, 2.0, 2.0, 4.0])  # compliant sideways and in tilt, free along the axis
PUSH_DAMPING = np.array([90.0, 90.0, 150.0, 0.3, 0.3, 0.3])


def compliant_push(ep: MujocoEpisode, target: Pose, push: float) -> None:
    """Command one period of `push` newtons along -z of `target`, held to its axis only by soft
    springs: where the peg goes is up to the contacts."""
    ep.capabilities["arm"].command_wrench(np.array([0, 0, -push, 0, 0, 0]), target, SOFT, PUSH_DAMPING, target)


def straight_insert(ep: MujocoEpisode, push: float = 10.0, limit: float = 4.0) -> bool:
    """Servo the peg onto the true hole axis, aligned with the hole (key included), then push
    along -z of the hole with lateral and angular compliance until inserted or `limit` s."""
    task, arm = ep.task, ep.capabilities["arm"]
    hole = task.true_hole_pose()
    above = Pose(hole.transform_point(np.array([0.0, 0.0, 0.004])), hole.quaternion)
    stiff = np.array([800.0, 800.0, 800.0, 4.0, 4.0, 4.0])
    damp = np.array([90.0, 90.0, 90.0, 0.3, 0.3, 0.3])
    descending = False
    while ep.clock.time < limit and task.should_terminate_episode() is None:
        if not descending:
            rel = arm.tcp_pose().relative_to(above)
            descending = np.linalg.norm(rel.position) < 3e-4 and task.axis_angle() < np.radians(0.5)
            arm.command_wrench(np.zeros(6), above, stiff, damp, hole)
        else:
            compliant_push(ep, hole, push)
        ep.advance()
        if task.inserted():
            return True
    return False


@pytest.fixture(scope="session")
def round_cell():
    return load_cell("round_hole", QUIET)
