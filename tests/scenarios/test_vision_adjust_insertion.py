"""002 with real physics and rendering: the vision tree locates a hole the cell moved, from
pixels to insertion; AdjustByContact brings a peg 4 mm off and tilted into the bore from the
contact wrench; and a repeated start needs fewer adjustments once learnt (eq. 8-10)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pegbt.core.diagnostics import InputError
from pegbt.core.pose import Pose
from pegbt.skills.leaves.adjustment import load_model
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.learning.bls.data import EXACT_PERCEPTION
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.testing import FinalBlackboard, assert_status, assert_visited

ROOT = Path(__file__).resolve().parents[2]
TREE = str(ROOT / "trees" / "vision_adjust_insertion.yaml")
ADJUST = str(ROOT / "trees" / "learning" / "bls" / "adjust.yaml")


class TrueHole(Observer):
    """The true hole pose of the episode, which the test compares the estimate with."""

    pose: Pose

    def episode_ended(self, run: Run, result: EpisodeResult) -> None:
        self.pose = run.episode.task.true_hole_pose()


def test_locate_hole_finds_a_moved_and_tilted_hole_and_the_tree_inserts_from_it(pegbt_run) -> None:
    moved = {"fixture.position": ["515 mm", "12 mm", "100 mm"], "random.hole_tilt": ["3 deg", "3 deg"]}
    board, truth = FinalBlackboard(), TrueHole()
    result = pegbt_run(TREE, cell_params=moved, observers=[board, truth])
    assert_status(result, "SUCCESS")
    assert_visited(result, ["*/LocateHole", "*/AdjustByContact", "*/Insert"])
    estimate: Pose = board.values["hole_estimate"]
    assert np.linalg.norm(estimate.position - truth.pose.position) < 1e-3  # the 36/38 mm pair's radial clearance
    assert math.degrees(math.acos(min(1.0, estimate.z_axis @ truth.pose.z_axis))) < 1.0
    assert np.linalg.norm(estimate.position[:2] - [0.515, 0.012]) < 1e-3  # not where the cell file first put it
    assert board.values["hole_diameter"] > 0.035 and board.values["hole_confidence"] > 0.4


def test_adjust_by_contact_converges_from_a_4_mm_offset(pegbt_run) -> None:
    board = FinalBlackboard()
    start = {"oa": "4 mm", "ob": "20 mm", "alpha": "60 deg"}
    result = pegbt_run(ADJUST, "large_hole", params=start, cell_params=EXACT_PERCEPTION, observers=[board])
    assert_status(result, "SUCCESS")
    assert 1 <= board.values["adjustments"] <= 30  # 4 mm is beyond the 1 mm clearance: the first press lands on the rim
    assert board.values["contact_wrench"][2] > 5.0


def test_learning_from_a_success_reduces_the_adjustments_of_the_same_start(pegbt_run) -> None:
    # a start (SI) of the dev poses where the shipped model needs 4 adjustments; the contacts are
    # chaotic enough that a rounded start needs another number
    start = {"oa": 0.003248566552999128, "ob": 0.02102374648816178, "alpha": 4.066411630084061}

    def adjustments(model: object, learn: bool) -> int:
        board = FinalBlackboard()
        result = pegbt_run(
            ADJUST,
            "large_hole",
            seed=7,
            params={**start, "learn": learn},
            cell_params=EXACT_PERCEPTION,
            observers=[board],
            models={"adjustment": model},
        )
        assert_status(result, "SUCCESS")
        return board.values["adjustments"]

    fixed = load_model("adjustment_bls.npz")
    assert [adjustments(fixed, False) for _ in range(2)] == [4, 4]  # the shipped model alone: 4 each time
    learning = load_model("adjustment_bls.npz")
    counts = [adjustments(learning, True) for _ in range(3)]
    assert counts[0] == 4 and max(counts[1:]) <= 2
    # eq. 8: every success adds one corrected sample per contact that failed before it
    assert learning.samples == fixed.samples + sum(counts)


def test_bad_leaf_parameters_are_load_errors_at_the_parameter(tmp_path) -> None:
    """A diameter range upside down and a model file that is not there are refused when the tree
    loads, where the file wrote them, not when the leaf first ticks."""
    tree = tmp_path / "bad.yaml"
    tree.write_text(
        "pegbt: 1\nname: bad\nroot:\n  sequence:\n"
        '    - skill: LocateHole\n      with: {diameter_range: ["40 mm", "30 mm"]}\n'
        "    - skill: AdjustByContact\n      with: {model: no_such_model.npz}\n"
    )
    with pytest.raises(InputError) as caught:
        load_tree(tree)
    found = {(d.line, d.message.split(":")[0]) for d in caught.value.diagnostics}
    messages = " | ".join(d.message for d in caught.value.diagnostics)
    assert "low 40 mm is not below high 30 mm" in messages and "no adjustment model at" in messages
    assert {line for line, _ in found} == {6, 8}
