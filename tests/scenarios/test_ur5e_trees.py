"""The shipped trees run unchanged on the UR5e arm (`embodiment.kind: ur5e`), and an arm driven
beyond its reach ends the episode with a reason naming the limit."""

from __future__ import annotations

from pathlib import Path

from pegbt.trees.testing import assert_status

TREES = Path(__file__).resolve().parents[2] / "trees"
ARM = {"embodiment.kind": "ur5e"}


def test_perturbation_tree_inserts_the_keyhole_peg_on_the_arm(pegbt_run):
    result = pegbt_run(str(TREES / "perturbation_insertion.yaml"), seed=0, cell_params=ARM)
    assert_status(result, "SUCCESS")


def test_lock_tree_inserts_into_the_inclined_lock_on_the_arm(pegbt_run):
    result = pegbt_run(str(TREES / "lock_insertion.yaml"), seed=0, cell_params=ARM)
    assert_status(result, "SUCCESS")


REACH_OUT = """pegbt: 1
name: reach_out
cell: {cell}
root:
  skill: ApproachHole
  with: {{height: "5 mm", max_speed: "100 mm/s"}}
  timeout: "12 s"
"""


def test_a_hole_perceived_beyond_the_reach_fails_naming_the_limit(pegbt_run, tmp_path, monkeypatch):
    """Perception places the hole 0.6 m beyond where it is: ApproachHole drives the arm out
    of its reach, and the episode ends with the arm's reason."""
    monkeypatch.chdir(tmp_path)
    tree = tmp_path / "reach_out.yaml"
    tree.write_text(REACH_OUT.format(cell=TREES.parent / "sim" / "cells" / "round_hole.yaml"))
    params = {**ARM, "sensors.perception.bias": ["600 mm", "0 mm", "0 mm"]}
    result = pegbt_run(str(tree), seed=0, cell_params=params)
    assert_status(result, "FAILURE")
    assert result.reason.startswith("arm: ")
    assert "reach limit" in result.reason or "elbow singularity" in result.reason


def test_perturbation_tree_inserts_into_the_part_the_second_arm_holds(pegbt_run):
    result = pegbt_run(str(TREES / "perturbation_insertion.yaml"), seed=0, cell_params={"embodiment.kind": "dual_ur5e"})
    assert_status(result, "SUCCESS")


def test_the_round_hole_tree_inserts_on_the_arm_within_its_force_guard(pegbt_run):
    """Seed 3: with the floating effector's inertia rendered at the tcp the tree inserts, its
    wrist force under the tree's 50 N guard; with the arm's own inertia the guard ends it."""
    tree = str(TREES / "round_hole_insertion.yaml")
    result = pegbt_run(tree, seed=3, cell_params=ARM)
    assert_status(result, "SUCCESS")
    assert result.peak_force_n < 50.0
    heavy = pegbt_run(tree, seed=3, cell_params={**ARM, "embodiment.inertia_shaping": False})
    assert_status(heavy, "FAILURE")
    assert "guard 'ForceBelow'" in heavy.reason
