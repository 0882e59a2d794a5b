"""001's hand on a UR5e's flange and 001's dual-arm cell (`embodiment.kind: dual_arm_hands`): an
in-hand turn turns the grasp frame without moving the arm's joints; on the dual-arm cell a
keyhole at 150 deg needs two reorientations and ends inserted, the perturbation push moving the
part the holding arm keeps under 001 eq. 15."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from pegbt.core.diagnostics import InputError
from pegbt.sim import load_cell
from pegbt.sim.cellfile import CELLS_DIR, load_cell_config
from pegbt.sim.wrist import turn_about_axis
from pegbt.trees.observers import Observer
from pegbt.trees.testing import assert_status, assert_visited

TREES = Path(__file__).resolve().parents[2] / "trees"
REORIENT = "*/reorientation/reorientation/InHandReorient"


def test_an_in_hand_turn_on_the_arm_turns_the_grasp_frame_and_not_the_joints(tmp_path, monkeypatch) -> None:
    """As on the floating end effector (tests/sim/test_hand_cell.py): with and without a reported
    40 deg turn, the tcp reads the turn and the arm's joints stay where the untouched twin has them."""
    monkeypatch.chdir(tmp_path)
    cell = load_cell("keyhole_hand", {"embodiment.kind": "ur5e"})
    turned, twin = cell.episode(3), cell.episode(3)
    start = turned.capabilities["arm"].tcp_pose()
    turned.capabilities["hand"].object_turned(math.radians(40.0))
    for ep in (turned, twin):
        ep.capabilities["arm"].hold()
        for _ in range(25):
            ep.advance()
    after = turned.capabilities["arm"].tcp_pose()
    assert math.isclose(turn_about_axis(start.quaternion, after.quaternion), math.radians(40.0), abs_tol=1e-3)
    assert np.allclose(after.position, twin.capabilities["arm"].tcp_pose().position, atol=1e-6)
    joints = turned._ids.arm.qpos
    assert np.allclose(turned.data.qpos[joints], twin.data.qpos[joints], atol=1e-6)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ({"hand.kind": "none", "peg.grasp": "50 mm"}, "embodiment dual_arm_hands needs a hand: hand.kind four_finger"),
        ({"embodiment.kind": "dual_ur5e"}, "a hand on a dual-arm cell is embodiment dual_arm_hands, not dual_ur5e"),
    ],
)
def test_the_dual_arm_cell_file_is_checked(override, message) -> None:
    with pytest.raises(InputError) as info:
        load_cell_config(CELLS_DIR / "keyhole_dual_arm.yaml", override)
    assert any(message in d.message for d in info.value.diagnostics), info.value.diagnostics


@dataclass
class PartSag(Observer):
    """How far the held part's hole went down from where the holder placed it, at most."""

    start: float = 0.0
    lowest: list[float] = field(default_factory=lambda: [0.0])

    def episode_started(self, run) -> None:
        self.start = float(run.episode.task.true_hole_pose().position[2])

    def advanced(self, run) -> None:
        self.lowest[0] = max(self.lowest[0], self.start - float(run.episode.task.true_hole_pose().position[2]))


def test_a_keyhole_at_150_deg_needs_two_reorientations_and_ends_inserted_on_the_dual_arm_cell(pegbt_run) -> None:
    """One in-hand rotation turns the peg at most 70 deg: 150 -> about 80 -> about 10 deg; then
    the stages push the part, which yields to the holding arm's 1000 N/m (001 eq. 15): the
    10 N push and the part's 3 N weight take it about 13 mm down."""
    sag = PartSag()
    result = pegbt_run(
        str(TREES / "dual_arm_keyhole.yaml"),
        seed=1,
        cell_params={"random.peg_axial": ["150 deg", "150 deg"]},
        observers=[sag],
    )
    assert_status(result, "SUCCESS")
    assert [s.status for s in result.stages_of(REORIENT)] == ["SUCCESS", "SUCCESS"]
    assert_visited(result, ["*/Release", "*/PreShape", "*/BlindGrasp", "*/held/SecureGrasp", "*/stages/Inserting"])
    assert sag.lowest[0] > 8e-3  # the push moved the holding arm, not a fixed part
