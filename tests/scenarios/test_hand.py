"""Paper 001's hand on the keyhole_hand cell with real contacts: a blind grasp holds the free peg
through a 30 deg in-hand rotation and a 5 cm lift, and the fingers' measured turn matches the
peg's true one; a grasp on nothing fails with a reason."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import pytest

from benchmarks.grasp_slip import GraspSlip
from pegbt.trees.observers import Observer
from pegbt.trees.testing import assert_status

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


@pytest.mark.parametrize("seed", [0, 1])
def test_a_grasp_holds_through_a_rotation_and_a_lift(pegbt_run, seed: int) -> None:
    slip, height = GraspSlip(), PegHeight()
    result = pegbt_run(TREE, seed=seed, observers=[slip, height])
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
