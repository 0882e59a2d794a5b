"""Tick semantics on the clock cell: memory, reactivity, decorators on sim time, stop on abort."""

from __future__ import annotations

import pytest

from pegbt.trees.clock import ClockCell
from pegbt.trees.loader import load_tree
from pegbt.trees.runner import run_episode
from pegbt.trees.testing import assert_fallback_entered, assert_never_reached, assert_status, assert_visited

CLOCK = ClockCell()


def run(path: str, cell: ClockCell = CLOCK, **kwargs):
    return run_episode(load_tree(path), cell, seed=0, **kwargs)


def test_wait_runs_on_simulation_time(tree_file) -> None:
    result = run(tree_file("skill: Wait\nwith: {duration: 0.1}"))
    assert_status(result, "SUCCESS")
    # 8 ms ticks: the first tick at 0.104 s >= 0.1 s ends it
    assert result.sim_time_s == pytest.approx(0.104)


def test_timeout_fails_a_running_child_on_sim_time(tree_file, terminated) -> None:
    result = run(tree_file("skill: Probe\ntimeout: 40 ms"))
    assert_status(result, "FAILURE")
    assert result.reason == "/t: timeout after 0.04 s"
    assert result.sim_time_s == pytest.approx(0.04)
    assert terminated == [("/t", "INVALID")]


def test_sequence_has_memory_and_reactive_sequence_does_not(tree_file) -> None:
    # A condition that holds only before the flag is set: the memory sequence does not look back.
    body = """
{kind}:
  - condition: CheckBlackboard
    with: {{key: flag, equals: false}}
  - skill: SetBlackboard
    with: {{key: flag, value: true}}
  - skill: Wait
    with: {{duration: 0.05}}
"""
    header = "blackboard: {flag: false}\n"
    memory = run(tree_file(body.format(kind="sequence"), header))
    assert_status(memory, "SUCCESS")
    reactive = run(tree_file(body.format(kind="reactive_sequence"), header, name="r"))
    assert_status(reactive, "FAILURE")
    assert "blackboard 'flag' is True, not False" in reactive.reason


def test_fallback_enters_later_branches_only_on_failure(tree_file) -> None:
    result = run(
        tree_file("""
fallback:
  - skill: Fail
    name: first
  - skill: Succeed
    name: second
  - skill: Succeed
    name: third
""")
    )
    assert_status(result, "SUCCESS")
    assert_visited(result, ["/t/first", "/t/second"])
    assert_fallback_entered(result, "*/second")
    assert_never_reached(result, "*/third")
    assert result.fallbacks_entered == ["/t/second"]


def test_retry_counts_attempts_and_repeat_counts_successes(tree_file) -> None:
    retried = run(tree_file("skill: Probe\nwith: {ticks: 1, result: FAILURE}\nretry: 3"))
    assert_status(retried, "FAILURE")
    assert [s.status for s in retried.stages if s.path == "/t"] == ["FAILURE"]
    assert retried.sim_time_s == pytest.approx(5 * 0.008)  # three attempts of two ticks each
    repeated = run(tree_file("skill: Probe\nwith: {ticks: 2}\nrepeat: 3", name="rep"))
    assert_status(repeated, "SUCCESS")
    assert repeated.sim_time_s == pytest.approx(8 * 0.008)  # three runs of three ticks each


def test_invert_and_parallel_policies(tree_file) -> None:
    assert_status(run(tree_file("skill: Fail\ninvert: true")), "SUCCESS")
    one = "parallel:\n  - skill: Probe\n  - skill: Wait\n    with: {duration: 0.02}\npolicy: one"
    assert_status(run(tree_file(one, name="one")), "SUCCESS")
    all_ = "parallel:\n  - skill: Probe\n    with: {ticks: 5}\n  - skill: Wait\n    with: {duration: 0.02}\npolicy: all"
    result = run(tree_file(all_, name="all"))
    assert_status(result, "SUCCESS")
    assert result.sim_time_s == pytest.approx(5 * 0.008)


def test_guard_stops_the_guarded_node_when_it_turns_false(tree_file, terminated) -> None:
    body = """
parallel:
  - skill: Probe
    name: work
    guard:
      condition: CheckBlackboard
      with: {key: safe, equals: true}
  - sequence:
      - skill: Wait
        with: {duration: 0.05}
      - skill: SetBlackboard
        with: {key: safe, value: false}
policy: all
"""
    result = run(tree_file(body, "blackboard: {safe: true}\n"))
    assert_status(result, "FAILURE")
    assert "guard 'CheckBlackboard' turned false" in result.reason
    assert ("/t/work", "INVALID") in terminated
    guard_checks = result.stages_of("/t/work@guard")
    assert len(guard_checks) == 2 and guard_checks[0].status == "SUCCESS"  # one stage per outcome


def test_time_limit_stops_the_root_so_running_leaves_terminate(tree_file, terminated) -> None:
    cell = ClockCell({"time_limit": "0.1 s"})
    result = run(tree_file("sequence:\n  - skill: Probe\n    name: forever"), cell)
    assert_status(result, "FAILURE")
    assert result.reason == "time limit 0.1 s reached"
    assert terminated == [("/t/forever", "INVALID")]
    assert result.stages_of("/t/forever")[0].status == "INVALID"


def test_ctrl_c_terminates_running_leaves_and_propagates(tree_file, terminated) -> None:
    body = "parallel:\n  - skill: Probe\n    name: a\n  - skill: Probe\n    name: b\n    with: {interrupt_at: 3}"
    with pytest.raises(KeyboardInterrupt):
        run(tree_file(body))
    assert ("/t/a", "INVALID") in terminated


def test_remap_renames_blackboard_keys(tree_file) -> None:
    body = """
sequence:
  - skill: SetBlackboard
    with: {key: done, value: 7}
    remap: {done: finished}
  - condition: CheckBlackboard
    with: {key: finished, equals: 7}
"""
    assert_status(run(tree_file(body)), "SUCCESS")


def test_params_substitute_whole_values_and_inside_strings(tree_file) -> None:
    header = 'params:\n  ms: 40\n  msg: "late"\n'
    body = (
        'sequence:\n  - skill: Wait\n    with: {duration: "${ms} ms"}\n  - skill: Fail\n    with: {reason: "${msg}!"}'
    )
    result = run(tree_file(body, header))
    assert result.reason == "/t/Fail: late!"
    assert result.sim_time_s == pytest.approx(0.04)
    overridden = run_episode(load_tree(tree_file(body, header, name="o"), {"msg": "early"}), CLOCK, 0)
    assert overridden.reason == "/o/Fail: early!"


def test_sibling_names_are_made_unique(tree_file) -> None:
    tree = load_tree(tree_file("sequence:\n  - skill: Succeed\n  - skill: Succeed"))
    assert [c.path for c in tree.root.children] == ["/t/Succeed", "/t/Succeed#2"]


def test_robot_skills_are_refused_on_the_clock_cell(tree_file, monkeypatch) -> None:
    from pegbt.core.diagnostics import InputError
    from pegbt.skills import registry
    from pegbt.skills.base import Skill

    monkeypatch.setattr(registry, "_registered", dict(registry.skills()))  # this test's skill stays here

    @registry.register
    class NeedsArm(Skill):
        needs_robot = True

    with pytest.raises(InputError, match="NeedsArm needs a robot, but cell 'clock' has none"):
        run(tree_file("skill: NeedsArm"))


class _BrokenCell(ClockCell):
    """A clock cell whose odd seeds cannot start."""

    def episode(self, seed: int):
        if seed % 2:
            raise RuntimeError("no such fixture")
        return super().episode(seed)


def test_an_episode_that_cannot_start_fails_alone(tree_file) -> None:
    tree = load_tree(tree_file("skill: Succeed"))
    results = [run_episode(tree, _BrokenCell(), seed) for seed in range(3)]
    assert [r.status for r in results] == ["SUCCESS", "FAILURE", "SUCCESS"]
    assert results[1].reason == "error: the episode did not start: no such fixture"


def test_a_leaf_that_raises_fails_its_episode_with_the_error(tree_file, monkeypatch, terminated) -> None:
    from pegbt.skills.leaves.builtin import Wait

    def broken(self):
        raise ZeroDivisionError("bad gain")

    monkeypatch.setattr(Wait, "update", broken)
    result = run(tree_file("parallel:\n  - skill: Probe\n  - skill: Wait\n    with: {duration: 1}"))
    assert_status(result, "FAILURE")
    assert result.reason == "error: ZeroDivisionError: bad gain"
    assert ("/t/Probe", "INVALID") in terminated  # the tree was still stopped


def test_a_guard_forgets_its_condition_state_when_the_guarded_node_restarts(tree_file, monkeypatch) -> None:
    from pegbt.skills import registry
    from pegbt.skills.base import Condition

    monkeypatch.setattr(registry, "_registered", dict(registry.skills()))

    @registry.register
    class CountsTicks(Condition):
        """Holds for its first two ticks after a reset."""

        count = 0

        def reset(self) -> None:
            self.count = 0

        def check(self) -> bool | str:
            self.count += 1
            return self.count <= 2 or "too many ticks"

    # each attempt runs three ticks; without the reset the second attempt would fail at once
    body = "skill: Probe\nwith: {ticks: 1, result: FAILURE}\nguard: {condition: CountsTicks}\nretry: 2"
    result = run(tree_file(body))
    assert_status(result, "FAILURE")
    assert result.reason == "/t: probe told to fail"
