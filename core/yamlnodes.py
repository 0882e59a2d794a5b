"""YAML loaded with the position of every value, so that errors can point at file:line:col."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pegbt.core.diagnostics import Diagnostic, InputError


@dataclass(slots=True)
class Node:
    """A YAML value with where it was written. A mapping's value is `dict[str, Node]` and
    `keys` holds each key's own position; a sequence's value is `list[Node]`."""

    value: Any
    path: str
    line: int
    col: int
    keys: dict[str, Node] = field(default_factory=dict)

    def diag(self, message: str) -> Diagnostic:
        return Diagnostic(self.path, self.line, self.col, message)

    @property
    def is_mapping(self) -> bool:
        return isinstance(self.value, dict)

    @property
    def is_sequence(self) -> bool:
        return isinstance(self.value, list)

    def plain(self) -> Any:
        if isinstance(self.value, dict):
            return {k: v.plain() for k, v in self.value.items()}
        if isinstance(self.value, list):
            return [v.plain() for v in self.value]
        return self.value

    def with_value(self, value: Any) -> Node:
        return Node(value, self.path, self.line, self.col, self.keys)


def from_plain(value: Any, where: Node) -> Node:
    """Wrap a plain Python value in Nodes that all point at `where`."""
    if isinstance(value, dict):
        items = {str(k): from_plain(v, where) for k, v in value.items()}
        return Node(items, where.path, where.line, where.col, {k: where for k in items})
    if isinstance(value, list):
        return Node([from_plain(v, where) for v in value], where.path, where.line, where.col)
    return where.with_value(value)


def _convert(node: yaml.Node, path: str, loader: yaml.SafeLoader, errors: list[Diagnostic]) -> Node:
    line, col = node.start_mark.line + 1, node.start_mark.column + 1
    if isinstance(node, yaml.MappingNode):
        values: dict[str, Node] = {}
        keys: dict[str, Node] = {}
        for key_node, value_node in node.value:
            key = _convert(key_node, path, loader, errors)
            if not isinstance(key.value, str | int | float | bool):
                errors.append(key.diag("a mapping key must be a plain name"))
                continue
            name = str(key.value)
            if name in values:
                errors.append(key.diag(f"duplicate key '{name}' (first at line {keys[name].line})"))
                continue
            keys[name] = key
            values[name] = _convert(value_node, path, loader, errors)
        return Node(values, path, line, col, keys)
    if isinstance(node, yaml.SequenceNode):
        return Node([_convert(item, path, loader, errors) for item in node.value], path, line, col)
    return Node(loader.construct_object(node, deep=True), path, line, col)


def load_text(text: str, path: str) -> Node:
    """Parse one YAML document; `path` is how errors name the file."""
    errors: list[Diagnostic] = []
    loader = yaml.SafeLoader(text)
    try:
        root = loader.get_single_node()
        if root is None:
            raise InputError([Diagnostic(path, 1, 1, "the file is empty")])
        result = _convert(root, path, loader, errors)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = exc.problem or exc.context or "invalid YAML"
        if exc.problem and exc.context and exc.context_mark and exc.context_mark is not mark:
            where = f"{exc.context_mark.line + 1}:{exc.context_mark.column + 1}"
            problem += f" ({exc.context} at {where})"
        raise InputError([Diagnostic(path, line, col, f"YAML syntax error: {problem}")]) from None
    finally:
        loader.dispose()
    if errors:
        raise InputError(errors)
    return result


def load_file(file: Path | str, display_path: str | None = None) -> Node:
    """Read and parse a YAML file; errors name it `display_path` (default: as given)."""
    shown = display_path if display_path is not None else str(file)
    try:
        text = Path(file).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError([Diagnostic(shown, 1, 1, "file not found")]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError([Diagnostic(shown, 1, 1, f"cannot read file: {exc}")]) from None
    return load_text(text, shown)
