"""Turn a validated NodeSpec into py_trees behaviours for one episode.

Composites and decorators are pegbt's own, on py_trees' Behaviour, with BehaviorTree.CPP 4's
semantics (pegbt.trees.engine.composites, pegbt.trees.engine.decorators).
Every behaviour carries `pegbt_path` (the node's path on its outermost wrapper, None inside),
`pegbt_branch` (True on a fallback child after the first), which the runner reads each tick,
and `pegbt_node` (the NodeSpec it was built from, on the node and on each of its wrappers), which
the runner reads only when something raised, to name the node and where the file wrote it."""

from __future__ import annotations

import fnmatch
from collections.abc import Callable, Sequence

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.skills.base import Context
from pegbt.trees.engine import composites, decorators
from pegbt.trees.engine.spec import Modifier, NodeSpec

StandInFactory = Callable[[NodeSpec, Context], Behaviour]
"""Builds a replacement for a node matched by a substitution rule (see pegbt.trees.engine.standins)."""

Substitutions = Sequence[tuple[str, StandInFactory]]


def _mark(behaviour: Behaviour, spec: NodeSpec, path: str | None) -> Behaviour:
    behaviour.pegbt_path = path  # type: ignore[attr-defined]
    behaviour.pegbt_node = spec  # type: ignore[attr-defined]
    behaviour.pegbt_branch = False  # type: ignore[attr-defined]  # a parent fallback sets it afterwards
    return behaviour


def substituted(path: str, substitutions: Substitutions) -> bool:
    """The node at `path` is replaced by a stand-in, itself or with an ancestor."""
    ancestors = [path[:i] for i, char in enumerate(path) if char == "/" and i > 0] + [path]
    return any(fnmatch.fnmatchcase(p, pattern) for p in ancestors for pattern, _ in substitutions)


def _core(spec: NodeSpec, ctx: Context, substitutions: Substitutions) -> Behaviour:
    for pattern, factory in substitutions:
        if fnmatch.fnmatchcase(spec.path, pattern):
            return factory(spec, ctx)
    if spec.leaf is not None:
        return spec.leaf(spec.name, spec.params, ctx, spec.path, spec.key_map)
    children = [build(child, ctx, substitutions) for child in spec.children]
    kind = spec.kind
    if kind in ("fallback", "reactive_fallback"):
        for child in children[1:]:
            child.pegbt_branch = True  # type: ignore[attr-defined]
        return composites.Fallback(spec.name, children, reactive=kind == "reactive_fallback")
    if kind in ("sequence", "reactive_sequence"):
        return composites.Sequence(spec.name, children, reactive=kind == "reactive_sequence")
    if kind == "parallel":
        return composites.Parallel(spec.name, children, spec.success_count, spec.failure_count)
    if kind == "if_then_else":
        return composites.IfThenElse(spec.name, children)
    if kind == "while_do_else":
        return composites.WhileDoElse(spec.name, children)
    return composites.Switch(
        spec.name, children, spec.switch_key, spec.cases, spec.key_map, ctx.blackboard, ctx.report_failure, spec.path
    )


def _decorate(behaviour: Behaviour, modifier: Modifier, spec: NodeSpec, ctx: Context, subs: Substitutions) -> Behaviour:
    name, kind, value = f"{spec.name}@{modifier.kind}", modifier.kind, modifier.value
    if kind == "guard":
        return decorators.Guard(name, behaviour, build(value, ctx, subs), ctx, spec.path)
    if kind in ("skip_if", "success_if", "failure_if"):
        return decorators.Precondition(name, behaviour, build(value, ctx, subs), kind, ctx, spec.path)
    if kind == "timeout":
        return decorators.SimTimeout(name, behaviour, value, ctx, spec.path)
    if kind == "delay":
        return decorators.Delay(name, behaviour, value, ctx)
    if kind == "retry":
        return decorators.Loop(name, behaviour, value, again=Status.FAILURE)
    if kind == "repeat":
        return decorators.Loop(name, behaviour, value, again=Status.SUCCESS)
    if kind == "force":
        return decorators.Force(name, behaviour, Status.SUCCESS if value == "success" else Status.FAILURE)
    if kind == "run_once":
        return decorators.RunOnce(name, behaviour)
    if kind == "keep_running_until_failure":
        return decorators.KeepRunningUntilFailure(name, behaviour)
    return decorators.Invert(name, behaviour)


def build(spec: NodeSpec, ctx: Context, substitutions: Substitutions = ()) -> Behaviour:
    """The behaviour for `spec` and its subtree, wrapped in its modifiers (innermost first)."""
    behaviour = _mark(_core(spec, ctx, substitutions), spec, None)
    for modifier in spec.modifiers:
        behaviour = _mark(_decorate(behaviour, modifier, spec, ctx, substitutions), spec, None)
    return _mark(behaviour, spec, spec.path)
