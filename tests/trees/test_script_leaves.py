"""Script and ScriptCondition in trees on the clock cell: loops counting attempts, quantities in
SI, remapping, failures with reasons, syntax errors at file:line:col with exit code 2, and the
blackboard validator covering the keys a script reads."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from pegbt.core.diagnostics import InputError
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.cli.main import main
from pegbt.trees.engine.clock import ClockCell
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.testing import FinalBlackboard, assert_status


@pytest.fixture
def run(registry: SkillRegistry) -> Callable[[str], tuple[EpisodeResult, dict[str, Any]]]:
    """One episode of a tree file on the clock cell: its result and its final blackboard."""

    def run(path: str) -> tuple[EpisodeResult, dict[str, Any]]:
        board = FinalBlackboard()
        result = run_episode(load_tree(path, registry=registry), ClockCell(), seed=0, observers=[board])
        return result, board.values

    return run


def line_col(path: str, needle: str) -> str:
    """`line:col` of the first `needle` in the file at `path`."""
    text = Path(path).read_text(encoding="utf-8")
    index = text.index(needle)
    return f"{text.count(chr(10), 0, index) + 1}:{index - text.rfind(chr(10), 0, index)}"


def test_retry_counts_attempts_until_a_script_condition_holds(run, tree_file) -> None:
    path = tree_file(
        """
sequence:
  - skill: Script
    with: {code: "attempts += 1; done = attempts >= 3"}
  - condition: ScriptCondition
    with: {code: "attempts >= 3 && done"}
retry: 5
""",
        "blackboard: {attempts: 0, done: false}\n",
    )
    result, blackboard = run(path)
    assert_status(result, "SUCCESS")
    assert blackboard == {"attempts": 3, "done": True}


def test_retry_gives_up_with_the_conditions_reason(run, tree_file) -> None:
    path = tree_file(
        """
sequence:
  - skill: Script
    with: {code: "attempts += 1"}
  - condition: ScriptCondition
    with: {code: "attempts >= 3 && !done"}
    name: enough
retry: 2
""",
        "blackboard: {attempts: 0, done: false}\n",
    )
    result, blackboard = run(path)
    assert_status(result, "FAILURE")
    assert blackboard["attempts"] == 2
    assert result.reason == "/t/enough: `attempts >= 3 && !done` is false (attempts=2, done=false)"


def test_repeat_adds_quantities_in_si(run, tree_file) -> None:
    path = tree_file(
        """
sequence:
  - skill: Script
    with: {code: "travel := 0 mm"}
  - sequence:
      - skill: Script
        with: {code: "travel += 0.5 mm; pushed := force > 10 N"}
    repeat: 4
  - condition: ScriptCondition
    with: {code: "travel >= 2 mm && travel < 2.001 mm && pushed"}
""",
        "blackboard: {force: 12.5}\n",
    )
    result, blackboard = run(path)
    assert_status(result, "SUCCESS")
    assert blackboard["travel"] == pytest.approx(0.002)


def test_scripts_read_and_write_through_remap(run, tree_file) -> None:
    path = tree_file(
        """
sequence:
  - skill: Script
    with: {code: "count += 1; label := 'try ' + name"}
    remap: {count: tries, label: last_label}
  - condition: ScriptCondition
    with: {code: "tries == 1 && last_label == 'try spiral'"}
""",
        "blackboard: {tries: 0, name: spiral}\n",
    )
    result, blackboard = run(path)
    assert_status(result, "SUCCESS")
    assert "count" not in blackboard and blackboard["last_label"] == "try spiral"


def test_a_type_error_fails_the_leaf_with_its_reason(run, tree_file) -> None:
    path = tree_file('skill: Script\nwith: {code: "n := word + 1"}', "blackboard: {word: peg}\n")
    result, blackboard = run(path)
    assert_status(result, "FAILURE")
    assert result.reason == (
        "/t: script: '+' needs two numbers or two strings, got 'peg' (a string) and 1 (a number) in `word + 1`"
    )
    assert "n" not in blackboard


def test_a_condition_that_gives_no_boolean_fails(run, tree_file) -> None:
    path = tree_file('condition: ScriptCondition\nwith: {code: "mode"}', "blackboard: {mode: 3}\n")
    result, _ = run(path)
    assert_status(result, "FAILURE")
    assert result.reason == "/t: `mode` gives 3, not true or false"


def test_equals_changes_a_key_and_colon_equals_creates_one(run, tree_file) -> None:
    path = tree_file('skill: Script\nwith: {code: "ready := true; done = ready"}', "blackboard: {done: false}\n")
    result, blackboard = run(path)
    assert_status(result, "SUCCESS")
    assert blackboard == {"done": True, "ready": True}
    # as in BT.CPP, `=` on a key that is not there fails: a misspelt key is not created, and the
    # validator sees it before anything ticks (`=` reads the key it needs to exist)
    with pytest.raises(InputError, match="typo reads blackboard key 'dnoe', but nothing writes or initialises it"):
        run(tree_file('skill: Script\nwith: {code: "dnoe = true"}', name="typo"))


@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_syntax_error_is_reported_at_its_character_with_exit_code_2(command, tree_file, capsys) -> None:
    path = tree_file(
        """
sequence:
  - skill: Script
    with: {code: "attempts += 1; done = attempts >= 3 sec"}
  - condition: ScriptCondition
    with:
      code: |
        attempts >= 3 &&
          done = true
""",
        "blackboard: {attempts: 0, done: false}\n",
    )
    assert main([command, path]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"{path}:{line_col(path, 'sec')}: Script: code: unknown unit 'sec' in '3 sec' (did you mean 's'?)",
        f"{path}:{line_col(path, '= true')}: ScriptCondition: code: "
        "'=' assigns: a condition only compares (did you mean '=='?)",
    ]


def test_the_validator_catches_a_script_reading_a_key_nothing_writes(registry, tree_file) -> None:
    path = tree_file(
        """
sequence:
  - skill: Script
    with: {code: "limit := 3; attempts := 0"}
  - condition: ScriptCondition
    with: {code: "attempts < limit && speed > 5 mm/s"}
"""
    )
    with pytest.raises(InputError) as caught:
        load_tree(path, registry=registry)
    [diagnostic] = caught.value.diagnostics
    assert f"{diagnostic.line}:{diagnostic.col}" == line_col(path, "condition: ScriptCondition")
    assert "ScriptCondition reads blackboard key 'speed'" in diagnostic.message
