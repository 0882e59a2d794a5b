"""JSON Schema of the tree format, built from the skill registry, for yaml-language-server."""

from __future__ import annotations

from typing import Any

from pegbt.skills.registry import SkillRegistry
from pegbt.trees.spec import COMPOSITES


def tree_schema(registry: SkillRegistry | None = None) -> dict[str, Any]:
    """The schema of tree files whose leaves are those of `registry` (default
    `SkillRegistry.default()`), each with its parameters."""
    registry = registry if registry is not None else SkillRegistry.default()
    node_ref = {"$ref": "#/$defs/node"}
    modifiers: dict[str, Any] = {
        "name": {"type": "string", "description": "node name, a path component"},
        "timeout": {"type": ["number", "string"], "description": "fail if still running after this sim time"},
        "retry": {"type": "integer", "minimum": 1, "description": "number of attempts"},
        "repeat": {"type": "integer", "minimum": 1, "description": "number of successes"},
        "invert": {"type": "boolean"},
        "guard": {**node_ref, "description": "condition checked every tick; the node fails when it turns false"},
        "remap": {"type": "object", "additionalProperties": {"type": "string"}},
    }
    variants: list[dict[str, Any]] = []
    for kind in COMPOSITES:
        properties = {kind: {"type": "array", "items": node_ref, "minItems": 1}, **modifiers}
        if kind == "parallel":
            properties["policy"] = {"enum": ["all", "one"]}
        variants.append({"type": "object", "required": [kind], "properties": properties, "additionalProperties": False})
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
            "properties": {"include": {"type": "string"}, "with": {"type": "object"}, **modifiers},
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
