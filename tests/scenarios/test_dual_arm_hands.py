"""001's dual-arm cell (`embodiment.kind: dual_arm_hands`): the left hand on the holding arm
grasps the part on its stand and lifts it, and holds it through the stages within a stated slip;
a keyhole at 150 deg needs two reorientations and ends inserted, the perturbation push moving
the part the holding arm keeps under 001 eq. 15 through the hand's grasp. The in-hand turn on a
UR5e's flange is tested beside the floating one, in tests/sim/test_hand_cell.py."""

from __future__ import annotations

import fnmatch
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
import yaml
from py_trees.common import Status

from benchmarks.grasp_slip import GraspSlip
from pegbt.core.diagnostics import InputError
from pegbt.sim.cellfile import CELLS_DIR, load_cell_config
from pegbt.trees.engine.observers import Observer, Run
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
    from pegbt.trees.cli.main import main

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


class JamMoment(Observer):
    """Bends the held peg in the hand as a jam does, for as long as the node matching `pattern`
    runs: a steady moment of `size` N m about a horizontal axis whose direction the seed draws."""

    def __init__(self, size: float, seed: int, pattern: str = "*/Wait") -> None:
        angle = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi)
        self.moment = size * np.array([np.cos(angle), np.sin(angle), 0.0])
        self.pattern = pattern

    def episode_started(self, run: Run) -> None:
        self.episode = run.episode

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        if fnmatch.fnmatchcase(path, self.pattern):
            bending = new == Status.RUNNING
            self.episode.data.xfrc_applied[self.episode._ids.peg, 3:] = self.moment if bending else 0.0


HOLD = str(Path(__file__).parent / "hand_grasp_lift.yaml")
HAND_TREE = TREES / "perturbation_insertion_hand.yaml"  # the secure grasp it holds the peg in
JAM_SEEDS = range(3)


def test_the_secure_grasp_keeps_the_peg_on_the_palms_axis_through_a_jam(pegbt_run) -> None:
    """A peg that tilts in the bore and jams bears the insertion's contact moment on the grasp
    for seconds; with MuJoCo's default impratio (10) the held peg creeps off the palm's axis (on
    the dev block's jams 3.5-4.7 deg over the 5 s of Inserting, docs/papers/001-dual-arm.md), which the dual-arm
    cell's impratio 100 holds down. Here the jam's moment is put on the held peg directly:
    0.03 N m for 3 s, about a horizontal axis the seed draws, the peg in the hand tree's secure
    grasp on the dual-arm cell. At impratio 100 the peg stays within 3 deg of where the secure
    grasp took it on each of seeds 0-2; at 10 it creeps further on each, past 3 deg on at least
    2. Measured on MuJoCo 4.1.0 and 4.2.0 alike, seeds 0-7: 1.66-1.68 deg at 100, 4.32-4.35 deg
    at 10. (Seed 16 of the shipped tree, which jammed and then inserted at 100 on 4.1.0 and failed
    at 10, goes the other way on 4.2.0: one seed is one trajectory.)"""
    grasp = {
        name: yaml.safe_load(HAND_TREE.read_text())["params"][name] for name in ("grasp_force", "finger_stiffness")
    }
    crept = 0
    for seed in JAM_SEEDS:
        tilts: dict[int, float] = {}
        for impratio in (100, 10):
            slip = GraspSlip()
            result = pegbt_run(
                HOLD,
                cell="keyhole_dual_arm",
                seed=seed,
                params={**grasp, "hold": "3 s"},
                cell_params={"physics.impratio": impratio},
                observers=[slip, JamMoment(0.03, seed)],
            )
            assert result.tree_status == "SUCCESS", result.reason  # the task judges an insertion, not made here
            (hold,) = slip.of("hold")
            tilts[impratio] = math.degrees(hold.tilt)
        assert tilts[100] < 3.0 and tilts[10] > tilts[100], (seed, tilts)
        crept += tilts[10] > 3.0
    assert crept >= 2
