"""Declared fields (type, unit dimension, range, default, doc) and the checking of a YAML
mapping against them. Skill parameters and cell files both use this, so their errors read alike."""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError, did_you_mean
from pegbt.core.scalar_positions import position
from pegbt.core.units import DIMENSIONS, UnitError, bare_number_hint, format_declared, parse_quantity
from pegbt.core.yamlnodes import Node, from_plain, load_value


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()


class TextError(UnitError):
    """A string value that is wrong at its character `offset` (a script's syntax error):
    reported at that character's line and column in the file (core.scalar_positions)."""

    def __init__(self, message: str, offset: int) -> None:
        super().__init__(message)
        self.offset = offset


_TYPE_NAMES = {float: "number", int: "integer", bool: "true/false", str: "string", list: "list"}

# Per-component dimensions of the 6-vectors [linear(3), angular(3)] leaves take
WRENCH = ("force",) * 3 + ("torque",) * 3
STIFFNESS = ("stiffness",) * 3 + ("rotational_stiffness",) * 3
DAMPING = ("damping",) * 3 + ("rotational_damping",) * 3
INERTIA = ("mass",) * 3 + ("inertia",) * 3  # M_d of an admittance: kg on the forces, kg m^2 on the torques


@dataclass(frozen=True)
class Field:
    """One parameter. `type` is float, int, bool, str, list (a vector of numbers) or object
    (any YAML value). Numbers and vectors may carry a unit `dimension` (see core.units)."""

    type: type = float
    dimension: str | tuple[str, ...] | None = None  # a tuple: one per component of a vector
    default: Any = REQUIRED
    range: tuple[float, float] | None = None
    doc: str = ""
    choices: tuple[str, ...] | None = None
    length: int | None = None  # for vectors
    # what the leaf gets from the checked value (a parsed script), run at load time; raises
    # UnitError, or TextError to point at a character of a string
    parse: Callable[[Any], Any] | None = None
    # for a string naming a file (a model, a demonstration): where it is; the loader records the
    # file among the tree's sources, so that no output of a run lands on it and --resume checks it
    file: Callable[[str], Path] | None = None

    def __post_init__(self) -> None:
        for dimension in self._dimensions():
            if dimension is not None and dimension not in DIMENSIONS:
                raise ValueError(f"unknown dimension {dimension!r}")
        if isinstance(self.dimension, tuple) and (self.type is not list or len(self.dimension) != self.length):
            raise ValueError("per-component dimensions need a list field of that length")

    def _dimensions(self) -> tuple[str | None, ...]:
        return self.dimension if isinstance(self.dimension, tuple) else (self.dimension,)

    def _dimension_of(self, index: int) -> str | None:
        return self.dimension[index] if isinstance(self.dimension, tuple) else self.dimension

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def _number(self, value: Any, index: int = 0) -> float:
        dimension = self._dimension_of(index)
        if dimension is not None:
            number = parse_quantity(value, dimension)
        elif isinstance(value, bool) or not isinstance(value, int | float):
            raise UnitError(f"expected a number, got {value!r}")
        else:
            number = float(value)
        if not math.isfinite(number):  # `.inf`, `.nan`, "1e999 s": no duration, timeout or gain is infinite
            raise UnitError(f"expected a finite number, got {value!r}")
        return number

    def _check_range(self, value: float, written: Any, index: int = 0) -> None:
        """Refuse a value outside the range, echoing it as the file wrote it and the range in
        the display units of its dimension: `-25.3 mm is out of range [1 mm, 1 m]`. A bare
        number of a dimension whose SI unit is seldom meant (a length, an angle) says how it
        was read, since that is the likely mistake."""
        if self.range is None or self.range[0] <= value <= self.range[1]:
            return
        shown = written.strip() if isinstance(written, str) else f"{written:g}"
        hint = bare_number_hint(written, self._dimension_of(index))
        raise UnitError(f"{shown} is out of range {self.describe_range(index)}" + (f"; {hint}" if hint else ""))

    def describe_range(self, index: int = 0) -> str:
        """The range in the display units of (component `index` of) the field: `[1 mm, 1 m]`,
        `(at least 1 ms)` where it is open above; '' without one."""
        if self.range is None:
            return ""
        dimension = self._dimension_of(index)
        low, high = self.range
        lo, hi = format_declared(low, dimension, beside=high), format_declared(high, dimension, beside=low)
        if math.isinf(self.range[1]):
            return f"(at least {lo})"
        if math.isinf(self.range[0]):
            return f"(at most {hi})"
        return f"[{lo}, {hi}]"

    def describe_ranges(self) -> str:
        """The range for every distinct dimension of the field (a wrench's in N, then N m)."""
        if self.range is None:
            return ""
        first: dict[str | None, int] = {}
        for index, dimension in enumerate(self._dimensions()):
            first.setdefault(dimension, index)
        return ", ".join(self.describe_range(index) for index in first.values())

    def display(self, value: Any) -> str:
        """A value of this field (SI) as a tree file would write it: `0.3 mm`, `[500 N/m, ...]`."""
        if value is REQUIRED:
            return "required"
        if isinstance(value, bool):
            return "true" if value else "false"
        if value is None:
            return "none"
        if isinstance(value, int | float) and self.type in (float, int):
            return format_declared(value, self._dimension_of(0)) if self.type is float else str(value)
        components = self._components(value)
        if components is not None:
            return "[" + ", ".join(components) + "]"
        return value if isinstance(value, str) else json.dumps(value)

    def _components(self, value: Any) -> list[str] | None:
        """Each number of a vector value in its component's display unit; None if not one. A
        zero takes the unit of the largest component of its dimension: [0 mm, 3 mm]."""
        if self.type is not list or not isinstance(value, list | tuple):
            return None
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            return None
        largest: dict[str | None, float] = {}
        for i, v in enumerate(value):
            largest[self._dimension_of(i)] = max(largest.get(self._dimension_of(i), 0.0), abs(v))
        return [format_declared(v, self._dimension_of(i), largest[self._dimension_of(i)]) for i, v in enumerate(value)]

    def coerce(self, value: Any) -> Any:
        """The SI value of `value`, then `parse`d if the field has a parser; raises UnitError
        (with a user-facing message) if it is wrong."""
        checked = self._checked(value)
        return self.parse(checked) if self.parse is not None else checked

    def _checked(self, value: Any) -> Any:
        if self.type is object:
            return value
        if self.type is float:
            number = self._number(value)
            self._check_range(number, value)
            return number
        if self.type is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise UnitError(f"expected an integer, got {value!r}")
            self._check_range(value, value)
            return value
        if self.type is bool:
            if not isinstance(value, bool):
                raise UnitError(f"expected true or false, got {value!r}")
            return value
        if self.type is str:
            if not isinstance(value, str):
                raise UnitError(f"expected a string, got {value!r}")
            if self.choices is not None and value not in self.choices:
                options = ", ".join(self.choices)
                raise UnitError(f"'{value}' is not one of {options}{did_you_mean(value, self.choices)}")
            return value
        if self.type is list:
            if not isinstance(value, list):
                raise UnitError(f"expected a list of {self.length or ''} numbers, got {value!r}")
            if self.length is not None and len(value) != self.length:
                raise UnitError(f"expected {self.length} values, got {len(value)}")
            numbers = []
            for index, item in enumerate(value):
                try:
                    numbers.append(self._number(item, index))
                except UnitError as exc:
                    raise UnitError(f"component {index + 1}: {exc}") from None
            for index, (number, item) in enumerate(zip(numbers, value, strict=True)):
                try:
                    self._check_range(number, item, index)
                except UnitError as exc:
                    raise UnitError(f"component {index + 1}: {exc}") from None
            return numbers
        raise TypeError(f"unsupported field type {self.type!r}")

    def describe_type(self) -> str:
        base = _TYPE_NAMES.get(self.type, "any")
        if self.choices:
            base = " | ".join(self.choices)
        if self.type is list and self.length:
            base = f"list[{self.length}]"
        if isinstance(self.dimension, tuple):
            return f"{base} ({', '.join(dict.fromkeys(self.dimension))})"
        return f"{base} ({self.dimension})" if self.dimension else base

    def json_schema(self) -> dict[str, Any]:
        substitution = {"type": "string", "pattern": r"\$\{"}
        if self.type is float:
            values: list[dict[str, Any]] = [{"type": "number"}]
            if isinstance(self.dimension, str) and self.dimension != "dimensionless":
                values.append({"type": "string", "examples": [DIMENSIONS[self.dimension][1]]})
            schema: dict[str, Any] = {"anyOf": [*values, substitution]}
        elif self.type is int:
            schema = {"anyOf": [{"type": "integer"}, substitution]}
        elif self.type is bool:
            schema = {"anyOf": [{"type": "boolean"}, substitution]}
        elif self.type is str:
            # a choice may also come from a tree parameter, as any other field's value may
            schema = {"anyOf": [{"enum": list(self.choices)}, substitution]} if self.choices else {"type": "string"}
        elif self.type is list:
            schema = {"anyOf": [{"type": "array", "items": {"type": ["number", "string"]}}, substitution]}
            if self.length:
                schema["anyOf"][0] |= {"minItems": self.length, "maxItems": self.length}
        else:
            schema = {}
        if self.doc:
            schema["description"] = self.doc
        if not self.required and self.default is not None:
            # an editor offers the default as a tree file would write it: "0.3 mm", not 0.0003
            schema["default"] = self.default
            if any(d not in (None, "dimensionless") for d in self._dimensions()):
                if self.type is float:
                    schema["default"] = self.display(self.default)
                elif (components := self._components(self.default)) is not None:
                    schema["default"] = components
        return schema


@dataclass(frozen=True)
class Section:
    """A nested mapping of fields (cell files: `fixture: {...}`)."""

    fields: Mapping[str, Field | Section]
    doc: str = ""
    required: bool = field(default=False)


Schema = Mapping[str, Field | Section]


def defaults(schema: Schema) -> dict[str, Any]:
    """The default values of a schema whose fields are all optional."""
    return {name: defaults(spec.fields) if isinstance(spec, Section) else spec.default for name, spec in schema.items()}


def flatten(schema: Schema, prefix: str = "") -> list[tuple[str, Field]]:
    """Every field of a nested schema with its dotted path (`fixture.hole.size`)."""
    rows: list[tuple[str, Field]] = []
    for name, spec in schema.items():
        path = f"{prefix}{name}"
        rows.extend(flatten(spec.fields, path + ".") if isinstance(spec, Section) else [(path, spec)])
    return rows


def check_mapping(
    node: Node, schema: Schema, diagnostics: list[Diagnostic], what: str = "parameter", owner: str = ""
) -> dict[str, Any]:
    """Coerce `node` (a mapping) against `schema`, appending every problem to `diagnostics`.

    Returns the values found, defaults for the rest; a wrong value is left out."""
    prefix = f"{owner}: " if owner else ""
    result: dict[str, Any] = {}
    if not node.is_mapping:
        diagnostics.append(node.diag(f"{prefix}expected a mapping of {what}s, got {node.value!r}"))
        return result
    misspelt: set[str] = set()  # a typo already reported needs no "missing" report as well
    for name, value in node.value.items():
        spec = schema.get(name)
        if spec is None:
            close = did_you_mean(name, schema)
            hint = close or (f"; known: {', '.join(schema)}" if schema else "")
            misspelt.add(close.split("'")[1] if close else "")
            diagnostics.append(node.keys[name].diag(f"{prefix}unknown {what} '{name}'{hint}"))
        elif isinstance(spec, Section):
            result[name] = check_mapping(value, spec.fields, diagnostics, what, f"{owner}.{name}" if owner else name)
        else:
            try:
                result[name] = spec.coerce(value.plain())
            except TextError as exc:
                line, col = position(value, exc.offset)
                diagnostics.append(Diagnostic(value.path, line, col, f"{prefix}{name}: {exc}"))
            except UnitError as exc:
                diagnostics.append(value.diag(f"{prefix}{name}: {exc}"))
    for name, spec in schema.items():
        if name in node.value or name in misspelt:
            continue
        if isinstance(spec, Section):
            if spec.required:
                diagnostics.append(node.diag(f"{prefix}missing required section '{name}'"))
            else:
                empty = Node({}, node.path, node.line, node.col)
                result[name] = check_mapping(empty, spec.fields, diagnostics, what, name)
        elif spec.required:
            diagnostics.append(node.diag(f"{prefix}missing required {what} '{name}'"))
        else:
            result[name] = spec.default
    return result


def parse_assignment(text: str, option: str) -> tuple[str, Any]:
    """`NAME=VALUE` from the command line; VALUE is read as YAML ("3", "20 deg", "[1, 2]")."""
    name, sep, raw = text.partition("=")
    if not sep or not name.strip():
        raise InputError([Diagnostic(f"{option} {text}", 0, 0, "expected NAME=VALUE")])
    value = load_value(raw, f"{option} {text}") if raw.strip() else ""
    return name.strip(), value


def apply_override(root: Node, dotted: str, value: Any, option: str) -> None:
    """Set `a.b.c` in a loaded mapping to `value` (a command-line override), in place."""
    where = Node(value, f"{option} {dotted}", 0, 0)
    node = root
    *parents, leaf = dotted.split(".")
    for part in parents:
        child = node.value.get(part) if node.is_mapping else None
        if child is None:
            child = Node({}, where.path, 0, 0)
            node.value[part] = child
            node.keys[part] = where
        node = child
    if not node.is_mapping:
        raise InputError([where.diag(f"'{'.'.join(parents)}' is not a section")])
    node.value[leaf] = from_plain(value, where)
    node.keys[leaf] = where
