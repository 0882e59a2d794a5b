"""The hybrid velocity/force law of 003 eq. 19-23, checked without a robot."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.skills.controllers.force_velocity import HybridForceVelocity


def test_selection_matrices_are_complementary_and_separate_the_dofs() -> None:
    law = HybridForceVelocity(
        selection=[1, 1, 1, 0, 0, 0], force_gain=[0.0, 0.0, 0.0, 2.0, 2.0, 2.0], desired_wrench=np.zeros(6)
    )
    assert law.selection + law.force_selection == pytest.approx(np.ones(6))  # eq. 21: S_F = I - S_v
    v = law.velocity([0.01, -0.02, 0.03, 9.0, 9.0, 9.0], [50.0, 50.0, 50.0, 0.1, -0.2, 0.3])
    # translations follow v_v whatever the force; rotations follow only the torque, never v_v
    assert v == pytest.approx([0.01, -0.02, 0.03, 0.2, -0.4, 0.6])


def test_free_space_moves_at_minus_kf_fd_and_contact_at_fd_stops() -> None:
    law = HybridForceVelocity.pressing(force=10.0, gain=0.002)
    assert law.velocity(np.zeros(6), np.zeros(6))[2] == pytest.approx(-0.02)  # down at k_F F_d
    assert law.velocity(np.zeros(6), [0, 0, 10.0, 0, 0, 0])[2] == pytest.approx(0.0)
    assert law.velocity(np.zeros(6), [0, 0, 14.0, 0, 0, 0])[2] == pytest.approx(0.008)  # backs off
    # eq. 22: only z is force-controlled; rotations hold (velocity-controlled at v_v = 0)
    assert law.selection == pytest.approx([1, 1, 0, 1, 1, 1])
    assert law.velocity(np.zeros(6), [3.0, 3.0, 10.0, 1.0, 1.0, 1.0]) == pytest.approx(np.zeros(6))


def test_the_height_update_is_equation_23() -> None:
    law = HybridForceVelocity.pressing(force=5.0, gain=0.001)
    forces = [0.0, 1.0, 4.0, 6.0, 5.0]
    z, dt = 0.1, 0.008
    for f in forces:
        z = law.integrate(z, law.velocity(np.zeros(6), [0, 0, f, 0, 0, 0])[2], dt)
    assert z == pytest.approx(0.1 + sum(dt * 0.001 * (f - 5.0) for f in forces))


def test_pressing_on_a_spring_surface_settles_at_the_desired_force() -> None:
    """Closed loop against a stiff surface at z = 0 (20 kN/m, the cell's servo in series with
    the contact): the law approaches, touches and holds F_d without overshooting far."""
    law = HybridForceVelocity.pressing(force=8.0, gain=0.003, max_force_speed=0.015)
    stiffness, dt, z = 2.0e4, 0.008, 0.004
    peak = 0.0
    for _ in range(400):
        f_z = stiffness * max(0.0, -z)
        peak = max(peak, f_z)
        z = law.integrate(z, law.velocity(np.zeros(6), [0, 0, f_z, 0, 0, 0])[2], dt)
    assert stiffness * -z == pytest.approx(8.0, rel=1e-3)
    assert peak < 8.0 * 1.5


def test_the_free_space_speed_is_clipped() -> None:
    law = HybridForceVelocity.pressing(force=100.0, gain=0.01, max_force_speed=0.02)
    assert law.velocity(np.zeros(6), np.zeros(6))[2] == pytest.approx(-0.02)


def test_compliant_rotations_turn_with_the_torque() -> None:
    law = HybridForceVelocity.pressing(force=5.0, gain=0.001, rot_gain=3.0)
    assert law.selection == pytest.approx([1, 1, 0, 0, 0, 0])
    v = law.velocity([0.01, 0.0, 0.5, 0.4, 0.4, 0.4], [0.0, 0.0, 5.0, 0.02, -0.01, 0.0])
    assert v == pytest.approx([0.01, 0.0, 0.0, 0.06, -0.03, 0.0])


@pytest.mark.parametrize(
    "kwargs",
    [
        {"selection": [1, 1, 0.5, 1, 1, 1], "force_gain": np.zeros(6), "desired_wrench": np.zeros(6)},
        {"selection": [1, 1, 0, 1, 1], "force_gain": np.zeros(6), "desired_wrench": np.zeros(6)},
        {"selection": [1, 1, 0, 1, 1, 1], "force_gain": [0, 0, -1, 0, 0, 0], "desired_wrench": np.zeros(6)},
    ],
)
def test_bad_matrices_are_refused(kwargs: dict) -> None:
    with pytest.raises(ValueError):
        HybridForceVelocity(**kwargs)
