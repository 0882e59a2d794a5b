"""The geometry the perturbation leaves switch on, without a robot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_from_tilt, quat_mul
from pegbt.skills.leaves.perturbation import axial_error, estimated_axial_error, tilt, upright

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
