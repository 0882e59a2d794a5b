"""A tree for people: unicode text with each node's parameters, its node paths, or Graphviz dot."""

from __future__ import annotations

import json
from typing import Any

from pegbt.trees.engine.spec import CONDITION_MODIFIERS, Modifier, NodeSpec, TreeSpec


def _written(value: Any) -> str:
    return value if isinstance(value, str) else json.dumps(value)


def _label(node: NodeSpec) -> str:
    parts = [node.name]
    if node.leaf is not None and node.name != node.leaf.__name__:
        parts.append(f"{node.kind} {node.leaf.__name__}")
    elif node.leaf is None or node.kind != "skill":
        parts.append(node.kind)
    if node.kind == "parallel":
        parts.append(f"success_count={node.success_count} failure_count={node.failure_count}")
    if node.include:
        parts.append(f"<- {node.include}")
    parts.extend(f"{k}={_written(v)}" for k, v in node.written.items())
    parts.extend(modifier_label(modifier) for modifier in node.modifiers)
    for label, remap in (("include remap", node.include_remap), ("remap", node.remap)):
        if remap:
            parts.append(f"[{label} " + ", ".join(f"{k}->{v}" for k, v in remap.items()) + "]")
    if node.share_blackboard:
        parts.append("[share_blackboard]")
    if node.kind == "switch":
        parts.append(f"key={node.switch_key} cases={', '.join(node.cases)}")
    return "  ".join(parts)


def modifier_label(modifier: Modifier) -> str:
    """A decorator as `pegbt show` writes it: `[retry 3]`, `[timeout 2 s]`, `[guard ForceBelow(...)]`."""
    if modifier.kind in CONDITION_MODIFIERS:
        return f"[{modifier.kind} {modifier.value.name}{_args(modifier.value)}]"
    if modifier.kind in ("timeout", "delay"):
        return f"[{modifier.kind} {modifier.value:g} s]"
    if modifier.value is True:
        return f"[{modifier.kind}]"
    return f"[{modifier.kind} {modifier.value}]"


def _args(node: NodeSpec) -> str:
    return "(" + ", ".join(f"{k}={_written(v)}" for k, v in node.written.items()) + ")" if node.written else ""


def render_text(tree: TreeSpec) -> str:
    lines = [f"{tree.name}  ({tree.file})" + (f"  {tree.doc}" if tree.doc else "")]

    def walk(node: NodeSpec, prefix: str, last: bool) -> None:
        lines.append(f"{prefix}{'└── ' if last else '├── '}{_label(node)}")
        for index, child in enumerate(node.children):
            walk(child, prefix + ("    " if last else "│   "), index == len(node.children) - 1)

    walk(tree.root, "", True)
    return "\n".join(lines)


def render_paths(tree: TreeSpec) -> str:
    """Every node's path, one a line, depth first, a node's guard and preconditions
    (`<path>@guard`, `<path>@skip_if`) right after it: the names results, traces and test
    substitutions use, ready to copy into a glob."""
    return "\n".join(node.path for node in tree.root.walk())


def render_dot(tree: TreeSpec) -> str:
    shapes = {"skill": "box", "condition": "ellipse", "parallel": "parallelogram"}
    symbols = {"sequence": "→", "fallback": "?", "reactive_sequence": "→*", "reactive_fallback": "?*", "parallel": "⇉"}
    lines = [f'digraph "{tree.name}" {{', "  node [fontname=Helvetica];"]
    ids: dict[str, str] = {}

    def walk(node: NodeSpec) -> None:
        ids[node.path] = f"n{len(ids)}"
        label = f"{symbols.get(node.kind, '')} {_label(node)}".strip().replace('"', '\\"')
        lines.append(f'  {ids[node.path]} [label="{label}", shape={shapes.get(node.kind, "box")}];')
        for child in node.children:
            walk(child)
            lines.append(f"  {ids[node.path]} -> {ids[child.path]};")

    walk(tree.root)
    lines.append("}")
    return "\n".join(lines) + "\n"
