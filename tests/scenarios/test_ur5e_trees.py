"""The shipped trees run unchanged on the UR5e arm (`embodiment.kind: ur5e`), and an arm driven
beyond its reach ends the episode with a reason naming the limit."""

from __future__ import annotations

from pathlib import Path

import pytest

from pegbt.trees.testing import assert_status
from tests.scenarios.conftest import PeakForceDuring, StopAfter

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


ROUND_HOLE = str(TREES / "round_hole_insertion.yaml")
OWN_INERTIA = {**ARM, "embodiment.inertia_shaping": False}
SHAPING_SEEDS = range(10)
LANDING = 10.0  # N: the tree's push


def test_the_round_hole_tree_inserts_on_the_arm_within_its_force_guard(pegbt_run):
    """With the floating effector's inertia rendered at the tcp the tree inserts on the arm, its
    wrist force under the tree's 50 N guard, on at least 3 of seeds 0-9, and Touch lands the peg
    on the plate (at 10 mm/s) within the tree's 10 N push on at least 8; with the arm's own
    inertia (7-13 kg at the tcp against 2 kg) it lands harder, within 10 N on at most 7.
    Measured with the shaping: 5/10 inserted on MuJoCo 4.1.0 and 7/10 on 4.2.0 (seeds 0-19:
    10/20 and 16/20), landed within 10 N 10/10 on both (seeds 0-19 18/20: 15 and 18 at 38-40 N);
    with the arm's own inertia landed within it 4/10 and 5/10 (up to 45 N). Whether the arm's own
    inertia inserts is a matter of the release, so it is not stated here: 0/20 on 4.1.0, 13/20 on
    4.2.0, where its Insert impacts are softer (median peak 21 N against 58 N)."""
    inserted = landed = landed_heavy = 0
    for seed in SHAPING_SEEDS:
        touch = PeakForceDuring("*/Touch")
        result = pegbt_run(ROUND_HOLE, seed=seed, cell_params=ARM, observers=[touch])
        if result.success:
            assert result.peak_force_n is not None and result.peak_force_n < 50.0
            inserted += 1
        landed += touch.peak is not None and touch.peak < LANDING
        heavy = PeakForceDuring("*/Touch")
        pegbt_run(ROUND_HOLE, seed=seed, cell_params=OWN_INERTIA, observers=[heavy, StopAfter("*/Touch")])
        landed_heavy += heavy.peak is not None and heavy.peak < LANDING
    assert inserted >= 3 and landed >= 8, (inserted, landed)
    assert landed_heavy <= 7, landed_heavy


@pytest.mark.golden(mujoco="4.2.0")
def test_on_seed_0_the_shaped_arm_inserts_and_the_arms_own_inertia_trips_the_guard(pegbt_run):
    """Seed 0 (the old test's seed 3 inserts both ways on 4.2.0): the heavy arm's spiral trips it."""
    result = pegbt_run(ROUND_HOLE, seed=0, cell_params=ARM)
    assert_status(result, "SUCCESS")
    assert result.peak_force_n < 50.0
    heavy = pegbt_run(ROUND_HOLE, seed=0, cell_params=OWN_INERTIA)
    assert_status(heavy, "FAILURE")
    assert heavy.reason == "/insertion: guard 'ForceBelow' turned false: wrist force 64.9 N above the 50 N limit"
