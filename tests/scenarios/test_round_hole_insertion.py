"""The default assembly tree on the default cell, with real physics."""

from __future__ import annotations

from pathlib import Path

import pytest

from pegbt.trees.testing import StandIn, assert_never_reached, assert_status, assert_visited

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


def test_a_perception_bias_fools_the_tree_but_not_the_task(pegbt_run) -> None:
    """The leaves measure depth against the perceived hole, as a real cell must: seen 3 mm higher
    than it is, the hole is 'inserted' 3 mm short. The tree says SUCCESS; the task, which reads
    the true depth, does not, and the episode fails with its reason."""
    result = pegbt_run(TREE, seed=0, cell_params={"sensors.perception.bias": [0, 0, "3 mm"]})
    assert result.tree_status == "SUCCESS"
    assert_status(result, "FAILURE")
    assert result.reason.startswith("task: not inserted (true depth 36.")
    assert result.reason.endswith("of 38 mm, axes 0.4 deg apart)")


def test_the_force_guard_stops_the_tree(pegbt_run) -> None:
    result = pegbt_run(TREE, seed=0, params={"force_limit": "2 N"}, substitute={"*/ApproachHole": StandIn.succeed()})
    assert_status(result, "FAILURE")
    assert result.reason.startswith("/insertion: guard 'ForceBelow' turned false: wrist force")
    assert_never_reached(result, "*/SpiralSearch")


def test_a_physics_fault_fails_its_episode_and_the_batch_goes_on() -> None:
    from pegbt.trees.batch import RunRequest, run_batch

    # a 1 um penetration bound: the first firm contact counts as a fault
    request = RunRequest(TREE, cell="round_hole", cell_params={"physics.penetration_limit": "0.001 mm"})
    batch = run_batch(request, [0, 1])
    assert [e.seed for e in batch.episodes] == [0, 1]
    for episode in batch.episodes:
        assert episode.status == "FAILURE"
        assert episode.reason.startswith("physics: penetration")
        assert all(s.status != "RUNNING" for s in episode.stages)  # the root was stopped cleanly


def test_workers_give_the_results_of_a_serial_run_with_physics() -> None:
    from pegbt.trees.batch import RunRequest, run_batch

    request = RunRequest(TREE, cell_params={"time_limit": "1.5 s"})
    serial, parallel = run_batch(request, range(3)), run_batch(request, range(3), workers=2)

    def comparable(batch):
        return [{k: v for k, v in e.to_json().items() if k != "wall_time_s"} for e in batch.episodes]

    assert comparable(serial) == comparable(parallel)
    assert {e.reason for e in serial.episodes} == {"time limit 1.5 s reached"}  # they did move
