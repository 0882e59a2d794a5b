"""pytest plugin for tree-level tests (registered under `pytest11`, so installing pegbt enables it).

    def test_recovers(pegbt_run):
        result = pegbt_run("trees/my_tree.yaml", cell="clock", seed=3,
                           substitute={"*/Align": StandIn.fail(reason="stuck")})
        assert_status(result, "SUCCESS")
        assert_fallback_entered(result, "*/recover")

Substitution replaces every node whose path matches a glob by a scripted stand-in (like
BehaviorTree.CPP's substitution rules); the node's own modifiers (timeout, retry, guard, ...)
stay around the stand-in. A test's own leaves go into a registry of its own, never into a
global table: `pegbt_run(tree, registry=SkillRegistry.default().with_skills(MyLeaf))`.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import pytest

from pegbt.skills.base import Context
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.cell import Cell
from pegbt.trees.cells import open_cell
from pegbt.trees.loader import load_tree
from pegbt.trees.observers import Observer
from pegbt.trees.result import EpisodeResult
from pegbt.trees.runner import run_episode
from pegbt.trees.spec import NodeSpec
from pegbt.trees.standins import StandIn

__all__ = [
    "StandIn",
    "assert_fallback_entered",
    "assert_never_reached",
    "assert_status",
    "assert_visited",
    "pegbt_run",
]


_cells: dict[str, Cell] = {}


def run_tree(
    tree: str,
    cell: str | None = None,
    seed: int = 0,
    *,
    params: Mapping[str, Any] | None = None,
    cell_params: Mapping[str, Any] | None = None,
    substitute: Mapping[str, Callable[[NodeSpec, Context], Any]] | None = None,
    blackboard: Mapping[str, Any] | None = None,
    trace: bool = False,
    registry: SkillRegistry | None = None,
    observers: Sequence[Observer] = (),
    models: Mapping[str, Any] | None = None,
) -> EpisodeResult:
    """Load `tree` with `registry` (default: `SkillRegistry.default()`), run one episode on
    `cell` (default: the tree's own, else `clock`) and seed, with `observers` attached and
    `models` given to the leaves (see `pegbt.trees.runner.run_episode`)."""
    spec = load_tree(tree, params, blackboard, registry)
    reference = cell or spec.cell or "clock"
    key = repr((reference, sorted((cell_params or {}).items())))
    if key not in _cells:  # building a MuJoCo cell once per test session keeps the suite quick
        _cells[key] = open_cell(reference, cell_params)
    return run_episode(spec, _cells[key], seed, tuple((substitute or {}).items()), trace, blackboard, observers, models)


@pytest.fixture
def pegbt_run() -> Callable[..., EpisodeResult]:
    """Run a tree on a cell and seed and return the EpisodeResult (see `run_tree`)."""
    return run_tree


def _story(result: EpisodeResult) -> str:
    return f"status {result.status} ({result.reason or 'no reason'}); visited: {', '.join(result.visited())}"


def assert_status(result: EpisodeResult, status: str) -> None:
    assert result.status == status, f"expected {status}, got {_story(result)}"


def assert_visited(result: EpisodeResult, patterns: Sequence[str]) -> None:
    """Nodes matching each glob started, in this order (others may start in between)."""
    visited = result.visited()
    position = 0
    for pattern in patterns:
        while position < len(visited) and not fnmatch.fnmatchcase(visited[position], pattern):
            position += 1
        assert position < len(visited), (
            f"no node matching {pattern!r} started after the previous ones; {_story(result)}"
        )
        position += 1


def assert_fallback_entered(result: EpisodeResult, pattern: str) -> None:
    entered = [p for p in result.fallbacks_entered if fnmatch.fnmatchcase(p, pattern)]
    assert entered, f"no fallback branch matching {pattern!r} was entered; entered: {result.fallbacks_entered}"


def assert_never_reached(result: EpisodeResult, pattern: str) -> None:
    reached = result.visited(pattern)
    assert not reached, f"{reached} started, expected no node matching {pattern!r} to start"
