"""The velocity admittance controller against 004 eq. 8-9, without a robot."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.skills.controllers.admittance import Admittance

T = 0.008
# 004 Table 3, S2 Contact
M_S2 = np.array([50, 50, 80, 0.5, 0.5, 0.5])
B_S2 = np.array([1e3, 1e3, 1e3, 10, 10, 10])


def test_one_step_is_eq_9_written_out() -> None:
    ctrl = Admittance(M_S2, B_S2, T)
    previous = np.array([0.001, -0.002, 0.003, 0.01, 0.02, -0.03])
    ctrl.reset(previous)
    measured = np.array([1.0, -2.0, 4.0, 0.1, -0.05, 0.02])
    desired = np.array([0.0, 0.0, 10.0, 0.5, -0.1, 0.0])
    v_d = np.array([0.0, 0.0, -0.001, 0.0, 0.0, 0.0])
    got = ctrl.step(measured, desired, v_d)
    # V^k = V_d^k - (T (F_d - F) + M (V_d^{k-1} - V^{k-1})) / (M + T B), with V_d^{k-1} = 0
    expected = v_d - (T * (desired - measured) + M_S2 * (0.0 - previous)) / (M_S2 + T * B_S2)
    assert got == pytest.approx(expected, rel=1e-12)
    # the next step uses this step's V and V_d as its k-1 terms
    again = ctrl.step(measured, desired, v_d)
    assert again == pytest.approx(v_d - (T * (desired - measured) + M_S2 * (v_d - got)) / (M_S2 + T * B_S2))


def test_free_motion_follows_the_first_order_response_of_eq_8() -> None:
    """With V_d = 0 and a constant force error e, eq. 8 gives M dV/dt + B V = -e:
    V(t) = -(e / B) (1 - exp(-B t / M)). The backward-difference step converges to it."""
    ctrl = Admittance(M_S2, B_S2, T)
    desired = np.array([0.0, 0.0, 10.0, 0.5, 0.0, 0.0])
    steps = 100
    for _ in range(steps):
        v = ctrl.step(np.zeros(6), desired)
    t = steps * T
    exact = -(desired / B_S2) * (1 - np.exp(-B_S2 * t / M_S2))
    assert v == pytest.approx(exact, abs=2e-3 * np.abs(desired / B_S2).max())
    assert v[2] < 0  # F_d,z = 10 N drives the tip towards the surface (-z of the tcp)
    for _ in range(2000):
        v = ctrl.step(np.zeros(6), desired)
    assert v == pytest.approx(Admittance.steady_velocity(desired, B_S2), abs=1e-9)
    assert v[2] == pytest.approx(-0.01)  # 10 N / 1e3 N s/m: 10 mm/s


def test_contact_with_a_spring_settles_at_the_desired_force() -> None:
    """Closed loop on a stiff surface 5 mm below: F_z = k * penetration, reading +z."""
    ctrl = Admittance(M_S2, B_S2, T)
    desired = np.array([0.0, 0.0, 10.0, 0.0, 0.0, 0.0])
    stiffness, z = 2e4, 0.005
    forces = []
    for _ in range(3000):
        force = np.zeros(6)
        force[2] = stiffness * max(0.0, -z)
        forces.append(force[2])
        z += ctrl.step(force, desired)[2] * T
    assert forces[-1] == pytest.approx(10.0, rel=1e-3)
    assert max(forces) > 10.0  # underdamped on so stiff a surface: B / (2 sqrt(k M)) = 0.4


def test_switching_gains_keeps_the_velocity() -> None:
    ctrl = Admittance(M_S2, B_S2, T)
    desired = np.array([0.0, 0.0, 10.0, 0.0, 0.0, 0.0])
    for _ in range(50):
        before = ctrl.step(np.zeros(6), desired)
    ctrl.set_gains(np.array([50, 50, 50, 0.08, 0.08, 0.5]), np.array([1e3, 1e3, 1e3, 1.6, 1.6, 10]))  # S3
    after = ctrl.step(np.zeros(6), np.zeros(6))
    # eq. 9 with F_d = F: only the inertia term acts, decaying the velocity by M / (M + T B)
    assert after[2] == pytest.approx(before[2] * 50 / (50 + T * 1e3))


@pytest.mark.parametrize(
    ("inertia", "damping"),
    [(np.ones(5), np.ones(6)), (-np.ones(6), np.ones(6)), (np.zeros(6), np.zeros(6))],
)
def test_bad_gains_are_refused(inertia: np.ndarray, damping: np.ndarray) -> None:
    with pytest.raises(ValueError):
        Admittance(inertia, damping, T)
