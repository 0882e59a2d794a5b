"""BehaviorTree.CPP 4 semantics, in the style of its gtests: each case is a small tree on the
clock cell (8 ms ticks) and asserts the status and the simulated time it ended at."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from pegbt.core.diagnostics import InputError
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.engine.clock import ClockCell
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.testing import FinalBlackboard, assert_never_reached, assert_status, assert_visited

TICK = 0.008


@pytest.fixture
def run(registry: SkillRegistry) -> Callable[..., EpisodeResult]:
    def run(path: str, time_limit: float = 60.0, **kwargs) -> EpisodeResult:
        cell = ClockCell({"time_limit": time_limit})
        return run_episode(load_tree(path, registry=registry), cell, seed=0, **kwargs)

    return run


def _final_board(registry: SkillRegistry, path: str) -> dict:
    """The blackboard the episode (on the clock cell, seed 0) left."""
    board = FinalBlackboard()
    run_episode(load_tree(path, registry=registry), ClockCell(), seed=0, observers=[board])
    return board.values


# -- loops -------------------------------------------------------------------------------------


def test_repeat_starts_the_next_cycle_in_the_same_tick(run, tree_file) -> None:
    result = run(tree_file("skill: Wait\nwith: {duration: 0.2 s}\nrepeat: 10"))
    assert_status(result, "SUCCESS")
    assert result.sim_time_s == pytest.approx(2.0)  # py_trees' Repeat ends at 2.072 s


def test_retry_starts_the_next_attempt_in_the_same_tick(run, tree_file, terminated) -> None:
    result = run(tree_file("skill: Probe\nwith: {ticks: 4, result: FAILURE}\nretry: 3"))
    assert_status(result, "FAILURE")
    assert result.sim_time_s == pytest.approx(3 * 4 * TICK)
    assert [s for s in terminated if s[1] == "FAILURE"] == [("/t", "FAILURE")] * 3


def test_a_retry_that_succeeds_stops_retrying(run, tree_file) -> None:
    result = run(
        tree_file(
            "sequence:\n"
            "  - skill: Script\n    with: {code: 'attempts += 1'}\n"
            "  - condition: ScriptCondition\n    with: {code: 'attempts >= 3'}\n"
            "retry: 10",
            header="blackboard: {attempts: 0}\n",
        )
    )
    assert_status(result, "SUCCESS")
    assert result.sim_time_s == 0.0  # three instant attempts, one tick


def test_forever_loops_run_until_stopped_one_instant_cycle_per_tick(run, tree_file) -> None:
    result = run(tree_file("skill: Succeed\nrepeat: -1"), time_limit=0.08)
    assert result.tree_status == "RUNNING"
    assert result.reason == "time limit 0.08 s reached"
    forever = run(tree_file("skill: Probe\nwith: {ticks: 2, result: FAILURE}\nretry: -1", name="f"), time_limit=0.1)
    assert forever.reason == "time limit 0.1 s reached"


def test_a_count_of_zero_is_an_error(tree_file, registry) -> None:
    with pytest.raises(InputError, match="repeat: 0 is not a count: write 1 or more, or -1 for forever"):
        load_tree(tree_file("skill: Succeed\nrepeat: 0"), registry=registry)


def test_keep_running_until_failure_restarts_on_the_next_tick(run, tree_file) -> None:
    result = run(tree_file("skill: Probe\nwith: {ticks: 1}\nkeep_running_until_failure: true"), time_limit=0.2)
    assert result.tree_status == "RUNNING"
    failing = run(tree_file("skill: Probe\nwith: {ticks: 1, result: FAILURE}\nkeep_running_until_failure: true"))
    assert_status(failing, "FAILURE")
    assert failing.sim_time_s == pytest.approx(TICK)


# -- decorators --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("child", "forced", "status"), [("Fail", "success", "SUCCESS"), ("Succeed", "failure", "FAILURE")]
)
def test_force_replaces_the_outcome(run, tree_file, child, forced, status) -> None:
    assert_status(run(tree_file(f"skill: {child}\nforce: {forced}")), status)


def test_delay_ticks_the_child_once_the_time_is_up(run, tree_file) -> None:
    result = run(tree_file("skill: Probe\nwith: {ticks: 0}\ndelay: 0.1 s"))
    assert_status(result, "SUCCESS")
    assert result.sim_time_s == pytest.approx(0.104)  # the first tick at or after 0.1 s
    stages = {s.path: s for s in result.stages}
    assert stages["/t"].start_s == 0.0


def test_run_once_is_skipped_after_its_first_run(registry, tree_file) -> None:
    board = _final_board(
        registry,
        tree_file(
            "sequence:\n"
            "  - skill: Script\n    with: {code: 'runs += 1'}\n    run_once: true\n"
            "  - skill: Script\n    with: {code: 'loops += 1'}\n"
            "repeat: 5",
            header="blackboard: {runs: 0, loops: 0}\n",
        ),
    )
    assert board["runs"] == 1 and board["loops"] == 5


# -- preconditions and SKIPPED -----------------------------------------------------------------


def test_skip_if_skips_the_node_and_a_sequence_steps_over_it(run, tree_file, terminated) -> None:
    result = run(
        tree_file(
            "sequence:\n"
            "  - skill: Probe\n    name: skipped\n"
            "    skip_if: {condition: CheckBlackboard, with: {key: f, equals: 1}}\n"
            "  - skill: Probe\n    name: runs\n    with: {ticks: 2}\n",
            header="blackboard: {f: 1}\n",
        )
    )
    assert_status(result, "SUCCESS")
    assert result.sim_time_s == pytest.approx(2 * TICK)
    assert_never_reached(result, "/t/skipped")
    assert ("/t/skipped", "SUCCESS") not in terminated


def test_a_skip_if_that_does_not_hold_runs_the_node(run, tree_file) -> None:
    result = run(
        tree_file(
            "skill: Probe\nwith: {ticks: 1}\nskip_if: {condition: CheckBlackboard, with: {key: f, equals: 1}}",
            header="blackboard: {f: 0}\n",
        )
    )
    assert_status(result, "SUCCESS")
    assert result.sim_time_s == pytest.approx(TICK)


def test_a_fallback_steps_over_a_skipped_child(run, tree_file) -> None:
    result = run(
        tree_file(
            "fallback:\n"
            "  - skill: Succeed\n    skip_if: {condition: CheckBlackboard, with: {key: f, equals: 1}}\n"
            "  - skill: Fail\n    name: second\n",
            header="blackboard: {f: 1}\n",
        )
    )
    assert_status(result, "FAILURE")  # the skipped first child counts neither way
    assert_visited(result, ["/t/second"])


def test_a_root_whose_children_are_all_skipped_reports_skipped(run, tree_file) -> None:
    skip = "skip_if: {condition: CheckBlackboard, with: {key: f, equals: 1}}"
    result = run(
        tree_file(
            f"sequence:\n  - skill: Fail\n    {skip}\n  - skill: Wait\n    with: {{duration: 1 s}}\n    {skip}\n",
            header="blackboard: {f: 1}\n",
        )
    )
    assert result.status == "SKIPPED" and result.tree_status == "SKIPPED"
    assert result.reason == "the root was skipped"
    assert result.sim_time_s == 0.0


def test_success_if_and_failure_if_decide_without_starting_the_node(run, tree_file) -> None:
    holds = "{condition: CheckBlackboard, with: {key: f, equals: 1}}"
    header = "blackboard: {f: 1}\n"
    succeeded = run(tree_file(f"skill: Fail\nsuccess_if: {holds}", header=header))
    assert_status(succeeded, "SUCCESS")
    failed = run(tree_file(f"skill: Succeed\nfailure_if: {holds}", header=header, name="f"))
    assert_status(failed, "FAILURE")
    assert failed.reason == "/f: failure_if 'CheckBlackboard' held"


def test_preconditions_are_checked_only_when_the_node_starts(run, tree_file) -> None:
    # the flag turns true while Probe runs: success_if does not interrupt it
    result = run(
        tree_file(
            "parallel:\n"
            "  - skill: Probe\n    with: {ticks: 5, result: FAILURE}\n"
            "    success_if: {condition: CheckBlackboard, with: {key: f, equals: 1}}\n"
            "  - skill: SetBlackboard\n    with: {key: f, value: 1}\n",
            header="blackboard: {f: 0}\n",
        )
    )
    assert_status(result, "FAILURE")
    assert result.sim_time_s == pytest.approx(5 * TICK)


# -- parallel ----------------------------------------------------------------------------------


def test_parallel_decides_after_each_child(run, tree_file, terminated) -> None:
    result = run(tree_file("parallel:\n  - skill: Fail\n  - skill: Probe\n    name: motion\n"))
    assert_status(result, "FAILURE")
    assert_never_reached(result, "/t/motion")  # a motion behind a failed check never starts
    assert terminated == []


@pytest.mark.parametrize(
    ("counts", "status", "ticks"),
    [
        ("success_count: 2", "SUCCESS", 2),  # the two quickest of three
        ("success_count: -1", "SUCCESS", 3),  # all
        ("success_count: 1\nfailure_count: -1", "SUCCESS", 1),
        ("failure_count: 2", "SUCCESS", 3),
    ],
)
def test_parallel_thresholds(run, tree_file, counts, status, ticks) -> None:
    children = "".join(f"  - skill: Probe\n    name: p{n}\n    with: {{ticks: {n}}}\n" for n in (1, 2, 3))
    result = run(tree_file(f"parallel:\n{children}{counts}"))
    assert_status(result, status)
    assert result.sim_time_s == pytest.approx(ticks * TICK)


def test_parallel_fails_once_success_cannot_be_reached(run, tree_file) -> None:
    children = "  - skill: Fail\n  - skill: Probe\n    with: {ticks: 3}\n  - skill: Probe\n    with: {ticks: 3}\n"
    result = run(tree_file(f"parallel:\n{children}success_count: 3\nfailure_count: 2"))
    assert_status(result, "FAILURE")
    assert result.sim_time_s == 0.0


def test_parallel_counts_must_fit_the_children(tree_file, registry) -> None:
    with pytest.raises(InputError, match="success_count 4 does not fit a parallel of 2 children"):
        load_tree(tree_file("parallel:\n  - skill: Succeed\n  - skill: Succeed\nsuccess_count: 4"), registry=registry)
    with pytest.raises(InputError, match="'success_count' applies to parallel nodes only"):
        load_tree(tree_file("sequence:\n  - skill: Succeed\nsuccess_count: 1", name="s"), registry=registry)


# -- branches ----------------------------------------------------------------------------------


@pytest.mark.parametrize(("flag", "status", "end"), [(1, "SUCCESS", 2 * TICK), (0, "FAILURE", 0.0)])
def test_if_then_else(run, tree_file, flag, status, end) -> None:
    result = run(
        tree_file(
            "if_then_else:\n"
            "  - condition: CheckBlackboard\n    with: {key: f, equals: 1}\n"
            "  - skill: Probe\n    with: {ticks: 2}\n"
            "  - skill: Fail\n",
            header=f"blackboard: {{f: {flag}}}\n",
        )
    )
    assert_status(result, status)
    assert result.sim_time_s == pytest.approx(end)


def test_if_then_without_else_fails_when_the_condition_fails(run, tree_file) -> None:
    result = run(
        tree_file(
            "if_then_else:\n  - condition: CheckBlackboard\n    with: {key: f, equals: 1}\n  - skill: Succeed\n",
            header="blackboard: {f: 0}\n",
        )
    )
    assert_status(result, "FAILURE")


def test_while_do_else_halts_do_when_the_condition_turns_false(run, tree_file, terminated) -> None:
    result = run(
        tree_file(
            "parallel:\n"
            "  - while_do_else:\n"
            "      - condition: CheckBlackboard\n        with: {key: f, equals: 0}\n"
            "      - skill: Probe\n        name: do\n"
            "      - skill: Probe\n        name: else\n        with: {ticks: 2}\n"
            "  - skill: SetBlackboard\n    with: {key: f, value: 1}\n    delay: 40 ms\n",
            header="blackboard: {f: 0}\n",
        )
    )
    assert_status(result, "SUCCESS")
    assert ("/t/while_do_else/do", "INVALID") in terminated
    # f turns 1 in the tick at 40 ms, after the condition: the next tick halts `do`, starts `else`
    assert result.sim_time_s == pytest.approx(0.04 + 3 * TICK)


def test_branch_kinds_take_two_or_three_children(tree_file, registry) -> None:
    with pytest.raises(InputError, match=r"'if_then_else' takes 2 or 3 children \(condition, then, else\), got 1"):
        load_tree(tree_file("if_then_else:\n  - skill: Succeed"), registry=registry)


def _switch(default: bool = True) -> str:
    tree = (
        "switch:\n  key: mode\n  cases:\n"
        "    search: {skill: Probe, name: search, with: {ticks: 1}}\n"
        "    '2': {skill: Probe, name: two, with: {ticks: 2}}\n"
    )
    return tree + ("  default: {skill: Fail, name: other}\n" if default else "")


@pytest.mark.parametrize(
    ("mode", "status", "visited"),
    [
        ("search", "SUCCESS", "/t/search"),
        (2, "SUCCESS", "/t/two"),
        (2.0, "SUCCESS", "/t/two"),
        ("x", "FAILURE", "/t/other"),
    ],
)
def test_switch_picks_the_case_by_value(run, tree_file, mode, status, visited) -> None:
    result = run(tree_file(_switch(), header=f"blackboard: {{mode: {mode!r}}}\n".replace("'", '"')))
    assert_status(result, status)
    assert_visited(result, [visited])


def test_switch_without_a_match_or_default_fails_with_a_reason(run, tree_file) -> None:
    result = run(tree_file(_switch(default=False), header='blackboard: {mode: "y"}\n'))
    assert_status(result, "FAILURE")
    assert result.reason == "/t: no case of switch 'mode' matches 'y' and there is no default"


def test_switch_key_must_be_written(tree_file, registry) -> None:
    with pytest.raises(InputError, match="reads blackboard key 'mode', but nothing writes or initialises it"):
        load_tree(tree_file(_switch()), registry=registry)


# -- subtrees: remap and blackboard scopes -----------------------------------------------------


def _write(folder: Path, name: str, text: str) -> str:
    path = folder / name
    path.write_text(text)
    return str(path)


def test_remaps_compose_through_an_include(registry, tmp_path) -> None:
    _write(
        tmp_path,
        "inner.yaml",
        "pegbt: 1\nname: inner\nroot:\n  skill: SetBlackboard\n  with: {key: a, value: 7}\n  remap: {a: b}\n",
    )
    outer = _write(tmp_path, "outer.yaml", "pegbt: 1\nname: outer\nroot:\n  include: inner.yaml\n  remap: {b: c}\n")
    board = _final_board(registry, outer)
    assert board.get("c") == 7 and "b" not in board and "a" not in board


def test_an_included_tree_has_its_own_blackboard(registry, tmp_path) -> None:
    _write(
        tmp_path,
        "part.yaml",
        "pegbt: 1\nname: part\nblackboard: {count: 10}\nroot:\n"
        "  sequence:\n    - skill: Script\n      with: {code: 'count += 1; result := count'}\n",
    )
    tree = _write(
        tmp_path,
        "main.yaml",
        "pegbt: 1\nname: main\nblackboard: {count: 0}\nroot:\n  sequence:\n"
        "    - include: part.yaml\n      name: first\n      remap: {result: first_result}\n"
        "    - include: part.yaml\n      name: second\n      remap: {result: second_result}\n"
        "    - skill: Script\n      with: {code: 'count += 1'}\n",
    )
    board = _final_board(registry, tree)
    assert board["count"] == 1  # the parent's own, untouched by the subtrees
    assert board["first_result"] == 11 and board["second_result"] == 11  # each subtree its own count
    assert board["/main/first/count"] == 11


def test_share_blackboard_lets_every_key_cross(registry, tmp_path) -> None:
    _write(
        tmp_path, "part.yaml", "pegbt: 1\nname: part\nroot:\n  skill: SetBlackboard\n  with: {key: done, value: true}\n"
    )
    tree = _write(
        tmp_path,
        "main.yaml",
        "pegbt: 1\nname: main\nroot:\n  sequence:\n    - include: part.yaml\n      share_blackboard: true\n"
        "    - condition: CheckBlackboard\n      with: {key: done, equals: true}\n",
    )
    assert _final_board(registry, tree)["done"] is True
    assert_status(run_episode(load_tree(tree, registry=registry), ClockCell(), 0), "SUCCESS")


def test_the_validator_follows_the_scopes(registry, tmp_path) -> None:
    _write(
        tmp_path, "part.yaml", "pegbt: 1\nname: part\nroot:\n  skill: SetBlackboard\n  with: {key: done, value: true}\n"
    )
    tree = _write(
        tmp_path,
        "main.yaml",
        "pegbt: 1\nname: main\nroot:\n  sequence:\n    - include: part.yaml\n"
        "    - condition: CheckBlackboard\n      with: {key: done, equals: true}\n",
    )
    with pytest.raises(InputError, match="CheckBlackboard reads blackboard key 'done', but nothing writes"):
        load_tree(tree, registry=registry)
    reader = _write(
        tmp_path,
        "reader.yaml",
        "pegbt: 1\nname: reader\nroot:\n  condition: CheckBlackboard\n  with: {key: ready, equals: true}\n",
    )
    main = _write(
        tmp_path, "main2.yaml", f"pegbt: 1\nname: m\nblackboard: {{ready: true}}\nroot:\n  include: {reader}\n"
    )
    with pytest.raises(InputError, match=r"reads blackboard key 'ready' \(in the blackboard scope of /m\)"):
        load_tree(main, registry=registry)


def test_a_guard_written_on_an_include_reads_the_including_scope(run, tmp_path) -> None:
    _write(tmp_path, "part.yaml", "pegbt: 1\nname: part\nroot:\n  skill: Wait\n  with: {duration: 1 s}\n")
    tree = _write(
        tmp_path,
        "main.yaml",
        "pegbt: 1\nname: main\nblackboard: {go: true}\nroot:\n  include: part.yaml\n"
        "  guard: {condition: CheckBlackboard, with: {key: go, equals: true}}\n",
    )
    assert_status(run(tree), "SUCCESS")


def test_validate_warns_on_a_reactive_node_with_two_children_that_can_run(tree_file, capsys) -> None:
    from pegbt.trees.cli.main import main

    two = tree_file(
        "reactive_sequence:\n  - skill: Wait\n    with: {duration: 1 s}\n  - skill: Wait\n    with: {duration: 2 s}\n"
    )
    assert main(["validate", two]) == 0  # a warning, not an error
    err = capsys.readouterr().err
    assert "t.yaml:4:3: warning: reactive_sequence /t has 2 children that can stay RUNNING (/t/Wait, /t/Wait#2)" in err
    one = tree_file(
        "reactive_fallback:\n  - condition: CheckBlackboard\n    with: {key: f, equals: 1}\n"
        "  - skill: Succeed\n  - skill: Wait\n    with: {duration: 1 s}\n",
        header="blackboard: {f: 0}\n",
        name="one",
    )
    assert main(["validate", one]) == 0
    assert "warning" not in capsys.readouterr().err


def test_validate_warns_when_a_default_read_misses_a_key_another_scope_writes(tmp_path, capsys) -> None:
    from pegbt.trees.cli.main import main

    _write(tmp_path, "turn.yaml", "pegbt: 1\nname: turn\nroot:\n  skill: TurnToKey\n")
    tree = _write(
        tmp_path,
        "main.yaml",
        "pegbt: 1\nname: main\nroot:\n  sequence:\n    - include: turn.yaml\n"
        "    - condition: AxialErrorBelow\n      with: {max_axial_error: 15 deg}\n",
    )
    assert main(["validate", tree]) == 0
    assert (
        "main.yaml:6:7: warning: AxialErrorBelow reads 'slot_offset' with its default, but only other blackboard "
        "scopes write it (/main/turn/slot_offset); a `remap: {slot_offset: slot_offset}` on their include"
    ) in capsys.readouterr().err
