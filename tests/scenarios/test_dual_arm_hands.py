"""001's dual-arm cell (`embodiment.kind: dual_arm_hands`): a keyhole at 150 deg needs two
reorientations and ends inserted, the perturbation push moving the part the holding arm keeps
under 001 eq. 15. The in-hand turn on a UR5e's flange is tested beside the floating one, in
tests/sim/test_hand_cell.py."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from benchmarks.grasp_slip import GraspSlip
from pegbt.core.diagnostics import InputError
from pegbt.sim.cellfile import CELLS_DIR, load_cell_config
from pegbt.trees.observers import Observer
from pegbt.trees.testing import assert_status, assert_visited

TREES = Path(__file__).resolve().parents[2] / "trees"
REORIENT = "*/reorientation/reorientation/InHandReorient"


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


def test_the_secure_grasp_keeps_the_peg_on_the_palms_axis_through_a_jam(pegbt_run) -> None:
    """Seed 16 tilts in the bore on its first attempt and jams, and the insertion's contact
    moment bears on the grasp for seconds. With MuJoCo's default impratio (10) the peg crept
    4.5 deg off the palm's axis there and the episode failed; the hand cells' impratio 100 keeps
    it within about 2 deg, and the retry inserts."""
    slip = GraspSlip()
    result = pegbt_run(str(TREES / "dual_arm_keyhole.yaml"), seed=16, observers=[slip])
    assert_status(result, "SUCCESS")
    (hold,) = slip.of("hold")
    assert math.degrees(hold.tilt) < 3.0
