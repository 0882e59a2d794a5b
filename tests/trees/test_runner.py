"""Tick semantics on the clock cell: memory, reactivity, decorators on sim time, stop on abort."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.core.pose import Pose
from pegbt.core.verdict import Verdict
from pegbt.skills.base import Condition, Skill
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.engine.cell_contract import Cell
from pegbt.trees.engine.clock import ClockCell
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer, Run, hooks
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.testing import (
    StandIn,
    assert_fallback_entered,
    assert_never_reached,
    assert_status,
    assert_visited,
)

CLOCK = ClockCell()


@pytest.fixture
def run(registry: SkillRegistry) -> Callable[..., EpisodeResult]:
    """One episode, seed 0, of a tree file loaded with the test registry (Probe included)."""

    def run(path: str, cell: Cell = CLOCK, **kwargs) -> EpisodeResult:
        return run_episode(load_tree(path, registry=registry), cell, seed=0, **kwargs)

    return run


def test_wait_runs_on_simulation_time(run, tree_file) -> None:
    result = run(tree_file("skill: Wait\nwith: {duration: 0.1}"))
    assert_status(result, "SUCCESS")
    # 8 ms ticks: the first tick at 0.104 s >= 0.1 s ends it
    assert result.sim_time_s == pytest.approx(0.104)


def test_timeout_fails_a_running_child_on_sim_time(run, tree_file, terminated) -> None:
    result = run(tree_file("skill: Probe\ntimeout: 40 ms"))
    assert_status(result, "FAILURE")
    assert result.reason == "/t: timeout after 0.04 s"
    assert result.sim_time_s == pytest.approx(0.04)
    assert terminated == [("/t", "INVALID")]


def test_timeout_expires_before_a_child_that_would_finish_in_that_tick(run, tree_file) -> None:
    # BT.CPP 4.10's Timeout: the timer halts the child when the time is up, and the next tick
    # fails without ticking it; a 96 ms Wait under a 96 ms timeout never gets its last tick
    result = run(tree_file("skill: Wait\nwith: {duration: 96 ms}\ntimeout: 96 ms"))
    assert_status(result, "FAILURE")
    assert result.reason == "/t: timeout after 0.096 s"
    assert result.sim_time_s == pytest.approx(0.096)
    finished = run(tree_file("skill: Wait\nwith: {duration: 88 ms}\ntimeout: 96 ms"))
    assert_status(finished, "SUCCESS")
    assert finished.sim_time_s == pytest.approx(0.088)


def test_sequence_has_memory_and_reactive_sequence_does_not(run, tree_file) -> None:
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


def test_fallback_enters_later_branches_only_on_failure(run, tree_file) -> None:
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


def test_retry_counts_attempts_and_repeat_counts_successes(run, tree_file) -> None:
    retried = run(tree_file("skill: Probe\nwith: {ticks: 1, result: FAILURE}\nretry: 3"))
    assert_status(retried, "FAILURE")
    assert [s.status for s in retried.stages if s.path == "/t"] == ["FAILURE"]
    # three attempts of two ticks each, the next one starting in the tick the last one failed (BT.CPP)
    assert retried.sim_time_s == pytest.approx(3 * 0.008)
    repeated = run(tree_file("skill: Probe\nwith: {ticks: 2}\nrepeat: 3", name="rep"))
    assert_status(repeated, "SUCCESS")
    assert repeated.sim_time_s == pytest.approx(6 * 0.008)  # three runs of three ticks, overlapping by one


def test_invert_and_parallel_policies(run, tree_file) -> None:
    assert_status(run(tree_file("skill: Fail\ninvert: true")), "SUCCESS")
    one = "parallel:\n  - skill: Probe\n  - skill: Wait\n    with: {duration: 0.02}\npolicy: one"
    assert_status(run(tree_file(one, name="one")), "SUCCESS")
    all_ = "parallel:\n  - skill: Probe\n    with: {ticks: 5}\n  - skill: Wait\n    with: {duration: 0.02}\npolicy: all"
    result = run(tree_file(all_, name="all"))
    assert_status(result, "SUCCESS")
    assert result.sim_time_s == pytest.approx(5 * 0.008)


def test_guard_stops_the_guarded_node_when_it_turns_false(run, tree_file, terminated) -> None:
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


def test_time_limit_stops_the_root_so_running_leaves_terminate(run, tree_file, terminated) -> None:
    cell = ClockCell({"time_limit": "0.1 s"})
    result = run(tree_file("sequence:\n  - skill: Probe\n    name: forever"), cell)
    assert_status(result, "FAILURE")
    assert result.reason == "time limit 0.1 s reached"
    assert terminated == [("/t/forever", "INVALID")]
    assert result.stages_of("/t/forever")[0].status == "INVALID"


def test_ctrl_c_terminates_running_leaves_and_propagates(run, tree_file, terminated) -> None:
    body = "parallel:\n  - skill: Probe\n    name: a\n  - skill: Probe\n    name: b\n    with: {interrupt_at: 3}"
    with pytest.raises(KeyboardInterrupt):
        run(tree_file(body))
    assert ("/t/a", "INVALID") in terminated


def test_remap_renames_blackboard_keys(run, tree_file) -> None:
    body = """
sequence:
  - skill: SetBlackboard
    with: {key: done, value: 7}
    remap: {done: finished}
  - condition: CheckBlackboard
    with: {key: finished, equals: 7}
"""
    assert_status(run(tree_file(body)), "SUCCESS")


def test_params_substitute_whole_values_and_inside_strings(run, tree_file) -> None:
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


class NeedsArmAndWrist(Skill):
    """Test leaf: needs what the clock cell lacks."""

    needs = frozenset({"wrist", "arm"})

    def update(self) -> Status:
        return Status.SUCCESS


class ArmOnly(ClockCell):
    """A clock cell that claims an arm and nothing else (no provider: nothing here ticks)."""

    name = "arm_only"
    capabilities = frozenset({"arm"})


def test_leaves_needing_capabilities_the_cell_lacks_are_refused_before_anything_ticks(registry, tree_file) -> None:
    from pegbt.core.diagnostics import InputError

    mine = registry.with_skills(NeedsArmAndWrist)
    body = "sequence:\n  - skill: NeedsArmAndWrist\n  - skill: Succeed\n  - skill: NeedsArmAndWrist"
    path = tree_file(body)
    tree = load_tree(path, registry=mine)
    with pytest.raises(InputError) as refused:
        run_episode(tree, CLOCK, 0)
    wanted = "NeedsArmAndWrist needs a Cartesian arm and a wrist force/torque sensor, but cell 'clock' has none of them"
    assert [str(d) for d in refused.value.diagnostics] == [f"{path}:5:7: {wanted}", f"{path}:7:7: {wanted}"]
    with pytest.raises(InputError, match=r"but cell 'arm_only' lacks a wrist force/torque sensor$"):
        run_episode(tree, ArmOnly(), 0)
    # a leaf a stand-in replaces (itself or with an ancestor) needs nothing
    stood_in = run_episode(tree, CLOCK, 0, (("/t", StandIn.succeed()),))
    assert_status(stood_in, "SUCCESS")
    assert [n.path for n, missing in tree.unmet_needs({"arm"})] == ["/t/NeedsArmAndWrist", "/t/NeedsArmAndWrist#2"]
    assert tree.unmet_needs({"arm", "wrist"}) == []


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
    assert results[1].tree_status == "INVALID"


class Boom(Skill):
    """Test leaf: raises from the method `where` names, as a leaf with a bug would."""

    params = {"where": Field(str, default="update", choices=("initialise", "update", "terminate"))}

    def initialise(self) -> None:
        if self.args["where"] == "initialise":
            raise ZeroDivisionError("bad gain")

    def update(self) -> Status:
        if self.args["where"] == "update":
            self.read("contact_height")  # not declared in `reads`: refused
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if self.args["where"] == "terminate" and new_status == Status.INVALID:
            raise RuntimeError("stuck")


def test_an_exception_in_a_leaf_names_the_node_and_where_its_file_wrote_it(registry, tree_file, terminated) -> None:
    mine = registry.with_skills(Boom)
    part = Path(tree_file("sequence:\n  - skill: Succeed\n  - skill: Boom\n    with: {where: update}", name="part"))
    main = tree_file("parallel:\n  - skill: Probe\n  - include: part.yaml")
    tree = load_tree(main, registry=mine)
    result = run_episode(tree, CLOCK, 0)
    assert_status(result, "FAILURE")
    undeclared = "UndeclaredEntry: Boom reads 'contact_height' without declaring it in `reads`"
    assert result.reason == f"error in /t/part/Boom ({part}:6:7): {undeclared}"
    assert ("/t/Probe", "INVALID") in terminated  # the tree was still stopped
    assert result.tree_status == "RUNNING"

    initialise = run_episode(
        load_tree(tree_file("skill: Boom\nwith: {where: initialise}", name="i"), registry=mine), CLOCK, 0
    )
    assert initialise.reason.startswith("error in /i (") and initialise.reason.endswith(
        "): ZeroDivisionError: bad gain"
    )
    # a terminate() that raises while a parent stops the leaf, inside the tick
    body = "parallel:\n  - skill: Boom\n    with: {where: terminate}\n  - skill: Fail\npolicy: one"
    stopped = run_episode(load_tree(tree_file(body, name="s"), registry=mine), CLOCK, 0)
    assert stopped.reason.startswith("error in /s/Boom (") and stopped.reason.endswith("): RuntimeError: stuck")


def test_an_exception_outside_every_node_is_still_an_error(tree_file, monkeypatch) -> None:
    from pegbt.trees.engine.clock import ClockEpisode

    def broken(self) -> None:
        raise OSError("the cell went away")

    monkeypatch.setattr(ClockEpisode, "advance", broken)
    result = run_episode(load_tree(tree_file("skill: Wait\nwith: {duration: 1}")), CLOCK, 0)
    assert (result.status, result.reason) == ("FAILURE", "error: OSError: the cell went away")


def test_a_guard_forgets_its_condition_state_when_the_guarded_node_restarts(run, registry, tree_file) -> None:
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
    tree = load_tree(tree_file(body), registry=registry.with_skills(CountsTicks))
    result = run_episode(tree, CLOCK, 0)
    assert_status(result, "FAILURE")
    assert result.reason == "/t: probe told to fail"


# -- observers ---------------------------------------------------------------------------------


class Log(Observer):
    """Every hook call, in order, with what it was given."""

    def __init__(self) -> None:
        self.calls: list[tuple] = []

    def episode_started(self, run: Run) -> None:
        self.calls.append(("started", run.seed, run.ctx.clock.time, type(run.episode.task).__name__))

    def node_ticked(self, node, path: str, status: Status, now: float, reason: str) -> None:
        self.calls.append(("ticked", path, status.name, now))

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        self.calls.append(("changed", path, old.name, new.name, now, reason))

    def tick_ended(self, now: float) -> None:
        self.calls.append(("tick", now))

    def advanced(self, run: Run) -> None:
        self.calls.append(("advanced", run.ctx.clock.time))

    def episode_ended(self, run: Run, result: EpisodeResult) -> None:
        self.calls.append(("ended", result.status, result.tree_status))


def test_an_observer_sees_every_hook_in_order(run, tree_file) -> None:
    log = Log()
    body = (
        "sequence:\n  - skill: Probe\n    name: work\n    with: {ticks: 1}\n  - skill: Fail\n    with: {reason: stop}"
    )
    run(tree_file(body), observers=[log])
    t = 0.008
    assert log.calls == [
        ("started", 0, 0.0, "ClockTask"),
        ("ticked", "/t/work", "RUNNING", 0.0),
        ("changed", "/t/work", "INVALID", "RUNNING", 0.0, ""),
        ("ticked", "/t", "RUNNING", 0.0),
        ("changed", "/t", "INVALID", "RUNNING", 0.0, ""),
        ("tick", 0.0),
        ("advanced", t),
        ("ticked", "/t/work", "SUCCESS", t),
        ("changed", "/t/work", "RUNNING", "SUCCESS", t, ""),
        ("ticked", "/t/Fail", "FAILURE", t),
        ("changed", "/t/Fail", "INVALID", "FAILURE", t, "stop"),
        ("ticked", "/t", "FAILURE", t),
        ("changed", "/t", "RUNNING", "FAILURE", t, "/t/Fail: stop"),
        ("tick", t),
        ("ended", "FAILURE", "FAILURE"),
    ]


def test_an_observer_hears_of_a_node_its_parent_stopped_without_a_tick(run, tree_file) -> None:
    log = Log()
    cell = ClockCell({"time_limit": "16 ms"})
    run(tree_file("sequence:\n  - skill: Probe\n    name: forever"), cell, observers=[log])
    assert ("changed", "/t/forever", "RUNNING", "INVALID", 0.016, "") in log.calls
    assert log.calls[-2:] == [("tick", 0.016), ("ended", "FAILURE", "RUNNING")]


def test_observers_that_override_no_hook_cost_nothing_per_tick(run, tree_file) -> None:
    class Counts(Observer):
        ends = 0

        def episode_ended(self, run: Run, result: EpisodeResult) -> None:
            self.ends += 1

    quiet = Counts()
    assert hooks([quiet], "node_ticked") == [] and len(hooks([quiet], "episode_ended")) == 1
    run(tree_file("skill: Succeed"), observers=[quiet])
    assert quiet.ends == 1


# -- a cell with capabilities and a task of its own (no physics) ------------------------------


class _Wrist:
    """A wrist whose force grows with time: |f| = 5 t N."""

    filtering = None

    def __init__(self, clock) -> None:
        self.clock = clock

    @property
    def sampled_at(self) -> float:
        return self.clock.time

    def wrench(self) -> np.ndarray:
        t = self.clock.time
        return np.array([3.0 * t, 4.0 * t, 0.0, 0.0, 0.0, 0.1])

    def zero(self) -> None:
        pass


class _Arm:
    def __init__(self, clock) -> None:
        self.clock = clock

    def tcp_pose(self) -> Pose:
        return Pose(np.array([0.0, 0.0, self.clock.time]), np.array([1.0, 0.0, 0.0, 0.0]))


class _Task:
    """Stops the episode at `stop_at` s; judges the tree's success a failure when `doubt`."""

    def __init__(self, clock, stop_at: float, doubt: bool) -> None:
        self.clock, self.stop_at, self.doubt = clock, stop_at, doubt

    def should_terminate_episode(self) -> str | None:
        return "toy: safety stop" if self.clock.time >= self.stop_at - 1e-9 else None

    def judge(self, tree_status: str) -> Verdict:
        if tree_status == "SUCCESS" and self.doubt:
            return Verdict(False, "task: not inserted")
        return Verdict(tree_status == "SUCCESS")

    def metrics(self) -> dict:
        return {"depth": 2.0 * self.clock.time}


class ToyCell(ClockCell):
    name = "toy"
    capabilities = frozenset({"arm", "wrist"})

    def __init__(self, stop_at: float = 1e9, doubt: bool = False) -> None:
        super().__init__()
        self.stop_at, self.doubt = stop_at, doubt

    def episode(self, seed: int):
        episode = super().episode(seed)
        episode.capabilities = {"arm": _Arm(episode.clock), "wrist": _Wrist(episode.clock)}
        episode.task = _Task(episode.clock, self.stop_at, self.doubt)
        return episode


def test_the_task_judges_the_episode_and_the_tree_status_is_kept(run, tree_file) -> None:
    path = tree_file("skill: Wait\nwith: {duration: 0.024}")
    believed = run(path, ToyCell())
    assert (believed.status, believed.tree_status, believed.reason) == ("SUCCESS", "SUCCESS", "")
    doubted = run(path, ToyCell(doubt=True))
    assert (doubted.status, doubted.tree_status, doubted.reason) == ("FAILURE", "SUCCESS", "task: not inserted")
    assert doubted.to_json()["tree_status"] == "SUCCESS"
    failed = run(tree_file("skill: Fail\nwith: {reason: nope}", name="f"), ToyCell(doubt=True))
    assert (failed.tree_status, failed.reason) == ("FAILURE", "/f: nope")  # the tree's reason, not the task's


def test_the_task_ends_the_episode_and_running_leaves_terminate(run, tree_file, terminated) -> None:
    result = run(tree_file("skill: Probe"), ToyCell(stop_at=0.04))
    assert (result.status, result.tree_status, result.reason) == ("FAILURE", "RUNNING", "toy: safety stop")
    assert result.sim_time_s == pytest.approx(0.04)
    assert terminated == [("/t", "INVALID")]


def test_peak_force_and_trace_samples_come_from_the_capabilities_and_the_task(run, tree_file) -> None:
    result = run(tree_file("skill: Wait\nwith: {duration: 0.016}"), ToyCell(), trace=True)
    assert result.peak_force_n == pytest.approx(5 * 0.016)  # read after each control period
    samples = [r for r in result.trace if r["type"] == "sample"]
    assert [s["t"] for s in samples] == pytest.approx([0.0, 0.008, 0.016])
    assert samples[1] == {
        "seed": 0,
        "type": "sample",
        "t": pytest.approx(0.008),
        "wrench": pytest.approx([0.024, 0.032, 0.0, 0.0, 0.0, 0.1]),
        "tcp": pytest.approx([0.0, 0.0, 0.008]),
        "depth": pytest.approx(0.016),
    }
    statuses = [r for r in result.trace if r["type"] == "status"]
    assert [(r["old"], r["new"]) for r in statuses] == [("INVALID", "RUNNING"), ("RUNNING", "SUCCESS")]
    clock = run(tree_file("skill: Succeed", name="c"), trace=True)
    assert clock.peak_force_n is None and all(r["type"] == "status" for r in clock.trace)


def test_models_reach_the_leaves_as_context_models(run, registry, tree_file) -> None:
    class UsesModel(Skill):
        def update(self) -> Status:
            return Status.SUCCESS if self.ctx.models.get("classifier") == "oracle" else self.fail("no model")

    tree = load_tree(tree_file("skill: UsesModel"), registry=registry.with_skills(UsesModel))
    assert_status(run_episode(tree, CLOCK, 0, models={"classifier": "oracle"}), "SUCCESS")
    assert_status(run_episode(tree, CLOCK, 0), "FAILURE")


def test_an_observer_that_raises_fails_its_episode_only(run, tree_file) -> None:
    class Broken(Observer):
        def __init__(self, hook: str) -> None:
            setattr(self, hook, self.boom)  # an instance attribute is no override: not called

        def boom(self, *args: object) -> None:
            raise RuntimeError("observer bug")

    class RaisesAtTheEnd(Observer):
        def episode_ended(self, run: Run, result: EpisodeResult) -> None:
            raise RuntimeError("observer bug")

    class RaisesPerTick(Observer):
        def tick_ended(self, now: float) -> None:
            raise RuntimeError("observer bug")

    path = tree_file("skill: Succeed")
    assert_status(run(path, observers=[Broken("tick_ended")]), "SUCCESS")
    for observer in (RaisesAtTheEnd(), RaisesPerTick()):
        result = run(path, observers=[observer])
        assert (result.status, result.reason) == ("FAILURE", "error: RuntimeError: observer bug")


class WritesAside(Skill):
    """Test leaf: declares `done` and writes `other` as well."""

    writes = ("done",)

    def update(self) -> Status:
        self.write("done", True)
        self.write("other", 1)
        return Status.SUCCESS


def test_a_leaf_writing_an_entry_it_did_not_declare_fails_its_episode(registry, tree_file) -> None:
    tree = load_tree(tree_file("skill: WritesAside", name="w"), registry=registry.with_skills(WritesAside))
    result = run_episode(tree, CLOCK, 0)
    assert_status(result, "FAILURE")
    assert result.reason.endswith("UndeclaredEntry: WritesAside writes 'other' without declaring it in `writes`")


def test_assert_visited_counts_every_start_so_a_retry_can_be_asserted(run, tree_file) -> None:
    """It counted only a node's first visit: a retry could not be asserted."""
    # the retry is on the sequence: each attempt starts the Probe inside it again
    retried = run(tree_file("sequence:\n  - skill: Probe\n    with: {ticks: 1, result: FAILURE}\nretry: 3"))
    assert_visited(retried, ["*/Probe", "*/Probe", "*/Probe"], counts={"*/Probe": 3})
    with pytest.raises(AssertionError, match=r"started 3 times, expected 2"):
        assert_visited(retried, [], counts={"*/Probe": 2})
    with pytest.raises(AssertionError, match="no node matching"):
        assert_visited(retried, ["*/Probe"] * 4)
