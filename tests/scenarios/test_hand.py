"""Paper 001's hand on the keyhole_hand cell with real contacts: a blind grasp holds the free peg
through a 30 deg in-hand rotation and a 5 cm lift, and the fingers' measured turn matches the
peg's true one; a grasp on nothing fails with a reason."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from benchmarks.grasp_slip import GraspSlip
from pegbt.trees.engine.observers import Observer
from pegbt.trees.testing import assert_status, assert_visited

TREE = "hand_grasp_lift.yaml"


@dataclass
class PegHeight(Observer):
    """The peg tip's true height at the start and the end of the episode."""

    heights: list[float] = field(default_factory=list)

    def episode_started(self, run) -> None:
        self.heights.append(float(run.episode.task.peg_tip_pose().position[2]))

    def episode_ended(self, run, result) -> None:
        self.heights.append(float(run.episode.task.peg_tip_pose().position[2]))


class PegAway(Observer):
    """Moves the free peg 10 cm aside before anything ticks: the hand then closes on nothing."""

    def episode_started(self, run) -> None:
        ep = run.episode
        ep.data.qpos[ep._ids.peg_qpos] += 0.1


@pytest.mark.parametrize("kind", ["floating", "ur5e"])  # the hand on the floating end effector, on a UR5e's flange
@pytest.mark.parametrize("seed", [0, 1])
def test_a_grasp_holds_through_a_rotation_and_a_lift(pegbt_run, seed: int, kind: str) -> None:
    slip, height = GraspSlip(), PegHeight()
    result = pegbt_run(TREE, seed=seed, cell_params={"embodiment.kind": kind}, observers=[slip, height])
    assert result.tree_status == "SUCCESS", result.reason  # the task judges an insertion, not made here
    (rotation,) = slip.of("rotation")
    (hold,) = slip.of("hold")
    # the peg truly turned 30 deg in the hand, and the fingers' measure (eq. 11, rolling) agrees
    assert abs(math.degrees(rotation.turn) - 30.0) < 4.0
    assert abs(math.degrees(rotation.turn_error)) < 4.0
    # through the lift the peg stays put in the palm: under 1 mm and 1 deg of slip
    assert hold.displacement < 1e-3
    assert math.degrees(hold.turn) < 1.0
    start, end = height.heights
    assert end - start > 0.049  # it went up with the hand


def test_a_grasp_on_nothing_fails(pegbt_run, tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # MuJoCo may write MUJOCO_LOG.TXT here
    result = pegbt_run(TREE, seed=0, observers=[PegAway()])
    assert_status(result, "FAILURE")
    assert "closed on nothing" in result.reason


HAND_TREE = str(Path(__file__).resolve().parents[2] / "trees" / "perturbation_insertion_hand.yaml")
REORIENT = "*/reorientation/reorientation/InHandReorient"


def test_a_keyhole_at_150_deg_needs_two_reorientations_and_ends_inserted(pegbt_run) -> None:
    """One in-hand rotation turns the peg at most 70 deg: 150 -> about 80 -> about 10 deg, which
    the stages' rubbing takes up."""
    slip = GraspSlip()
    result = pegbt_run(HAND_TREE, seed=1, cell_params={"random.peg_axial": ["150 deg", "150 deg"]}, observers=[slip])
    assert_status(result, "SUCCESS")
    assert [s.status for s in result.stages_of(REORIENT)] == ["SUCCESS", "SUCCESS"]
    assert_visited(result, ["*/Release", "*/PreShape", "*/BlindGrasp", "*/held/SecureGrasp", "*/stages/Inserting"])
    # the secure grasp through lift, approach and insertion: the tip stays within 3 mm of where
    # the grasp put it; the fingers yield to the rub about the peg axis (0.6 N m on 3000 N/m
    # fingertips) by some degrees, most while the tab is caught in the slot (here 2.0 mm and
    # 3.6 deg; 4.9 deg on average, 11 deg at most over the benchmark's fresh 100 episodes),
    # never by a slip out of the grasp
    (hold,) = slip.of("hold")
    assert hold.displacement < 3e-3
    assert math.degrees(hold.turn) < 15.0


def test_a_small_axial_error_is_not_reoriented(pegbt_run) -> None:
    result = pegbt_run(HAND_TREE, seed=2, cell_params={"random.peg_axial": ["5 deg", "5 deg"]})
    assert_status(result, "SUCCESS")
    assert result.stages_of(REORIENT) == []


def test_a_hand_tree_is_refused_on_a_cell_without_a_hand(capsys) -> None:
    from pegbt.trees.cli.main import main

    assert main(["validate", HAND_TREE, "--cell", "keyhole"]) == 2
    assert "PreShape needs a dexterous hand" in capsys.readouterr().err
