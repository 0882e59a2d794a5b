"""7. Tree-level tests for examples/logic.yaml and examples/guard_timeout.yaml, on the clock cell:
what the trees must do, stated with pegbt's pytest plugin (the `pegbt_run` fixture).

    python -m pytest -q examples/test_logic_tree.py
"""

from pathlib import Path

from pegbt.trees.testing import (
    StandIn,
    assert_fallback_entered,
    assert_never_reached,
    assert_status,
    assert_visited,
)

HERE = Path(__file__).parent


def test_the_long_wait_times_out_and_the_recovery_runs(pegbt_run):
    result = pegbt_run(HERE / "logic.yaml", cell="clock")
    assert_status(result, "SUCCESS")
    assert_visited(result, ["*/Wait", "*/wait_or_recover/Wait", "*/recover"])
    assert_fallback_entered(result, "*/recover")


def test_no_recovery_when_the_wait_succeeds(pegbt_run):
    result = pegbt_run(
        HERE / "logic.yaml",
        cell="clock",
        substitute={"*/wait_or_recover/Wait": StandIn.succeed(ticks=2)},
        blackboard={"done": True},
    )
    assert_status(result, "SUCCESS")
    assert_never_reached(result, "*/recover*")


def test_a_robot_tree_s_logic_on_the_clock_cell(pegbt_run):
    # every leaf the clock cell cannot serve (the arm's, the wrist's, the root guard's ForceBelow)
    # is stood in; the stage that runs past its timeout fails the episode there
    result = pegbt_run(
        HERE / "guard_timeout.yaml",
        cell="clock",
        substitute={"*/SpiralSearch": StandIn.running()},
        stand_in_unserved=StandIn.succeed(),
    )
    assert_status(result, "FAILURE")
    assert "/insertion/SpiralSearch: timeout after 15 s" in result.reason
    assert_never_reached(result, "*/Insert")
