"""001's dual-arm cell (`embodiment.kind: dual_arm_hands`): the left hand on the holding arm
grasps the part on its stand and lifts it, and holds it through the stages within a stated slip;
a keyhole at 150 deg needs two reorientations and ends inserted, the perturbation push moving
the part the holding arm keeps under 001 eq. 15 through the hand's grasp. The in-hand turn on a
UR5e's flange is tested beside the floating one, in tests/sim/test_hand_cell.py."""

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


@dataclass
class PartSag(Observer):
    """How far the held part's hole went down from where the lift left it, at most."""

    start: float | None = None
    lowest: list[float] = field(default_factory=lambda: [0.0])

    def episode_started(self, run) -> None:
        self.task = run.episode.task

    def status_changed(self, now, path, old, new, reason) -> None:
        if path.endswith("/LiftPart") and new.name == "SUCCESS":
            self.start = float(self.task.true_hole_pose().position[2])

    def advanced(self, run) -> None:
        if self.start is not None:
            self.lowest[0] = max(self.lowest[0], self.start - float(self.task.true_hole_pose().position[2]))


def test_a_keyhole_at_150_deg_needs_two_reorientations_and_ends_inserted_on_the_dual_arm_cell(pegbt_run) -> None:
    """The left hand grasps the part's handle on its stand and the holding arm lifts it 60 mm;
    one in-hand rotation turns the peg at most 70 deg: 150 -> about 80 -> about 10 deg; then
    the stages push the part, which yields to the holding arm's 1000 N/m (001 eq. 15) through
    the hand's grasp: the 10 N push takes it about 10 mm down. The part's hole frame stays in the
    left palm within 1.5 mm and 1 deg through the lift (measured 0.6 mm, 0.0 deg) and within 6 mm
    and 5 deg through the stages (measured 3.8 mm, 3.3 deg)."""
    sag, slip = PartSag(), GraspSlip()
    result = pegbt_run(
        str(TREES / "dual_arm_keyhole.yaml"),
        seed=1,
        cell_params={"random.peg_axial": ["150 deg", "150 deg"]},
        observers=[sag, slip],
    )
    assert_status(result, "SUCCESS")
    assert [s.status for s in result.stages_of(REORIENT)] == ["SUCCESS", "SUCCESS"]
    assert_visited(
        result,
        ["*/lift/LiftPart", "*/Release", "*/PreShape", "*/BlindGrasp", "*/held/SecureGrasp", "*/stages/Inserting"],
    )
    assert sag.start is not None and sag.lowest[0] > 8e-3  # the push moved the holding arm, not a fixed part
    lift, assembly = slip.of("part")  # the lift's secure grasp, then the one held through the assembly
    assert lift.end <= assembly.start
    assert lift.displacement < 1.5e-3 and lift.turn < math.radians(1.0)
    # the rub and the push work 85 mm above the palm: the part leans and turns a little in the fingers
    assert assembly.displacement < 6e-3 and assembly.turn < math.radians(5.0)


def test_left_hand_leaves_on_a_cell_without_a_second_hand_are_refused_where_they_are_written(capsys) -> None:
    """`hand: left` makes a hand leaf need `left_hand`, `LiftPart` needs `holding_arm`: on the
    one-arm hand cell `pegbt validate` refuses each leaf at its file:line:col, and nothing runs."""
    from pegbt.trees.cli import main

    tree = str(TREES / "dual_arm_keyhole.yaml")
    assert main(["validate", tree, "--cell", "keyhole_hand"]) == 2
    errors = capsys.readouterr().err.splitlines()
    lift = str(TREES / "hold" / "grasp_and_lift.yaml")
    assert f"{lift}:11:7: PreShape needs a second hand, on the holding arm, but cell 'keyhole_hand' has none" in errors
    assert (
        f"{lift}:20:11: LiftPart needs an arm holding the part (001 eq. 15), but cell 'keyhole_hand' has none"
    ) in errors
    assert (
        f"{tree}:14:11: SecureGrasp needs a second hand, on the holding arm, but cell 'keyhole_hand' has none" in errors
    )
    assert not any("InHandReorient needs" in e for e in errors)  # the right hand's leaves are served
    assert main(["run", tree, "--cell", "keyhole_hand", "--quiet"]) == 2


def test_a_holding_hand_is_only_for_the_dual_arm_hand_cell() -> None:
    with pytest.raises(InputError) as info:
        load_cell_config(CELLS_DIR / "keyhole_dual_arm.yaml", {"embodiment.kind": "ur5e"})
    assert any("holder_grip hand is for dual_arm_hands, not ur5e" in d.message for d in info.value.diagnostics)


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
