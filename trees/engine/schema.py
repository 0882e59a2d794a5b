"""JSON Schema of the tree format, built from the skill registry, for yaml-language-server."""

from __future__ import annotations

from typing import Any

from pegbt.skills.registry import SkillRegistry
from pegbt.trees.engine.spec import BRANCHES, LISTS


def tree_schema(registry: SkillRegistry | None = None) -> dict[str, Any]:
    """The schema of tree files whose leaves are those of `registry` (default
    `SkillRegistry.default()`), each with its parameters."""
    registry = registry if registry is not None else SkillRegistry.default()
    node_ref = {"$ref": "#/$defs/node"}
    count = {"anyOf": [{"type": "integer", "minimum": 1}, {"const": -1}]}
    modifiers: dict[str, Any] = {
        "name": {"type": "string", "description": "node name, a path component"},
        "timeout": {"type": ["number", "string"], "description": "fail if still running after this sim time"},
        "delay": {"type": ["number", "string"], "description": "sim time to wait before the node starts"},
        "retry": {**count, "description": "number of attempts (-1: forever)"},
        "repeat": {**count, "description": "number of successes (-1: forever)"},
        "invert": {"type": "boolean"},
        "force": {"enum": ["success", "failure"], "description": "the outcome, whatever the node's"},
        "run_once": {"const": True, "description": "run once per episode, skipped afterwards"},
        "keep_running_until_failure": {"const": True, "description": "restart on success, until a failure"},
        "guard": {**node_ref, "description": "condition checked every tick; the node fails when it turns false"},
        "skip_if": {**node_ref, "description": "condition checked as the node starts: skipped when it holds"},
        "success_if": {**node_ref, "description": "condition checked as the node starts: SUCCESS when it holds"},
        "failure_if": {**node_ref, "description": "condition checked as the node starts: FAILURE when it holds"},
        "remap": {"type": "object", "additionalProperties": {"type": "string"}},
    }
    variants: list[dict[str, Any]] = []
    for kind in (*LISTS, *BRANCHES):
        items: dict[str, Any] = {"type": "array", "items": node_ref, "minItems": 1}
        if kind in BRANCHES:
            items = {**items, "minItems": 2, "maxItems": 3}
        properties = {kind: items, **modifiers}
        if kind == "parallel":
            properties["policy"] = {"enum": ["all", "one"]}
            properties["success_count"] = properties["failure_count"] = {"type": "integer"}
        variants.append({"type": "object", "required": [kind], "properties": properties, "additionalProperties": False})
    switch = {
        "type": "object",
        "required": ["key", "cases"],
        "properties": {
            "key": {"type": "string"},
            "cases": {"type": "object", "additionalProperties": node_ref, "minProperties": 1},
            "default": node_ref,
        },
        "additionalProperties": False,
    }
    variants.append(
        {
            "type": "object",
            "required": ["switch"],
            "properties": {"switch": switch, **modifiers},
            "additionalProperties": False,
        }
    )
    for name, cls in sorted(registry.items()):
        params = {p: f.json_schema() for p, f in cls.params.items()}
        required = [p for p, f in cls.params.items() if f.required]
        with_schema: dict[str, Any] = {"type": "object", "properties": params, "additionalProperties": False}
        if required:
            with_schema["required"] = required
        variants.append(
            {
                "type": "object",
                "description": cls.summary(),
                "required": [cls.kind],
                "properties": {cls.kind: {"const": name}, "with": with_schema, **modifiers},
                "additionalProperties": False,
            }
        )
    variants.append(
        {
            "type": "object",
            "required": ["include"],
            "properties": {
                "include": {"type": "string"},
                "with": {"type": "object"},
                "share_blackboard": {"type": "boolean"},
                **modifiers,
            },
            "additionalProperties": False,
        }
    )
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "pegbt tree file",
        "type": "object",
        "required": ["pegbt", "name", "root"],
        "properties": {
            "pegbt": {"const": 1},
            "name": {"type": "string"},
            "doc": {"type": "string"},
            "cell": {"type": "string"},
            "params": {"type": "object"},
            "blackboard": {"type": "object"},
            "root": node_ref,
        },
        "additionalProperties": False,
        "$defs": {"node": {"oneOf": variants}},
    }
