"""000's assembly-angle (eq. 3-9) and the DC-DMPs (eq. 15-26), without a cell."""

from __future__ import annotations

import math

import numpy as np

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_from_tilt, quat_mul, quat_to_matrix
from pegbt.skills.assembly_angle import (
    AssemblyAngle,
    euler_matrix,
    euler_of_matrix,
    of_matrix,
    of_pose,
    of_quaternion,
    orientation_along,
    to_matrix,
)
from pegbt.skills.dmp.assembly import AssemblyDMP, Mirror, constrained, exogenous


def _random_rotations(n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    quats = rng.normal(size=(n, 4))
    return [quat_to_matrix(q / np.linalg.norm(q)) for q in quats]


def test_eq8_is_the_direction_cosines_of_eq7() -> None:
    for alpha, beta in [(0.3, -0.2), (-1.0, 0.7), (2.0, 1.2)]:
        angle = of_matrix(euler_matrix(alpha, beta, 0.4))
        expected = np.arccos([math.sin(beta), -math.sin(alpha) * math.cos(beta), math.cos(alpha) * math.cos(beta)])
        assert np.allclose([angle.a, angle.b, angle.c], expected)
        assert angle.feasible()


def test_round_trip_through_quaternions_matrices_and_eq9() -> None:
    for rotation in _random_rotations(200):
        angle = of_matrix(rotation)
        back = to_matrix(angle)  # eq. 9, gamma = 0: the same axis
        assert np.allclose(back[:, 2], rotation[:, 2], atol=1e-9)
        again = of_matrix(back)
        assert np.allclose([again.a, again.b, again.c], [angle.a, angle.b, angle.c], atol=1e-7)
        alpha, beta, gamma = angle.euler()
        assert gamma == 0.0 and np.allclose(euler_matrix(alpha, beta, 0.0), back)
        # constraint 2 gives a back from (b, c) on the side the axis lies
        rebuilt = AssemblyAngle.of_bc(angle.b, angle.c, math.cos(angle.a))
        assert math.isclose(rebuilt.a, angle.a, abs_tol=1e-6)


def test_quaternion_and_pose_forms_agree() -> None:
    hole = Pose(np.array([0.5, 0.0, 0.1]), quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), 0.7))
    local = quat_from_tilt(math.radians(35), 0.4)
    tcp = Pose(np.array([0.5, 0.01, 0.12]), quat_mul(hole.quaternion, local))
    a, b = of_pose(tcp, hole), of_quaternion(local)
    assert np.allclose([a.a, a.b, a.c], [b.a, b.b, b.c])
    assert math.isclose(a.c, math.radians(35), abs_tol=1e-9)
    turned = orientation_along(AssemblyAngle.of_axis(np.array([0.0, 0.0, 1.0])), hole, tcp.quaternion)
    assert math.isclose(of_pose(Pose(tcp.position, turned), hole).c, 0.0, abs_tol=1e-6)


def test_no_singularity_where_euler_angles_have_one() -> None:
    """A steady turn through beta = 90 deg (the peg axis through the hole's +x): X-Y-Z Euler
    angles jump there (alpha and gamma are lost, only their sum is defined), the assembly-angle
    moves as little as the axis does."""
    turn_axis = np.array([0.0, 1.0, 0.0])
    steps = np.linspace(math.radians(80), math.radians(100), 201)
    eulers, angles = [], []
    for beta in steps:
        rotation = quat_to_matrix(quat_from_axis_angle(turn_axis, beta)) @ euler_matrix(0.0, 0.0, 0.5)
        eulers.append(euler_of_matrix(rotation))
        angle = of_matrix(rotation)
        angles.append([angle.a, angle.b, angle.c])
    step = steps[1] - steps[0]
    euler_jump = np.abs(np.diff(np.unwrap(np.array(eulers), axis=0), axis=0)).max()
    angle_jump = np.abs(np.diff(np.array(angles), axis=0)).max()
    assert euler_jump > 1.0  # alpha and gamma swap half a turn at the singularity
    assert angle_jump <= 1.01 * step  # direction cosines move with the axis, never faster


def _demonstration(c0: float, lean: float, n: int = 400) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A rest-to-rest turn upright from tilt c0 leaning towards azimuth `lean`, the lean drifting
    by 10 deg, the tip going down 30 mm."""
    times = np.linspace(0.0, 4.0, n)
    s = times / times[-1]
    bell = s**3 * (10 - 15 * s + 6 * s**2)
    c = c0 * (1 - bell)
    azimuth = lean + math.radians(10) * bell
    axes = np.stack([np.sin(c) * np.cos(azimuth), np.sin(c) * np.sin(azimuth), np.cos(c)], axis=1)
    positions = np.stack([0.002 * (1 - bell), 0.001 * (1 - bell), -0.03 * bell], axis=1)
    return times, positions, axes


def test_dc_dmp_reproduces_its_demonstration() -> None:
    times, positions, axes = _demonstration(math.radians(35), math.radians(40))
    primitive = AssemblyDMP.fit(times, positions, axes, kernels=40)
    start = AssemblyAngle.of_axis(axes[0])
    state = primitive.rollout(positions[0], start, positions[-1])
    dt = times[1] - times[0]
    worst = 0.0
    for i in range(1, len(times)):
        _, angle = state.step(dt)
        worst = max(worst, float(np.linalg.norm(angle.axis - axes[i])))
    assert worst < 0.01


def test_dc_dmp_never_leaves_its_moving_bounds_beyond_the_demonstrations() -> None:
    """Demonstrated from 30-40 deg, generalised to starts at 20 and 50 deg with leans the
    demonstrations never had, and pushed by a large external term: b stays within pi/2 +- c at
    every step, so constraint 2 always has a real a."""
    times, positions, axes = _demonstration(math.radians(35), math.radians(40))
    primitive = AssemblyDMP.fit(times, positions, axes, kernels=40)
    dt = times[1] - times[0]
    for c0, lean, push in [(20, 5, 0.0), (50, 85, 0.0), (50, 88, 400.0), (20, 2, -400.0)]:
        c0r, leanr = math.radians(c0), math.radians(lean)
        axis = np.array([math.sin(c0r) * math.cos(leanr), math.sin(c0r) * math.sin(leanr), math.cos(c0r)])
        state = primitive.rollout(np.array([0.003, 0.0, 0.002]), AssemblyAngle.of_axis(axis), positions[-1])
        for i in range(2 * len(times)):
            _, angle = state.step(dt, torque=push if i < len(times) // 2 else 0.0)
            assert math.pi / 2 - angle.c - 1e-9 <= angle.b <= math.pi / 2 + angle.c + 1e-9
            assert angle.feasible(1e-6)
        assert angle.c < math.radians(1.0)  # the tilt converged upright, as demonstrated


def test_exogenous_state_inverts_eq15() -> None:
    for b, c in [(1.2, 0.5), (1.9, 0.6), (math.pi / 2, 0.3)]:
        assert math.isclose(constrained(exogenous(b, c), c), b, abs_tol=1e-9)


def test_a_mirror_takes_any_quadrant_onto_the_demonstrated_one() -> None:
    demonstrated = np.array([0.3, 0.4, 0.86])
    for axis in ([-0.3, 0.4, 0.86], [0.3, -0.4, 0.86], [-0.3, -0.4, 0.86]):
        mirror = Mirror.onto(np.array(axis), demonstrated)
        assert np.allclose(mirror(np.array(axis)), demonstrated)
        assert np.allclose(mirror(mirror(np.array(axis))), axis)
