"""What a leaf can tell from the tcp and the perceived hole alone (pegbt.skills.geometry)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_from_tilt, quat_mul
from pegbt.skills.geometry import axial_error, estimated_axial_error, inserted, insertion_depth, tilt, upright

Z = np.array([0.0, 0.0, 1.0])
HOLE = Pose(np.array([0.5, 0.0, 0.1]), quat_from_axis_angle(Z, 0.4))  # a hole turned 0.4 rad about z


def _peg(turn: float, tilt_angle: float = 0.0) -> Pose:
    """A peg over HOLE turned `turn` about the hole axis from the key slot, then tilted."""
    quat = quat_mul(HOLE.quaternion, quat_mul(quat_from_tilt(tilt_angle, 1.0), quat_from_axis_angle(Z, turn)))
    return Pose(HOLE.position + np.array([0.0, 0.0, 0.01]), quat)


@pytest.mark.parametrize("turn", [0.0, 0.3, -1.2, 3.0])
def test_the_axial_error_is_the_turn_from_the_slot_to_the_tab(turn: float) -> None:
    assert axial_error(_peg(turn), HOLE) == pytest.approx(turn)
    assert axial_error(_peg(turn, tilt_angle=0.05), HOLE) == pytest.approx(turn, abs=0.01)


def test_a_measured_slot_offset_corrects_the_estimate_and_wraps() -> None:
    assert estimated_axial_error(_peg(0.3), HOLE, slot_offset=0.1) == pytest.approx(0.2)
    assert estimated_axial_error(_peg(3.0), HOLE, slot_offset=-0.5) == pytest.approx(3.5 - 2 * math.pi)


def test_upright_keeps_the_turn_and_removes_the_tilt() -> None:
    peg = _peg(0.7, tilt_angle=0.2)
    straight = Pose(peg.position, upright(peg, HOLE))
    assert tilt(peg, HOLE) == pytest.approx(0.2)
    assert tilt(straight, HOLE) == pytest.approx(0.0, abs=1e-9)
    assert axial_error(straight, HOLE) == pytest.approx(0.7, abs=0.02)


def test_depth_is_measured_along_the_hole_axis_from_its_entry() -> None:
    tilted = Pose(np.array([0.5, 0.0, 0.1]), quat_from_tilt(0.6, 0.3))
    tip = tilted.transform_point(np.array([0.002, -0.001, -0.015]))  # 15 mm down, off the axis
    assert insertion_depth(Pose(tip, tilted.quaternion), tilted) == pytest.approx(0.015)
    above = Pose(tilted.transform_point(np.array([0.0, 0.0, 0.004])), tilted.quaternion)
    assert insertion_depth(above, tilted) == pytest.approx(-0.004)


def test_a_perception_error_shows_in_the_depth_as_it_would_on_a_real_cell() -> None:
    """A 1 mm error in the table plane is a depth error of 1 mm sin(tilt) on an inclined hole:
    the reason the lock tree's C5 goes 2 mm past its success depth."""
    tilt_angle = math.radians(35.0)
    true_hole = Pose(np.zeros(3), quat_from_tilt(tilt_angle, 0.0))
    perceived = Pose(np.array([0.001, 0.0, 0.0]), true_hole.quaternion)
    tip = Pose(true_hole.transform_point(np.array([0.0, 0.0, -0.022])), true_hole.quaternion)
    assert insertion_depth(tip, true_hole) - insertion_depth(tip, perceived) == pytest.approx(
        -0.001 * math.sin(tilt_angle), abs=1e-12
    )


def test_inserted_needs_both_the_depth_and_the_axis() -> None:
    deep = Pose(HOLE.transform_point(np.array([0.0, 0.0, -0.02])), HOLE.quaternion)
    assert inserted(deep, HOLE, depth=0.02 - 1e-9, max_tilt=0.01)
    assert not inserted(deep, HOLE, depth=0.021, max_tilt=0.01)
    leaning = Pose(deep.position, quat_mul(HOLE.quaternion, quat_from_tilt(0.05, 0.0)))
    assert not inserted(leaning, HOLE, depth=0.01, max_tilt=0.01)
