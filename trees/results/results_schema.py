"""The versioned JSON Schemas of what pegbt reads back: a results file (`pegbt run --json`,
whole or partial), with the checks that no schema can state (seeds within the recorded batch,
combinations of the recorded grid), and a trace's records (`--trace`). Everything `report`,
`--resume` and `--replay` read back passes here first, so that a tampered file is refused whole,
never half used. `pegbt schema --results` prints the results file's schema."""

from __future__ import annotations

import functools
import json
from collections.abc import Sequence
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.verdict import Outcome
from pegbt.trees.runs.grid import MAX_GRID_POINTS, Grid

RESULTS_FORMAT = 1  # `config.format`; files written before it existed hold none and are format 1

_TIME = {"type": "number", "minimum": 0}
_COUNT = {"type": "integer", "minimum": 0}  # a seed, a combination's place
_STATUS = {"enum": [outcome.value for outcome in Outcome]}  # the tree's
# the episode's: the task's verdict, or nothing done at all (BT.CPP: the root was skipped)
_EPISODE_STATUS = {"enum": [Outcome.SUCCESS.value, Outcome.FAILURE.value, Outcome.SKIPPED.value]}
_DIGEST = {"type": ["string", "null"], "pattern": "^[0-9a-f]{64}$"}

EPISODE_SCHEMA: dict[str, Any] = {
    "type": "object",
    "required": ["seed", "status", "reason", "sim_time_s", "wall_time_s"],
    "properties": {
        "seed": _COUNT,
        "status": _EPISODE_STATUS,
        "reason": {"type": "string", "maxLength": 10_000},
        "sim_time_s": _TIME,
        "wall_time_s": _TIME,
        "tree_status": _STATUS,
        "stages": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["path", "status", "start_s"],
                "properties": {
                    "path": {"type": "string"},
                    "status": _STATUS,
                    "start_s": _TIME,
                    "end_s": {"type": ["number", "null"], "minimum": 0},
                    "reason": {"type": "string"},
                },
            },
        },
        "fallbacks_entered": {"type": "array", "items": {"type": "string"}},
        "peak_force_n": {"type": ["number", "null"], "minimum": 0},
        "grid": {"type": "object"},
    },
}

# A run's request as a results file's config and a trace's header hold it: pegbt.trees.runs.batch's
# RunRequest less what a run records (`trace`, `scene`), which a re-run chooses for itself.
_REQUEST: dict[str, Any] = {
    "type": "object",
    "required": ["tree_file"],
    "properties": {
        "tree_file": {"type": "string"},
        "params": {"type": "object"},
        "cell": {"type": ["string", "null"]},
        "cell_params": {"type": "object"},
        "include_path": {"type": "array", "items": {"type": "string"}},
    },
}

CONFIG_SCHEMA: dict[str, Any] = {
    "type": "object",
    "required": ["request", "tree", "cell", "seed", "episodes"],
    "properties": {
        "format": {"const": RESULTS_FORMAT},
        "request": _REQUEST,
        "tree": {
            "type": "object",
            "required": ["path", "sha256"],
            "properties": {"path": {"type": "string"}, "sha256": _DIGEST},
        },
        "cell": {
            "type": "object",
            "required": ["ref"],
            "properties": {"ref": {"type": "string"}, "path": {"type": ["string", "null"]}, "sha256": _DIGEST},
        },
        "sources": {"type": "object", "additionalProperties": _DIGEST},
        "seed": _COUNT,
        "episodes": {"type": "integer", "minimum": 1},
        "grid": {
            "type": "object",
            "additionalProperties": {"type": "array", "minItems": 1},
            "maxProperties": 64,
        },
        "trace": {"type": ["string", "null"]},
    },
}


TRACE_FORMAT = 1  # the header record's `format`; traces written before it hold none

_NUMBERS = {"type": "array", "items": {"type": "number"}}
_POSE = {**_NUMBERS, "minItems": 7, "maxItems": 7}  # x y z, w x y z
_SIX = {**_NUMBERS, "minItems": 6, "maxItems": 6}
_TRACE_RECORDS: dict[str, dict[str, Any]] = {
    "run": {
        "type": "object",
        "required": ["tree", "cell"],
        "properties": {
            "format": {"const": TRACE_FORMAT},
            "tree": {"type": "string"},
            "cell": {"type": "string"},
            "request": {**_REQUEST, "additionalProperties": False},
            "grid": CONFIG_SCHEMA["properties"]["grid"],
        },
    },
    "status": {
        "type": "object",
        "required": ["seed", "t", "path", "new"],
        "properties": {
            "seed": _COUNT,
            "t": _TIME,
            "path": {"type": "string"},
            "old": _STATUS,
            "new": _STATUS,
            "reason": {"type": "string"},
            "point": _COUNT,
        },
    },
    "sample": {
        "type": "object",
        "required": ["seed", "t", "wrench", "depth"],
        "properties": {
            "seed": _COUNT,
            "t": _TIME,
            "wrench": {**_NUMBERS, "minItems": 6, "maxItems": 6},
            "tcp": {**_NUMBERS, "minItems": 3, "maxItems": 3},
            "depth": {"type": "number"},
            "point": _COUNT,
        },
    },
    "hole": {
        "type": "object",
        "required": ["seed", "t"],
        "properties": {
            "seed": _COUNT,
            "t": _TIME,
            "true": {**_NUMBERS, "minItems": 3, "maxItems": 3},
            "perceived": {**_NUMBERS, "minItems": 3, "maxItems": 3},
            "point": _COUNT,
        },
    },
    # what `--rerun` adds (pegbt.trees.watching.scene_trace): checked before a recording is built from them
    "scene": {
        "type": "object",
        "required": ["seed", "t", "nodes", "edges", "guards"],
        "properties": {
            "seed": _COUNT,
            "t": _TIME,
            "nodes": {"type": "array", "items": {"type": "object", "required": ["path", "name"]}},
            "edges": {
                "type": "array",
                "items": {"type": "array", "items": {"type": "string"}, "minItems": 2, "maxItems": 2},
            },
            "guards": {"type": "array", "items": {"type": "object", "required": ["path", "max_force"]}},
            "geoms": {
                "type": "array",
                "items": {
                    "type": "object",
                    "required": ["body", "shape", "size", "pose", "rgba"],
                    "properties": {
                        "shape": {"enum": ["plane", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh"]},
                        "size": {**_NUMBERS, "minItems": 3, "maxItems": 3},
                        "pose": _POSE,
                        "rgba": {**_NUMBERS, "minItems": 4, "maxItems": 4},
                        "vertices": _NUMBERS,
                        "triangles": {"type": "array", "items": _COUNT},
                    },
                },
            },
            "moving": {"type": "array", "items": {"type": "string"}},
            "fixed": {"type": "object", "additionalProperties": _POSE},
            "cameras": {"type": "array", "items": {"type": "string"}},
            "point": _COUNT,
        },
    },
    "frame": {
        "type": "object",
        "required": ["seed", "t", "poses", "hole"],
        "properties": {
            "seed": _COUNT,
            "t": _TIME,
            "poses": {"type": "array", "items": _POSE},
            "hole": _POSE,
            "perceived": _POSE,
            "command": {
                "type": "object",
                "minProperties": 1,
                "maxProperties": 1,
                "properties": {"twist": _SIX, "wrench": _SIX},
                "additionalProperties": False,
            },
            "point": _COUNT,
        },
    },
    "blackboard": {
        "type": "object",
        "required": ["seed", "t", "set", "removed"],
        "properties": {
            "seed": _COUNT,
            "t": _TIME,
            "set": {"type": "object", "additionalProperties": {"type": "string"}},
            "removed": {"type": "array", "items": {"type": "string"}},
            "point": _COUNT,
        },
    },
    "image": {
        "type": "object",
        "required": ["seed", "t", "camera", "width", "height", "intrinsics", "pose", "rgb"],
        "properties": {
            "seed": _COUNT,
            "t": _TIME,
            "camera": {"type": "string"},
            "width": {"type": "integer", "minimum": 1, "maximum": 8192},
            "height": {"type": "integer", "minimum": 1, "maximum": 8192},
            "intrinsics": {
                "type": "array",
                "items": {**_NUMBERS, "minItems": 3, "maxItems": 3},
                "minItems": 3,
                "maxItems": 3,
            },
            "pose": _POSE,
            "rgb": {"type": "string"},
            "point": _COUNT,
        },
    },
    "episode": {
        "type": "object",
        "required": ["seed", "status", "reason"],
        "properties": {
            "seed": _COUNT,
            "status": EPISODE_SCHEMA["properties"]["status"],
            "reason": {"type": "string"},
            "tree_status": _STATUS,
            "sim_time_s": _TIME,
            "point": _COUNT,
        },
    },
}


def trace_record_problem(record: Any) -> str:
    """Why a trace record cannot be used ('' when it can): its type's schema, first error."""
    import jsonschema

    if not isinstance(record, dict):
        return "a record is a JSON object"
    kind = record.get("type")
    if kind not in _TRACE_RECORDS:
        return ""  # a record of a kind this pegbt does not plot: left alone
    error = jsonschema.exceptions.best_match(_validator(kind).iter_errors(record))
    if error is None:
        return ""
    at = "/".join(str(part) for part in error.absolute_path)
    return f"{record['type']} record{' ' + at if at else ''}: {error.message}"


def results_schema() -> dict[str, Any]:
    """The schema of a whole results file (OUT), for other tools; a partial file holds one
    `{"type": "config", "config": ...}` line, then `{"type": "episode", "episode": ...}` lines."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": f"pegbt results file, format {RESULTS_FORMAT}",
        "type": "object",
        "required": ["config", "episodes"],
        "properties": {"config": CONFIG_SCHEMA, "episodes": {"type": "array", "items": EPISODE_SCHEMA}},
    }


def loads(text: str) -> Any:
    """JSON as the schema means it: Python's json takes NaN and Infinity, which no results
    file holds; they are refused here rather than counted."""

    def refuse(constant: str) -> None:
        raise ValueError(f"{constant} is not a JSON number")

    return json.loads(text, parse_constant=refuse)


@functools.cache
def _validator(name: str) -> Any:
    """The compiled validator of one of this module's schemas (built once: building it costs
    more than using it). JSON Schema's "integer" admits 2.0; pegbt's files hold Python ints,
    and a whole float where a seed or a count belongs would reach `range()`: refused here."""
    import jsonschema

    schema = {"config": CONFIG_SCHEMA, "episode": EPISODE_SCHEMA, **_TRACE_RECORDS}[name]
    base = jsonschema.Draft202012Validator
    checker = base.TYPE_CHECKER.redefine(
        "integer", lambda _checker, value: isinstance(value, int) and not isinstance(value, bool)
    )
    return jsonschema.validators.extend(base, type_checker=checker)(schema)


def _schema_errors(value: Any, schema_name: str, where: str) -> list[str]:
    validator = _validator(schema_name)
    found = []
    for error in sorted(validator.iter_errors(value), key=lambda e: list(e.absolute_path)):
        at = "/".join(str(part) for part in error.absolute_path)
        found.append(f"{where}{'/' + at if at else ''}: {error.message}")
    return found


def check_results(config: Any, episodes: Sequence[Any], source: str) -> None:
    """Refuse a results file whose configuration or episodes are not what pegbt writes: the
    schema, then the seeds within the batch, each episode's combination one of the grid's."""
    problems = _schema_errors(config, "config", "config")
    for index, episode in enumerate(episodes):
        problems += _schema_errors(episode, "episode", f"episodes/{index}")
    if not problems:
        first, count = config["seed"], config["episodes"]
        grid = Grid(config.get("grid") or {})
        if len(grid) > MAX_GRID_POINTS:
            problems.append(f"config/grid: {len(grid):,} combinations, more than the limit of {MAX_GRID_POINTS:,}")
        for index, episode in enumerate(episodes):
            if not first <= episode["seed"] < first + count:
                problems.append(
                    f"episodes/{index}: seed {episode['seed']} is outside the batch {first}-{first + count - 1}"
                )
            combination = episode.get("grid") or {}
            if len(grid) and grid.place(combination) is None:
                problems.append(f"episodes/{index}: the combination {combination} is not one of the grid's")
            elif combination and not len(grid):
                problems.append(f"episodes/{index}: a combination in a batch without a grid")
        if len(episodes) > count * max(1, len(grid)):
            problems.append(f"{len(episodes)} episodes, more than the batch holds")
    if problems:
        shown = problems[:5] + ([f"... and {len(problems) - 5} more"] if len(problems) > 5 else [])
        raise InputError([Diagnostic(source, 0, 0, f"not a results file pegbt wrote: {p}") for p in shown])
