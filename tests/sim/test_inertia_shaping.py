"""The UR5e's tcp renders the floating end effector's inertia (`sim.inertia_shaping`): a wrench
moves it as it moves the floating effector, and without the shaping the heavier arm lags; the
desired inertia is the rigid body's about the tcp."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.sim import load_cell
from pegbt.sim.inertia_shaping import spatial_inertia
from tests.sim.conftest import QUIET

PUSH = np.array([0.0, 0.0, 4.0, 0.0, 0.0, 0.0])  # N, up, free along z: only the inertia resists
STIFFNESS = np.array([2000.0, 2000.0, 0.0, 50.0, 50.0, 50.0])
DAMPING = np.array([200.0, 200.0, 0.0, 2.0, 2.0, 2.0])


def _speed_after_push(params: dict, periods: int = 3) -> float:
    ep = load_cell("round_hole", {**QUIET, **params}).episode(0)
    arm = ep.capabilities["arm"]
    target = arm.tcp_pose()
    for _ in range(periods):
        arm.command_wrench(PUSH, target, STIFFNESS, DAMPING)
        ep.advance()
    assert ep.physics.fault is None
    return float(arm.tcp_twist()[2])


@pytest.fixture(scope="module")
def floating_speed() -> float:
    return _speed_after_push({})


def test_a_push_moves_the_shaped_arm_as_it_moves_the_floating_effector(floating_speed):
    # 4 N on 2.09 kg for 24 ms: about 46 mm/s
    assert floating_speed == pytest.approx(4.0 / 2.09 * 0.024, rel=0.1)
    shaped = _speed_after_push({"embodiment.kind": "ur5e"})
    assert shaped == pytest.approx(floating_speed, rel=0.1)


def test_without_the_shaping_the_arm_meets_the_push_with_its_own_inertia(floating_speed):
    """The arm's own inertia at the round-hole start (7-13 kg, coupled with its turns) gives
    59 % of the floating effector's speed."""
    own = _speed_after_push({"embodiment.kind": "ur5e", "embodiment.inertia_shaping": False})
    assert 0.0 < own < 0.7 * floating_speed


def test_the_desired_inertia_is_the_rigid_body_about_the_tcp():
    """A point mass 0.1 m up z: pushing the tcp sideways with no turn needs m; turning it about
    x needs m c^2 and drags the tcp along -y (the momentum of the centre)."""
    inertia = spatial_inertia(2.0, np.array([0.0, 0.0, 0.1]), np.zeros((3, 3)))
    np.testing.assert_allclose(inertia @ np.array([1.0, 0, 0, 0, 0, 0]), [2.0, 0, 0, 0, 0.2, 0], atol=1e-12)
    np.testing.assert_allclose(inertia @ np.array([0, 0, 0, 1.0, 0, 0]), [0, -0.2, 0, 0.02, 0, 0], atol=1e-12)
    np.testing.assert_allclose(inertia, inertia.T)
