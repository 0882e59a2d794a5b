"""A validated tree: what the loader produces and the builder turns into py_trees behaviours."""

from __future__ import annotations

from collections.abc import Iterator
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field
from typing import Any

from pegbt.core.diagnostics import Diagnostic
from pegbt.skills.base import KeyMap, Skill

LISTS = ("sequence", "fallback", "reactive_sequence", "reactive_fallback", "parallel")  # children: a list
BRANCHES = ("if_then_else", "while_do_else")  # children: [condition, then/do, else (optional)]
COMPOSITES = (*LISTS, *BRANCHES, "switch")  # switch: {key, cases: {value: node}, default: node}
LEAVES = ("skill", "condition")
KINDS = (*COMPOSITES, *LEAVES, "include")
# Decorators wrap a node from the inside out in this order: each retry attempt has its own
# timeout, a guard stops the attempt it guards, `invert` sees the final outcome, and the
# preconditions are checked, in BehaviorTree.CPP's order (failure_if, success_if, skip_if),
# before anything of the node starts.
DECORATOR_ORDER = (
    "guard",
    "timeout",
    "retry",
    "repeat",
    "keep_running_until_failure",
    "invert",
    "force",
    "delay",
    "run_once",
    "skip_if",
    "success_if",
    "failure_if",
)
CONDITION_MODIFIERS = ("guard", "skip_if", "success_if", "failure_if")  # their value is a condition node
MODIFIERS = (
    "name",
    "with",
    "remap",
    "share_blackboard",  # include only
    "policy",  # parallel only, as are the two counts
    "success_count",
    "failure_count",
    *DECORATOR_ORDER,
)
FOREVER = -1  # `retry: -1`, `repeat: -1`


@dataclass
class Modifier:
    kind: str  # one of DECORATOR_ORDER
    # timeout, delay: s; retry, repeat: count or FOREVER; force: "success" | "failure";
    # invert, run_once, keep_running_until_failure: True; guard and the preconditions: a NodeSpec
    value: Any
    # written on an include by the including file: a condition then reads the including scope
    outside_scope: bool = False


@dataclass
class NodeSpec:
    kind: str  # one of COMPOSITES or LEAVES (an include becomes its tree's root)
    name: str
    file: str  # where the node was written, as errors name that file
    line: int
    col: int
    path: str = ""  # "/root/child/leaf", unique in the tree; set once the tree is complete
    children: list[NodeSpec] = field(default_factory=list)
    leaf: type[Skill] | None = None
    params: dict[str, Any] = field(default_factory=dict)  # SI values
    written: dict[str, Any] = field(default_factory=dict)  # parameters as the file wrote them
    # parallel: SUCCESS once this many children succeeded, FAILURE once this many failed
    # (negative: counted from the number of children, -1 = all, as BehaviorTree.CPP)
    success_count: int = -1
    failure_count: int = 1
    switch_key: str = ""  # switch: the blackboard key compared with the cases
    cases: list[str] = field(default_factory=list)  # switch: the values of children[:len(cases)]; a default follows
    modifiers: list[Modifier] = field(default_factory=list)  # innermost first
    remap: dict[str, str] = field(default_factory=dict)  # this node's own renaming, in its own scope
    key_map: KeyMap = field(default_factory=KeyMap)  # leaves: how their keys name blackboard entries
    include: str | None = None  # set on the root node of an included file (the file, as shown)
    # the include's own `remap` ({key_in_subtree: key_in_parent}) and `share_blackboard`: the
    # boundary of the included tree's blackboard scope, above the included root's own remap
    include_remap: dict[str, str] = field(default_factory=dict)
    share_blackboard: bool = False
    include_blackboard: dict[str, Any] = field(default_factory=dict)  # the included file's initial values
    explicit_name: bool = False

    def walk(self) -> Iterator[NodeSpec]:
        """This node, its guards and preconditions, and all descendants, depth first."""
        yield self
        for modifier in self.modifiers:
            if modifier.kind in CONDITION_MODIFIERS:
                yield from modifier.value.walk()
        for child in self.children:
            yield from child.walk()

    def modifier(self, kind: str) -> Any:
        return next((m.value for m in self.modifiers if m.kind == kind), None)

    def can_stay_running(self) -> bool:
        """Whether a tick may leave this node RUNNING: a leaf that can (see Skill.finishes_at_once),
        a composite with such a child, or a modifier that waits or loops across ticks."""
        if any(m.kind in ("delay", "keep_running_until_failure") for m in self.modifiers):
            return True
        if any(m.kind in ("retry", "repeat") and m.value == FOREVER for m in self.modifiers):
            return True
        if self.leaf is not None:
            return not self.leaf.finishes_at_once
        return any(child.can_stay_running() for child in self.children)


@dataclass
class TreeSpec:
    name: str
    doc: str
    file: str
    root: NodeSpec
    params: dict[str, Any]  # the tree's params after overrides, as written
    blackboard: dict[str, Any]  # initial values, from this file and its includes
    cell: str | None = None  # default cell file, relative to the working directory
    warnings: list[Diagnostic] = field(default_factory=list)  # `pegbt validate` shows them; nothing fails
    sources: dict[str, str] = field(default_factory=dict)  # every file read, absolute path -> sha256

    @property
    def node_count(self) -> int:
        return sum(1 for _ in self.root.walk())

    def unmet_needs(self, available: AbstractSet[str]) -> list[tuple[NodeSpec, frozenset[str]]]:
        """Each leaf (guards included) that needs capabilities outside `available`, with those
        it lacks: what a cell must provide before the tree may tick on it."""
        return [
            (n, n.leaf.needed(n.params) - available)
            for n in self.root.walk()
            if n.leaf is not None and not n.leaf.needed(n.params) <= available
        ]
