"""Turn a validated NodeSpec into py_trees behaviours for one episode.

Composites are py_trees' own, so a tree from YAML ticks at the cost of one built by hand.
Every behaviour carries `pegbt_path` (the node's path on its outermost wrapper, None inside),
`pegbt_branch` (True on a fallback child after the first), which the runner reads each tick,
and `pegbt_node` (the NodeSpec it was built from, on the node and on each of its wrappers), which
the runner reads only when something raised, to name the node and where the file wrote it."""

from __future__ import annotations

import fnmatch
from collections.abc import Callable, Sequence

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import ParallelPolicy

from pegbt.skills.base import Context
from pegbt.trees.decorators import Guard, SimTimeout
from pegbt.trees.spec import NodeSpec

StandInFactory = Callable[[NodeSpec, Context], Behaviour]
"""Builds a replacement for a node matched by a substitution rule (see pegbt.trees.standins)."""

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
    if spec.kind in ("fallback", "reactive_fallback"):
        for child in children[1:]:
            child.pegbt_branch = True  # type: ignore[attr-defined]
    if spec.kind == "parallel":
        policy = (
            ParallelPolicy.SuccessOnAll(synchronise=True) if spec.policy == "all" else ParallelPolicy.SuccessOnOne()
        )
        return py_trees.composites.Parallel(spec.name, policy=policy, children=children)
    composite = py_trees.composites.Sequence if spec.kind.endswith("sequence") else py_trees.composites.Selector
    return composite(spec.name, memory=not spec.kind.startswith("reactive_"), children=children)


def build(spec: NodeSpec, ctx: Context, substitutions: Substitutions = ()) -> Behaviour:
    """The behaviour for `spec` and its subtree, wrapped in its modifiers (innermost first)."""
    behaviour = _mark(_core(spec, ctx, substitutions), spec, None)
    for modifier in spec.modifiers:
        name = f"{spec.name}@{modifier.kind}"
        if modifier.kind == "guard":
            condition = build(modifier.value, ctx, substitutions)
            behaviour = Guard(name, behaviour, condition, ctx, spec.path)
        elif modifier.kind == "timeout":
            behaviour = SimTimeout(name, behaviour, modifier.value, ctx, spec.path)
        elif modifier.kind == "retry":
            behaviour = py_trees.decorators.Retry(name, behaviour, num_failures=modifier.value)
        elif modifier.kind == "repeat":
            behaviour = py_trees.decorators.Repeat(name, behaviour, num_success=modifier.value)
        else:
            behaviour = py_trees.decorators.Inverter(name, behaviour)
        _mark(behaviour, spec, None)
    return _mark(behaviour, spec, spec.path)
