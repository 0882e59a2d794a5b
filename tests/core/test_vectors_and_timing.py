"""The small helpers several leaf families share."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.core.pose import orientation_error, quat_from_axis_angle
from pegbt.core.vectors import clip_norm, rotate6, vector6
from pegbt.skills.controllers.spiral import ArchimedeanSpiral
from pegbt.skills.timing import HeldFor


def test_clip_norm_only_shortens() -> None:
    assert clip_norm(np.array([3.0, 4.0]), 1.0) == pytest.approx([0.6, 0.8])
    assert clip_norm(np.array([0.3, 0.4]), 1.0) == pytest.approx([0.3, 0.4])


def test_vector6_names_what_is_wrong() -> None:
    assert vector6([1, 2, 3, 4, 5, 6], "damping").dtype == float
    with pytest.raises(ValueError, match="damping needs 6 components"):
        vector6([1, 2, 3], "damping")


def test_rotate6_turns_both_parts() -> None:
    quarter = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert rotate6(quarter, np.array([1.0, 0, 0, 0, 2.0, 0])) == pytest.approx([0, 1.0, 0, -2.0, 0, 0])


def test_orientation_error_is_the_turn_onto_the_target() -> None:
    start = quat_from_axis_angle(np.array([0, 0, 1.0]), 0.2)
    target = quat_from_axis_angle(np.array([0, 0, 1.0]), 0.5)
    assert orientation_error(target, start) == pytest.approx([0, 0, 0.3])


def test_held_for_counts_only_an_unbroken_stretch() -> None:
    held = HeldFor()
    assert [held.update(h, t) for t, h in enumerate([True, True, False, True, True, True])] == [0, 1, 0, 0, 1, 2]
    held.reset()
    assert held.update(True, 10.0) == 0.0


def test_the_spiral_velocity_takes_the_tip_to_the_next_point() -> None:
    spiral = ArchimedeanSpiral(pitch=0.001, speed=0.005, max_radius=0.004)
    t, dt = 1.3, 0.008
    assert spiral.offset(t) + dt * spiral.velocity(t, dt) == pytest.approx(spiral.offset(t + dt))
