"""Paper 001 section III's grasping math: advanced blind grasping's forces hold the force and
moment equilibrium for any number of fingers (eq. 1-6); the in-hand rotation's additional forces
keep the force equilibrium and break the moment one about the axis (eq. 7-10, with eq. 10's
perpendicular component taken away); the rotation angle from h_1 is signed (eq. 11)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pegbt.skills.controllers.hand import (
    blind_grasp_forces,
    lever_arms,
    object_turn,
    rotation_angle,
    rotation_forces,
    within_friction,
)


def _tips(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-0.03, 0.03, size=(n, 3))


@pytest.mark.parametrize("fingers", [2, 3, 4, 5])
@pytest.mark.parametrize("seed", range(5))
def test_blind_grasp_forces_are_in_force_and_moment_equilibrium(fingers: int, seed: int) -> None:
    tips = _tips(fingers, seed)
    forces = blind_grasp_forces(tips, 20.0)
    assert np.allclose(forces.sum(axis=0), 0.0, atol=1e-12)  # eq. 1
    for point in (np.zeros(3), np.array([0.4, -0.2, 1.0])):  # eq. 2, about any point
        assert np.allclose(np.cross(tips - point, forces).sum(axis=0), 0.0, atol=1e-12)
    assert math.isclose(float(np.linalg.norm(forces, axis=1).sum()), 20.0)  # eq. 6: the net grasping force


def test_blind_grasp_components_head_towards_the_other_fingertips() -> None:
    """Three fingertips: each force is alpha times the sum of (p_j - p_i) / 2 (eq. 3-5)."""
    tips = np.array([[0.0, 0.0, 0.0], [0.04, 0.0, 0.0], [0.0, 0.03, 0.0]])
    forces = blind_grasp_forces(tips, 1.0)
    unscaled = np.array([sum((tips[j] - tips[i]) / 2 for j in range(3) if j != i) for i in range(3)])
    alpha = 1.0 / np.linalg.norm(unscaled, axis=1).sum()
    assert np.allclose(forces, alpha * unscaled)
    assert all(float(f @ (tips.mean(axis=0) - p)) > 0 for f, p in zip(forces, tips, strict=True))  # inwards


def test_lever_arms_are_perpendicular_to_the_axis() -> None:
    """Eq. 10 as printed (a plus) would leave twice the axial component in h_i."""
    tips = _tips(4, 7)
    axis = np.array([0.3, -0.2, 1.0])
    levers = lever_arms(tips, axis)
    assert np.allclose(levers @ axis, 0.0, atol=1e-15)
    relative = tips - tips.mean(axis=0)
    assert np.allclose(levers + np.outer(relative @ axis, axis) / (axis @ axis), relative)


@pytest.mark.parametrize("error", [0.4, -0.4])
def test_rotation_forces_keep_force_equilibrium_and_turn_about_the_axis(error: float) -> None:
    tips = _tips(4, 3)
    axis = np.array([0.0, 0.0, 1.0])
    extra = rotation_forces(tips, axis, error, 500.0)
    assert np.allclose(extra.sum(axis=0), 0.0, atol=1e-12)  # eq. 1 still holds
    centre = tips.mean(axis=0)
    moment = np.cross(tips - centre, extra).sum(axis=0)
    assert math.copysign(1.0, float(moment @ axis)) == math.copysign(1.0, error)  # eq. 2 broken, the right way
    grasp = blind_grasp_forces(tips, 20.0)
    assert np.allclose((grasp + extra).sum(axis=0), 0.0, atol=1e-12)  # eq. 7's f* too


def test_rotation_angle_is_signed_about_the_axis() -> None:
    axis = np.array([0.0, 0.0, 1.0])
    start = np.array([0.016, 0.0, 0.0])
    for degrees in (-50.0, -5.0, 20.0, 70.0):
        a = math.radians(degrees)
        turned = np.array([0.016 * math.cos(a), 0.016 * math.sin(a), 0.0])
        assert math.isclose(rotation_angle(start, turned, axis), a, abs_tol=1e-9)


def test_rolling_fingertips_turn_the_object_further_than_their_centres() -> None:
    """Tips of radius 6 mm at 16 mm from the axis roll on a 10 mm object: 1.6 times the turn."""
    assert math.isclose(object_turn(0.5, np.array([0.016, 0.0, 0.0]), 0.006), 0.8)
    assert object_turn(0.5, np.array([0.016, 0.0, 0.0]), 0.0) == 0.5  # point fingertips: eq. 11 as printed


def test_tangential_forces_stay_inside_the_friction_share() -> None:
    grasp = np.array([[4.0, 0.0, 0.0], [-4.0, 0.0, 0.0]])
    tangential = np.array([[0.0, 1.0, 0.0], [0.0, -10.0, 0.0]])
    limited = within_friction(tangential, grasp, 0.5)
    assert np.allclose(limited[0], tangential[0])  # within 2 N: untouched
    assert np.allclose(limited[1], [0.0, -2.0, 0.0])  # scaled to 0.5 x 4 N along its own direction
