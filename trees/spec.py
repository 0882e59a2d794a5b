"""A validated tree: what the loader produces and the builder turns into py_trees behaviours."""

from __future__ import annotations

from collections.abc import Iterator
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field
from typing import Any, Literal

from pegbt.skills.base import Skill

COMPOSITES = ("sequence", "fallback", "reactive_sequence", "reactive_fallback", "parallel")
LEAVES = ("skill", "condition")
KINDS = (*COMPOSITES, *LEAVES, "include")
MODIFIERS = ("name", "with", "timeout", "retry", "repeat", "invert", "guard", "remap", "policy")
# Decorators wrap a node from the inside out in this order: each retry attempt has its own
# timeout, a guard stops the attempt it guards, `invert` sees the final outcome.
DECORATOR_ORDER = ("guard", "timeout", "retry", "repeat", "invert")

ModifierKind = Literal["guard", "timeout", "retry", "repeat", "invert"]


@dataclass
class Modifier:
    kind: ModifierKind
    value: Any  # timeout: s; retry/repeat: count; invert: True; guard: a NodeSpec


@dataclass
class NodeSpec:
    kind: str  # one of COMPOSITES or LEAVES
    name: str
    file: str  # where the node was written, as errors name that file
    line: int
    col: int
    path: str = ""  # "/root/child/leaf", unique in the tree; set once the tree is complete
    children: list[NodeSpec] = field(default_factory=list)
    leaf: type[Skill] | None = None
    params: dict[str, Any] = field(default_factory=dict)  # SI values
    written: dict[str, Any] = field(default_factory=dict)  # parameters as the file wrote them
    policy: str | None = None  # parallel: "all" | "one"
    modifiers: list[Modifier] = field(default_factory=list)  # innermost first
    remap: dict[str, str] = field(default_factory=dict)  # this node's own renaming
    key_map: dict[str, str] = field(default_factory=dict)  # leaves: the renaming of all ancestors
    include: str | None = None  # set on the root node of an included file
    explicit_name: bool = False

    def walk(self) -> Iterator[NodeSpec]:
        """This node, its guards and all descendants, depth first."""
        yield self
        for modifier in self.modifiers:
            if modifier.kind == "guard":
                yield from modifier.value.walk()
        for child in self.children:
            yield from child.walk()

    def modifier(self, kind: str) -> Any:
        return next((m.value for m in self.modifiers if m.kind == kind), None)


@dataclass
class TreeSpec:
    name: str
    doc: str
    file: str
    root: NodeSpec
    params: dict[str, Any]  # the tree's params after overrides, as written
    blackboard: dict[str, Any]  # initial values, from this file and its includes
    cell: str | None = None  # default cell file, relative to the working directory

    @property
    def node_count(self) -> int:
        return sum(1 for _ in self.root.walk())

    def unmet_needs(self, available: AbstractSet[str]) -> list[tuple[NodeSpec, frozenset[str]]]:
        """Each leaf (guards included) that needs capabilities outside `available`, with those
        it lacks: what a cell must provide before the tree may tick on it."""
        return [
            (n, n.leaf.needs - available)
            for n in self.root.walk()
            if n.leaf is not None and not n.leaf.needs <= available
        ]
