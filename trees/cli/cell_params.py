"""`pegbt cell params [CELL]`: every cell parameter path with its type, default, range and doc,
or one cell's values after its file and `--cell-param` overrides, with where each came from.
Values are in the units cell files use (`25.3 mm`, `8 ms`). No mujoco import."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pegbt.core.fields import Schema, flatten


def _aligned(heading: str, rows: list[tuple[str, ...]]) -> str:
    """`heading`, then the rows with every column but the last padded to its widest cell."""
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]) - 1)]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=False)) + "  " + row[-1] for row in rows]
    return "\n".join([heading, *(line.rstrip() for line in lines)])


def describe_parameters(schema: Schema, heading: str) -> str:
    """Every parameter path of `schema`: type, default and range in display units, doc."""
    rows = [
        (path, field.describe_type(), field.display(field.default), field.describe_ranges(), field.doc)
        for path, field in flatten(schema)
    ]
    return _aligned(heading, [("path", "type", "default", "range", "doc"), *rows])


def describe_values(schema: Schema, values: Mapping[str, Any], overrides: Mapping[str, Any], heading: str) -> str:
    """The value of every path of `schema` in `values` (SI, nested as the schema), with where it
    came from: `--cell-param`, the cell file, or the default (a file that writes the default
    value reads as the default)."""
    rows = []
    for path, field in flatten(schema):
        value: Any = values
        for part in path.split("."):
            value = value[part]
        if any(path == key or path.startswith(key + ".") for key in overrides):
            source = "--cell-param"
        else:
            source = "default" if value == field.default else "cell file"
        rows.append((path, field.display(value), source, field.doc))
    return _aligned(heading, [("path", "value", "from", "doc"), *rows])


def cell_parameters(ref: str | None, overrides: Mapping[str, Any]) -> str:
    """What `pegbt cell params [CELL]` prints; raises `InputError` for a bad cell or override."""
    from pegbt.sim.cellfile import SCHEMA, load_cell_values, resolve  # the schema only: no mujoco
    from pegbt.trees.engine.clock import CLOCK_FIELDS, ClockCell

    if ref is None:
        return describe_parameters(SCHEMA, "cell-file parameters, for --cell-param PATH=VALUE")
    if ref == "clock":
        clock = ClockCell(overrides)
        values = {"control_period": clock.period, "time_limit": clock.time_limit}
        return describe_values(CLOCK_FIELDS, values, overrides, "cell clock (built in): the values its episodes use")
    values = load_cell_values(ref, overrides)
    heading = f"cell {values['name']} ({resolve(ref)}): the values its episodes use"
    return describe_values(SCHEMA, values, overrides, heading)
