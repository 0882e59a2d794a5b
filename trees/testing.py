"""pytest plugin for tree-level tests (registered under `pytest11`, so installing pegbt enables it).

    def test_recovers(pegbt_run):
        result = pegbt_run("trees/my_tree.yaml", cell="clock", seed=3,
                           substitute={"*/Align": StandIn.fail(reason="stuck")})
        assert_status(result, "SUCCESS")
        assert_fallback_entered(result, "*/recover")

Substitution replaces every node whose path matches a glob by a scripted stand-in (like
BehaviorTree.CPP's substitution rules); the node's own modifiers (timeout, retry, guard, ...)
stay around the stand-in. A glob that matches no node is an error (`pegbt show --paths` lists
them), and the blackboard check runs again on the substituted tree: a stand-in writes only its
`writes`. A test's own leaves go into a registry of its own, never into a global table:
`pegbt_run(tree, registry=SkillRegistry.default().with_skills(MyLeaf))`.

Relative tree and cell file paths given to the `pegbt_run` fixture resolve against the test
file's folder (`pegbt:NAME` names a shipped tree); `params` and `cell_params` values are read as
`--param` and `--cell-param` read theirs (a string is YAML: `"3"` is 3, `"0.3 mm"` a quantity).

MuJoCo is bit-exact only within one release: a test that pins one seed's exact trajectory (a
stage count, a reason to the decimal) holds for the release it was recorded on. Mark it a
golden, naming that release; on any other the test is skipped, saying so:

    @pytest.mark.golden(mujoco="4.2.0")
    def test_seed_3_goes_in_on_its_first_try(pegbt_run): ...

What must hold on every release (a mechanism over a block of seeds) goes in a test of its own.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Callable, Mapping, MutableMapping, Sequence
from pathlib import Path
from typing import Any

import pytest

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.yamlnodes import load_value
from pegbt.skills.base import Context
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.engine.build import Substitutions
from pegbt.trees.engine.cell_contract import Cell, Episode
from pegbt.trees.engine.loader import SHIPPED, blackboard_problems, load_tree
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.engine.spec import NodeSpec, TreeSpec
from pegbt.trees.engine.standins import StandIn
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.runs.cell_choice import open_cell

__all__ = [
    "FinalBlackboard",
    "StandIn",
    "assert_fallback_entered",
    "assert_never_reached",
    "assert_status",
    "assert_visited",
    "pegbt_run",
]


_CELLS = pytest.StashKey[dict[str, Cell[Episode]]]()  # a test session's opened cells, on its config

GOLDEN = "golden"  # the marker: @pytest.mark.golden(mujoco="X.Y.Z")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        f"{GOLDEN}(mujoco): an exact trajectory recorded on this MuJoCo release (bit-exact only within one); "
        "skipped on any other",
    )


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Skip each golden recorded on another MuJoCo release than this one, with a reason that
    names both; a golden that names no release is a usage error."""
    goldens = [(item, marker) for item in items if (marker := item.get_closest_marker(GOLDEN)) is not None]
    if not goldens:
        return
    import mujoco  # only when there are goldens: the plug-in loads in every pytest session

    for item, marker in goldens:
        recorded = marker.kwargs.get("mujoco")
        if not isinstance(recorded, str) or marker.args or set(marker.kwargs) != {"mujoco"}:
            raise pytest.UsageError(
                f'{item.nodeid}: write @pytest.mark.{GOLDEN}(mujoco="X.Y.Z"), the release it holds for'
            )
        if recorded != mujoco.__version__:
            reason = f"golden for MuJoCo {recorded}, this is {mujoco.__version__}: bit-exact only within one release"
            item.add_marker(pytest.mark.skip(reason=reason))


class FinalBlackboard(Observer[Episode]):
    """The blackboard as the episode left it, in `values` (entry name -> value; a scoped key
    is named `<include path>/<key>`): `pegbt_run(tree, observers=[board])`."""

    def __init__(self) -> None:
        self.values: dict[str, Any] = {}

    def episode_ended(self, run: Run[Episode], result: EpisodeResult) -> None:
        self.values = dict(run.ctx.blackboard)


def run_tree(
    tree: str | Path,
    cell: str | None = None,
    seed: int = 0,
    *,
    folder: Path | None = None,
    params: Mapping[str, Any] | None = None,
    cell_params: Mapping[str, Any] | None = None,
    substitute: Mapping[str, Callable[[NodeSpec, Context], Any]] | None = None,
    blackboard: Mapping[str, Any] | None = None,
    trace: bool = False,
    registry: SkillRegistry | None = None,
    observers: Sequence[Observer[Any]] = (),  # the cell is named at run time: its episodes are not known here
    models: Mapping[str, Any] | None = None,
    stand_in_unserved: StandIn | None = None,
    cells: MutableMapping[str, Cell[Episode]] | None = None,
) -> EpisodeResult:
    """Load `tree` with `registry` (default: `SkillRegistry.default()`), run one episode on
    `cell` (default: the tree's own, else `clock`) and seed, with `observers` attached and
    `models` given to the leaves (see `pegbt.trees.engine.runner.run_episode`). Relative file paths
    resolve against `folder` (default: the working directory). Raises InputError for a bad tree
    or cell, a substitution glob that matches no node, or a blackboard key that nothing writes
    once the stand-ins are in. `stand_in_unserved` stands in for every leaf (a guard's condition
    too) that needs a capability the cell does not provide: a robot tree's logic on the clock
    cell in one word, `stand_in_unserved=StandIn.succeed()`. `cells` keeps the cells opened
    for later calls (`pegbt_run`: one per test session, so a MuJoCo cell is built once)."""
    spec = load_tree(_resolve(tree, folder), _as_options(params, "--param"), blackboard, registry)
    cell_values = _as_options(cell_params, "--cell-param")
    reference = _resolve(cell, folder) if cell is not None and _is_file(cell) else cell or spec.cell or "clock"
    key = repr((str(reference), sorted(cell_values.items())))
    opened = cells if cells is not None else {}
    if key not in opened:
        opened[key] = open_cell(str(reference), cell_values)
    run_cell = opened[key]
    substitutions = tuple((substitute or {}).items())
    if stand_in_unserved is not None:
        served = run_cell.capabilities
        unserved = [n.path for n in spec.root.walk() if n.leaf is not None and n.leaf.needed(n.params) - served]
        substitutions += tuple((path, stand_in_unserved) for path in unserved)
    _check_substitutions(spec, substitutions, set(blackboard or {}))
    return run_episode(spec, run_cell, seed, substitutions, trace, blackboard, observers, models)


def _is_file(reference: str) -> bool:
    return reference.endswith((".yaml", ".yml")) or "/" in reference


def _resolve(path: str | Path, folder: Path | None) -> str:
    text = str(path)
    if folder is None or text.startswith(SHIPPED) or Path(text).is_absolute():
        return text
    return str(folder / text)


def _as_options(values: Mapping[str, Any] | None, option: str) -> dict[str, Any]:
    """Values as the command line reads them: a string is YAML."""
    return {
        name: load_value(value, f"{option} {name}") if isinstance(value, str) else value
        for name, value in (values or {}).items()
    }


def _check_substitutions(tree: TreeSpec, substitutions: Substitutions, initialised: set[str]) -> None:
    paths = [node.path for node in tree.root.walk()]
    unmatched = [pattern for pattern, _ in substitutions if not any(fnmatch.fnmatchcase(p, pattern) for p in paths)]
    if unmatched:
        raise InputError(
            [
                Diagnostic(tree.file, 0, 0, f"substitute {pattern!r} matches no node (`pegbt show --paths` lists them)")
                for pattern in unmatched
            ]
        )
    # the outermost matched nodes are stood in for; nothing below them is built
    stood_in: dict[str, set[str]] = {}
    for path in paths:
        if any(path.startswith((done + "/", done + "@")) for done in stood_in):
            continue
        for pattern, factory in substitutions:
            if fnmatch.fnmatchcase(path, pattern):
                stood_in[path] = set(getattr(factory, "writes", {}))
                break
    problems = blackboard_problems(tree, initialised, stood_in)
    if problems:
        raise InputError(problems)


@pytest.fixture
def pegbt_run(request: pytest.FixtureRequest) -> Callable[..., EpisodeResult]:
    """Run a tree on a cell and seed and return the EpisodeResult (see `run_tree`); relative
    paths resolve against the test file's folder."""
    folder = Path(request.path).parent
    cells = request.config.stash.setdefault(_CELLS, {})  # building a MuJoCo cell once a session keeps the suite quick

    def run(*args: Any, **kwargs: Any) -> EpisodeResult:
        __tracebackhide__ = True  # a bad tree is the test's input: pytest shows the lines, not pegbt's frames
        try:
            return run_tree(*args, folder=folder, cells=cells, **kwargs)
        except InputError as exc:
            if not any(" needs " in d.message for d in exc.diagnostics):
                raise
            hint = "stand those leaves in: substitute={PATH: StandIn.succeed()}, or every one of them"
            way_out = Diagnostic("pegbt_run", 0, 0, f"{hint} with stand_in_unserved=StandIn.succeed()")
            raise InputError([*exc.diagnostics, way_out]) from None

    return run


def _story(result: EpisodeResult) -> str:
    return f"status {result.status} ({result.reason or 'no reason'}); visited: {', '.join(result.visited())}"


def assert_status(result: EpisodeResult, status: str) -> None:
    assert result.status == status, f"expected {status}, got {_story(result)}"


def assert_visited(result: EpisodeResult, patterns: Sequence[str], counts: Mapping[str, int] | None = None) -> None:
    """Nodes matching each glob started, in this order (others may start in between); a glob
    given twice must match two starts, so a retry can be asserted. `counts`: how many times the
    nodes matching each glob started, exactly (`{"*/Align": 2}`: one retry)."""
    visited = [stage.path for stage in result.stages]  # every start, in order, retries included
    for pattern, expected in (counts or {}).items():
        started = len(result.stages_of(pattern))
        assert started == expected, (
            f"nodes matching {pattern!r} started {started} times, expected {expected}; {_story(result)}"
        )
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
