"""The default assembly tree on the default cell, with real physics."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from pegbt.trees.testing import StandIn, assert_never_reached, assert_status, assert_visited
from tests.scenarios.conftest import TaskAtEnd

TREE = str(Path(__file__).resolve().parents[2] / "trees" / "round_hole_insertion.yaml")
STAGES = ["*/ApproachHole", "*/Touch", "*/SpiralSearch", "*/Insert"]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_stages_run_in_order_and_the_peg_ends_inserted(pegbt_run, seed: int) -> None:
    result = pegbt_run(TREE, seed=seed)
    assert_status(result, "SUCCESS")
    assert_visited(result, STAGES)
    assert [s.status for s in result.stages_of("/insertion/*")] == ["SUCCESS"] * 4
    assert result.peak_force_n is not None and result.peak_force_n < 50.0


def test_a_perception_error_beyond_the_search_radius_fails_with_a_reason(pegbt_run) -> None:
    five_mm_off = {"sensors.perception.error_centre": "5 mm", "sensors.perception.error_edge": "5 mm"}
    result = pegbt_run(TREE, seed=0, params={"search_radius": "2 mm"}, cell_params=five_mm_off)
    assert_status(result, "FAILURE")
    assert result.reason == "/insertion/SpiralSearch: no hole within 2 mm of the perceived one"
    assert_never_reached(result, "*/Insert")
    assert result.sim_time_s < 15.0  # the spiral's own bound, far inside the 30 s episode limit


SEEN_HIGH = {"sensors.perception.bias": [0, 0, "3 mm"]}
BIAS_SEEDS = range(6)
NOT_INSERTED = re.compile(r"task: not inserted \(true depth (\d+\.\d\d) mm of 38 mm, axes (\d+\.\d) deg apart\)")


def test_a_perception_bias_fools_the_tree_but_not_the_task(pegbt_run) -> None:
    """The leaves measure depth against the perceived hole, as a real cell must: seen 3 mm higher
    than it is, the hole is 'inserted' 3 mm short. The tree says SUCCESS; the task, which reads
    the true depth, does not, and the episode fails with its reason (the true depth and angle).
    Over seeds 0-5 at least 5 episodes go so, each 3 mm (within 0.4) shallower than the same
    seed without the bias, which the task passes. Measured on MuJoCo 4.1.0 and 4.2.0: seeds
    0-19 20/20 on each, 2.83-3.16 mm shallower, the axes 0.1-0.5 deg apart."""
    fooled = 0
    for seed in BIAS_SEEDS:
        unbiased, biased = TaskAtEnd(), TaskAtEnd()
        truth = pegbt_run(TREE, seed=seed, observers=[unbiased])
        result = pegbt_run(TREE, seed=seed, cell_params=SEEN_HIGH, observers=[biased])
        if not (truth.success and result.tree_status == "SUCCESS"):
            continue
        assert_status(result, "FAILURE")
        reason = NOT_INSERTED.fullmatch(result.reason)
        assert reason, result.reason
        assert float(reason[1]) == pytest.approx(biased.depth * 1e3, abs=0.005)
        assert float(reason[2]) == pytest.approx(math.degrees(biased.axis_angle), abs=0.05)
        assert unbiased.depth - biased.depth == pytest.approx(3e-3, abs=0.4e-3)
        fooled += 1
    assert fooled >= 5


@pytest.mark.golden(mujoco="4.2.0")
def test_seed_0_seen_3_mm_high_stops_at_a_true_depth_of_36_07_mm(pegbt_run) -> None:
    """The judge's reason to the hundredth of a millimetre (36.13 mm, 0.4 deg on 4.1.0)."""
    result = pegbt_run(TREE, seed=0, cell_params=SEEN_HIGH)
    assert result.tree_status == "SUCCESS"
    assert result.reason == "task: not inserted (true depth 36.07 mm of 38 mm, axes 0.5 deg apart)"


def test_the_force_guard_stops_the_tree(pegbt_run) -> None:
    result = pegbt_run(TREE, seed=0, params={"force_limit": "2 N"}, substitute={"*/ApproachHole": StandIn.succeed()})
    assert_status(result, "FAILURE")
    assert result.reason.startswith("/insertion: guard 'ForceBelow' turned false: wrist force")
    assert_never_reached(result, "*/SpiralSearch")


def test_a_physics_fault_fails_its_episode_and_the_batch_goes_on() -> None:
    from pegbt.trees.runs.batch import RunRequest, run_batch

    # a 1 um penetration bound: the first firm contact counts as a fault
    request = RunRequest(TREE, cell="round_hole", cell_params={"physics.penetration_limit": "0.001 mm"})
    batch = run_batch(request, [0, 1])
    assert [e.seed for e in batch.episodes] == [0, 1]
    for episode in batch.episodes:
        assert episode.status == "FAILURE"
        assert episode.reason.startswith("physics: penetration")
        assert all(s.status != "RUNNING" for s in episode.stages)  # the root was stopped cleanly


def test_workers_give_the_results_of_a_serial_run_with_physics() -> None:
    from pegbt.trees.runs.batch import RunRequest, run_batch

    request = RunRequest(TREE, cell_params={"time_limit": "1.5 s"})
    serial, parallel = run_batch(request, range(3)), run_batch(request, range(3), workers=2)

    def comparable(batch):
        return [{k: v for k, v in e.to_json().items() if k != "wall_time_s"} for e in batch.episodes]

    assert comparable(serial) == comparable(parallel)
    assert {e.reason for e in serial.episodes} == {"time limit 1.5 s reached"}  # they did move
