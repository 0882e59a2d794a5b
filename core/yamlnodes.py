"""YAML loaded with the position of every value, so that errors can point at file:line:col."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import read_text

# Input limits (docs/guide/tree-files.md, "Validation"): a file is refused before it can cost much time or memory.
MAX_FILE_BYTES = 1_000_000  # per file, checked with os.stat before it is read
MAX_VALUES = 100_000  # YAML values per file, aliases counted as often as they are used
MAX_ALIASES = 100  # alias uses (`*name`) per file: "billion laughs" stops here or at MAX_VALUES
MAX_YAML_DEPTH = 200  # nested YAML collections; deeper would exhaust PyYAML's (recursive) composer
_STANDARD_TAG = "tag:yaml.org,2002:"


@dataclass(slots=True)
class Node:
    """A YAML value with where it was written. A mapping's value is `dict[str, Node]` and
    `keys` holds each key's own position; a sequence's value is `list[Node]`."""

    value: Any
    path: str
    line: int
    col: int
    keys: dict[str, Node] = field(default_factory=dict)
    # a scalar as the file wrote it, quotes or block header included, so that a position inside
    # a string value can be found (core.scalar_positions); None for collections and other values
    source: str | None = None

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


# YAML 1.2's floats: PyYAML follows YAML 1.1, where `1e3` and `1.0e300` (no sign in the exponent,
# or no dot) are strings, which would reach a comparison at run time as text.
_YAML12_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9][0-9_]*)[eE][-+]?[0-9]+$")
MAX_INT_DIGITS = 18  # integers within 64 bits; longer ones are refused at their position


def number_problem(value: Any) -> str | None:
    """Why a number read from YAML or a command line cannot be used, or None."""
    if isinstance(value, float) and not math.isfinite(value):
        return "numbers must be finite"
    return None


class _LimitsError(yaml.MarkedYAMLError):
    """A file past one of the limits above, raised while composing, at the offending mark."""


class _BoundedLoader(yaml.SafeLoader):
    """SafeLoader composing at most MAX_VALUES values, MAX_ALIASES alias uses and MAX_YAML_DEPTH
    levels, so that nested aliases or nesting cannot take unbounded time, memory or stack."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self.values = 0
        self.aliases = 0
        self.depth = 0
        self.open_anchors: list[str] = []  # anchors of the collections being composed
        self.sizes: dict[int, int] = {}  # id(yaml node) -> values in it, aliases expanded

    def construct_yaml_int(self, node: yaml.ScalarNode) -> Any:
        """Python refuses int() of more than 4300 digits (and is slow before that): the digits
        are counted first (a base's prefix counts too), and a long integer is refused where it is."""
        digits = sum(c.isalnum() for c in str(node.value))
        if digits > MAX_INT_DIGITS:
            problem = f"an integer of {digits:,} digits, more than {MAX_INT_DIGITS}"
            raise _LimitsError(problem=problem, problem_mark=node.start_mark)
        return super().construct_yaml_int(node)

    def _refuse(self, mark: Any, problem: str) -> None:
        raise _LimitsError(problem=problem, problem_mark=mark)

    def _composed(self, parent: yaml.Node | None, index: Any) -> yaml.Node:
        """PyYAML's compose_node, which the stubs type as Optional; past an event it always composes."""
        node = super().compose_node(parent, index)
        assert node is not None
        return node

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node:
        event = self.peek_event()  # type: ignore[no-untyped-call]  # types-PyYAML leaves it untyped
        if isinstance(event, yaml.AliasEvent):
            if event.anchor in self.open_anchors:
                self._refuse(event.start_mark, f"alias '*{event.anchor}' is used inside its own anchor")
            node = self._composed(parent, index)
            self.aliases += 1
            if self.aliases > MAX_ALIASES:
                self._refuse(event.start_mark, f"more than {MAX_ALIASES} alias uses in one file")
            self.values += self._size(node)
            if self.values > MAX_VALUES:
                self._refuse(event.start_mark, f"alias expands past {MAX_VALUES:,} values")
            return node
        self.values += 1
        if self.values > MAX_VALUES:
            self._refuse(event.start_mark, f"more than {MAX_VALUES:,} values in one file")
        self.depth += 1
        self.open_anchors.append(getattr(event, "anchor", None) or "")
        try:
            if self.depth > MAX_YAML_DEPTH:
                self._refuse(event.start_mark, f"nested deeper than {MAX_YAML_DEPTH} levels")
            return self._composed(parent, index)
        finally:
            self.depth -= 1
            self.open_anchors.pop()

    def _size(self, node: yaml.Node) -> int:
        """Values in `node` with every alias expanded, memoised: cheap even when the expansion is huge."""
        known = self.sizes.get(id(node))
        if known is not None:
            return known
        if isinstance(node, yaml.MappingNode):
            size = 1 + sum(self._size(k) + self._size(v) for k, v in node.value)
        elif isinstance(node, yaml.SequenceNode):
            size = 1 + sum(self._size(item) for item in node.value)
        else:
            size = 1
        self.sizes[id(node)] = size
        return size


_BoundedLoader.add_implicit_resolver("tag:yaml.org,2002:float", _YAML12_FLOAT, list("-+0123456789."))
_BoundedLoader.add_constructor("tag:yaml.org,2002:int", _BoundedLoader.construct_yaml_int)


def _convert(node: yaml.Node, path: str, loader: yaml.SafeLoader, errors: list[Diagnostic]) -> Node:
    line, col = node.start_mark.line + 1, node.start_mark.column + 1
    if not node.tag.startswith(_STANDARD_TAG):  # `!foo` would otherwise be ignored without a word
        errors.append(Diagnostic(path, line, col, f"unknown YAML tag '{node.tag}'"))
        return Node(None, path, line, col)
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
    try:
        value = loader.construct_object(node, deep=True)
    except ValueError as exc:  # a scalar PyYAML resolved but cannot build (a date out of range)
        errors.append(Diagnostic(path, line, col, f"cannot read {node.value!r}: {exc}"))
        return Node(None, path, line, col)
    problem = number_problem(value)
    if problem is not None:
        errors.append(Diagnostic(path, line, col, f"{problem}, got {node.value}"))
    buffer = node.start_mark.buffer  # the whole text: load_text reads from a string
    source = buffer[node.start_mark.pointer : node.end_mark.pointer] if buffer is not None else None
    return Node(value, path, line, col, source=source)


def load_text(text: str, path: str) -> Node:
    """Parse one YAML document; `path` is how errors name the file."""
    errors: list[Diagnostic] = []
    loader: _BoundedLoader | None = None
    try:
        loader = _BoundedLoader(text)
        root = loader.get_single_node()
        if root is None:
            raise InputError([Diagnostic(path, 1, 1, "the file is empty")])
        result = _convert(root, path, loader, errors)
    except yaml.reader.ReaderError as exc:  # a NUL or control character; position counts characters
        line = text.count("\n", 0, exc.position) + 1
        col = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        raise InputError(
            [Diagnostic(path, line, col, f"YAML: {exc.reason} (character #x{exc.character:04x})")]
        ) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = exc.problem or exc.context or "invalid YAML"
        if exc.problem and exc.context and exc.context_mark and exc.context_mark is not mark:
            where = f"{exc.context_mark.line + 1}:{exc.context_mark.column + 1}"
            problem += f" ({exc.context} at {where})"
        kind = "YAML limit" if isinstance(exc, _LimitsError) else "YAML syntax error"
        raise InputError([Diagnostic(path, line, col, f"{kind}: {problem}")]) from None
    except yaml.YAMLError as exc:  # any other PyYAML error: still one line, never a traceback
        raise InputError([Diagnostic(path, 1, 1, f"YAML error: {type(exc).__name__}")]) from None
    finally:
        if loader is not None:
            loader.dispose()
    if errors:
        raise InputError(errors)
    return result


def load_value(text: str, where: str) -> Any:
    """A command-line value (`--param NAME=VALUE`) read as YAML within the same limits as a file,
    so that a few bytes of nested aliases cannot expand without end; text that is not valid
    YAML stays the text it is."""
    loader: _BoundedLoader | None = None
    try:
        loader = _BoundedLoader(text)
        value = loader.get_single_data()
    except _LimitsError as exc:
        raise InputError([Diagnostic(where, 0, 0, f"YAML limit: {exc.problem}")]) from None
    except (yaml.YAMLError, ValueError):  # not YAML (or a scalar PyYAML cannot build): the text it is
        return text
    finally:
        if loader is not None:
            loader.dispose()
    problem = number_problem(value)
    if problem is not None:
        raise InputError([Diagnostic(where, 0, 0, f"{problem}, got {text}")])
    return value


def load_file(file: Path | str, display_path: str | None = None) -> Node:
    """Read and parse a YAML file; errors name it `display_path` (default: as given)."""
    shown = display_path if display_path is not None else str(file)
    text = read_text(file, MAX_FILE_BYTES, shown, at=(1, 1))
    return load_text(text, shown)
