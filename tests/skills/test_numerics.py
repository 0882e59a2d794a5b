"""The 3-vector and quaternion helpers give bit for bit what the numpy expressions they replace
gave (issue 11: they run many times a tick, and a last-bit change would change every trace)."""

from __future__ import annotations

import numpy as np

from pegbt.core.pose import Pose, quat_conj, quat_mul, quat_to_matrix, quat_to_rotvec
from pegbt.core.vectors import cross3, norm


def test_norm_and_cross_are_numpys() -> None:
    rng = np.random.default_rng(0)
    for _ in range(2000):
        a, b = rng.standard_normal((2, 3)) * 10.0 ** rng.uniform(-6, 3)
        q = rng.standard_normal(4)
        assert norm(a) == np.linalg.norm(a) and norm(q) == np.linalg.norm(q)
        assert np.array_equal(cross3(a, b), np.cross(a, b))


def test_quaternion_algebra_is_the_numpy_expressions() -> None:
    rng = np.random.default_rng(1)
    for _ in range(2000):
        a, b = rng.standard_normal((2, 4))
        aw, ax, ay, az = a
        bw, bx, by, bz = b
        product = np.array(
            [
                aw * bw - ax * bx - ay * by - az * bz,
                aw * bx + ax * bw + ay * bz - az * by,
                aw * by - ax * bz + ay * bw + az * bx,
                aw * bz + ax * by - ay * bx + az * bw,
            ]
        )
        assert np.array_equal(quat_mul(a, b), product)
        assert np.array_equal(quat_conj(a), a * [1, -1, -1, -1])
        w, x, y, z = a / np.linalg.norm(a)
        assert quat_to_matrix(a)[0, 1] == 2 * (x * y - w * z)
        unit = a / np.linalg.norm(a)
        unit = -unit if unit[0] < 0 else unit
        s = np.linalg.norm(unit[1:])
        assert np.array_equal(quat_to_rotvec(a), 2.0 * np.arctan2(s, unit[0]) * unit[1:] / s)


def test_a_poses_rotation_is_computed_once_and_read_only() -> None:
    pose = Pose(np.zeros(3), np.array([0.5, 0.5, 0.5, 0.5]))
    assert pose.rotation is pose.rotation
    assert not pose.rotation.flags.writeable
    assert np.array_equal(pose.rotation, quat_to_matrix(pose.quaternion))
