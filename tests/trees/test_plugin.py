"""The pytest plugin as a user writes with it: the fixture, stand-ins by path glob, assertions."""

from __future__ import annotations

from pathlib import Path

import pytest

from pegbt.core.diagnostics import InputError
from pegbt.trees.testing import (
    StandIn,
    assert_fallback_entered,
    assert_never_reached,
    assert_status,
    assert_visited,
    run_tree,
)

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")


def test_the_example_runs_through_its_fallback(pegbt_run) -> None:
    result = pegbt_run(LOGIC, cell="clock", seed=0)
    assert_status(result, "SUCCESS")
    assert_visited(result, ["*/Wait", "*/wait_or_recover/Wait", "*/recover", "*/CheckBlackboard"])
    assert_fallback_entered(result, "*/recover")


def test_a_stand_in_that_succeeds_skips_the_fallback(pegbt_run) -> None:
    result = pegbt_run(
        LOGIC, substitute={"*/wait_or_recover/Wait": StandIn.succeed(ticks=2)}, blackboard={"done": True}
    )
    assert_status(result, "SUCCESS")
    assert_never_reached(result, "*/recover*")


def test_modifiers_stay_around_a_stand_in(pegbt_run) -> None:
    result = pegbt_run(LOGIC, substitute={"*/wait_or_recover/Wait": StandIn.running()})
    stage = result.stages_of("*/wait_or_recover/Wait")[0]
    assert (stage.status, stage.reason) == ("FAILURE", "timeout after 1 s")
    assert_fallback_entered(result, "*/recover")


def test_a_stand_in_replaces_a_whole_subtree_and_writes_the_blackboard(pegbt_run) -> None:
    result = pegbt_run(LOGIC, substitute={"*/recover": StandIn.succeed(writes={"done": True})})
    assert_status(result, "SUCCESS")
    assert_never_reached(result, "*/recover/*")
    # a stand-in that writes nothing leaves `done` to the caller to initialise
    failed = pegbt_run(LOGIC, substitute={"*/recover": StandIn.fail(reason="no way back")}, blackboard={"done": False})
    assert_status(failed, "FAILURE")
    assert failed.reason == "/logic_demo/wait_or_recover/recover: no way back"


def test_status_sequences_play_tick_by_tick(pegbt_run, tree_file) -> None:
    path = tree_file("sequence:\n  - skill: Succeed\n    name: step")
    result = pegbt_run(path, substitute={"*/step": StandIn(["RUNNING", "RUNNING", "SUCCESS"])})
    assert result.sim_time_s == pytest.approx(2 * 0.008)


def test_assertions_explain_what_happened(pegbt_run) -> None:
    result = pegbt_run(LOGIC)
    with pytest.raises(AssertionError, match="expected FAILURE, got status SUCCESS"):
        assert_status(result, "FAILURE")
    with pytest.raises(AssertionError, match="no node matching '\\*/Nothing'"):
        assert_visited(result, ["*/Nothing"])
    with pytest.raises(AssertionError, match="started, expected no node"):
        assert_never_reached(result, "*/recover")


def test_pegbt_run_takes_a_registry_and_observers(pegbt_run, registry, tree_file) -> None:
    from pegbt.trees.engine.observers import Observer

    class Ticks(Observer):
        count = 0

        def tick_ended(self, now: float) -> None:
            self.count += 1

    ticks = Ticks()
    result = pegbt_run(tree_file("skill: Probe\nwith: {ticks: 2}"), registry=registry, observers=[ticks])
    assert_status(result, "SUCCESS")
    assert ticks.count == 3


def test_a_substitution_glob_that_matches_no_node_is_an_error(pegbt_run) -> None:
    with pytest.raises(InputError, match=r"substitute '\*/recovr' matches no node \(`pegbt show --paths` lists them\)"):
        pegbt_run(LOGIC, substitute={"*/recovr": StandIn.succeed()})


def test_the_blackboard_check_runs_again_with_the_stand_ins_in(pegbt_run) -> None:
    with pytest.raises(InputError, match=r"logic.yaml:18:7: CheckBlackboard reads blackboard key 'done', but nothing"):
        pegbt_run(LOGIC, substitute={"*/recover": StandIn.succeed()})


def test_paths_resolve_against_the_test_file_and_values_read_as_on_the_command_line(pegbt_run) -> None:
    result = pegbt_run("../../examples/logic.yaml", cell_params={"time_limit": "0.5"}, params={"pause": "0.1 s"})
    assert result.reason == "time limit 0.5 s reached"  # "0.5" is read as YAML, a number of seconds
    shipped = pegbt_run("pegbt:exceptions/verification.yaml", cell="clock", substitute={"*/*": StandIn.succeed()})
    assert_status(shipped, "SUCCESS")


GOLDENS = """
import mujoco
import pytest


@pytest.mark.golden(mujoco=mujoco.__version__)
def test_recorded_here():
    pass


@pytest.mark.golden(mujoco="0.0.1")
def test_recorded_elsewhere():
    raise AssertionError("a golden of another release ran")
"""


def test_a_golden_runs_on_the_mujoco_release_it_names_and_is_skipped_on_any_other(pytester) -> None:
    import mujoco

    pytester.makepyfile(test_goldens=GOLDENS)
    result = pytester.runpytest("-rs", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=1, skipped=1)
    result.stdout.fnmatch_lines(
        [f"SKIPPED * golden for MuJoCo 0.0.1, this is {mujoco.__version__}: bit-exact only within one release"]
    )


def test_a_golden_must_name_its_mujoco_release(pytester) -> None:
    pytester.makepyfile(test_golden="import pytest\n\n@pytest.mark.golden\ndef test_it():\n    pass\n")
    result = pytester.runpytest("-p", "no:cacheprovider")
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    result.stderr.fnmatch_lines(['*test_it: write @pytest.mark.golden(mujoco="X.Y.Z"), the release it holds for'])


def test_a_robot_tree_s_logic_runs_on_the_clock_cell_with_its_unserved_leaves_stood_in() -> None:
    """The round-hole tree's root guard needs the wrist: one word stands in every such leaf."""
    result = run_tree(str(ROOT / "trees" / "round_hole_insertion.yaml"), "clock", stand_in_unserved=StandIn.succeed())
    assert_status(result, "SUCCESS")
    assert_visited(result, ["*/ApproachHole", "*/Touch", "*/SpiralSearch", "*/Insert"])


def test_a_leaf_the_cell_cannot_serve_is_a_message_with_the_way_out_not_a_traceback(pytester) -> None:
    tree = ROOT / "trees" / "round_hole_insertion.yaml"
    pytester.makepyfile(test_unserved=f"def test_it(pegbt_run):\n    pegbt_run({str(tree)!r}, 'clock')\n")
    result = pytester.runpytest("-p", "no:cacheprovider")
    result.assert_outcomes(failed=1)
    out = result.stdout.str()
    assert "ForceBelow needs a wrist force/torque sensor, but cell 'clock' has none" in out
    assert "pegbt_run: stand those leaves in" in out and "stand_in_unserved=StandIn.succeed()" in out
    assert "def run_tree" not in out and "load_tree(" not in out  # pegbt's own frames are hidden
