"""The documentation site's generated pages, made from the code and the results files each time
the site is built (`make docs`): an MkDocs hook (mkdocs.yml `hooks:`) adds them to the site as
virtual files, so nothing generated lands in docs/ or in git, and a page can never be stale.

- reference/: every skill and condition (trees/cli/skill_info.py, as `pegbt skills NAME` shows them),
  every cell parameter (`pegbt cell params`), the tree-file format (`pegbt schema`), the CLI
  (argparse's own help of every command), the results-file and trace schemas.
- results/: each paper's figures from benchmarks/results/*.json, rendered by the benchmark's own
  `markdown()` (the function that writes its table when it runs), headed by the command, the
  seed block and the machine and versions the JSON records.

`python tools/docs_pages.py OUT_DIR` writes the same pages as files, to read them without MkDocs.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
HELP_COLUMNS = "100"  # argparse wraps help to $COLUMNS: fixed, so the page is the same on every terminal


def cell(text: str) -> str:
    """`text` safe inside a markdown table cell: one line, its pipes escaped."""
    return " ".join(str(text).split()).replace("|", "\\|")


def table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(cell(value) for value in row) + " |" for row in rows]


# --- reference ---------------------------------------------------------------------------------


def skills_page() -> str:
    from pegbt.skills.registry import SkillRegistry
    from pegbt.trees.cli.skill_info import doc_of, facts_of, family_of

    registry = SkillRegistry.default()
    leaves = sorted(registry.items())
    lines = [
        "# Skills and conditions",
        "",
        f"Every leaf registered in pegbt ({len(leaves)}), generated from the code when the site is built: "
        "what `pegbt skills NAME` prints. Values are in the units tree files write; a default or a "
        "range is shown as the declaration gives it. Plug-in packages add theirs through the "
        "`pegbt.skills` entry point ([write a skill](../tutorials/write-a-skill.md)).",
        "",
        *table(
            ("leaf", "kind", "family", "summary"),
            [(f"[{n}](#{n.lower()})", c.kind, family_of(c), c.summary()) for n, c in leaves],
        ),
    ]
    for name, cls in leaves:
        lines += ["", f"## {name}", "", f"*{cls.kind}, family `{family_of(cls)}`*", "", doc_of(cls), ""]
        lines += [f"- **{key}**: {value}" for key, value in facts_of(cls).items() if key != "family"]
        if cls.params:
            rows = [
                (f"`{p}`", f.describe_type(), f.display(f.default), f.describe_ranges(), f.doc)
                for p, f in cls.params.items()
            ]
            lines += ["", *table(("parameter", "type", "default", "range", "doc"), rows)]
        else:
            lines += ["", "No parameters."]
    return "\n".join(lines) + "\n"


def cell_params_page() -> str:
    from pegbt.core.fields import flatten
    from pegbt.sim.cellfile import SCHEMA
    from pegbt.trees.engine.clock import CLOCK_FIELDS

    def rows(schema: Any) -> list[tuple[str, ...]]:
        return [
            (f"`{path}`", f.describe_type(), f.display(f.default), f.describe_ranges(), f.doc)
            for path, f in flatten(schema)
        ]

    header = ("path", "type", "default", "range", "doc")
    return (
        "\n".join(
            [
                "# Cell parameters",
                "",
                "Every parameter of a cell file, by the path `--cell-param PATH=VALUE` and `pegbt sweep --grid` "
                "name it: what `pegbt cell params` prints (`pegbt cell params CELL` shows one cell's values and "
                "where each came from). Generated from the cell-file schema (`pegbt.sim.cellfile.SCHEMA`). "
                "The cells themselves: [Cells](../guide/cells.md).",
                "",
                "## The clock cell",
                "",
                *table(header, rows(CLOCK_FIELDS)),
                "",
                "## MuJoCo cells (cell files)",
                "",
                *table(header, rows(SCHEMA)),
            ]
        )
        + "\n"
    )


def tree_format_page() -> str:
    from pegbt.trees.engine.schema import tree_schema

    schema = tree_schema()
    node = schema["$defs"]["node"]
    variants = node.get("oneOf") or node.get("anyOf") or []
    kinds, modifiers = [], {}
    for variant in variants:
        kind = variant["required"][0]
        props = variant["properties"]
        if kind in ("skill", "condition"):
            continue
        kinds.append((f"`{kind}`", cell(props[kind].get("description", _shape(props[kind])))))
        modifiers.update({k: v for k, v in props.items() if k != kind})
    top = schema.get("properties", {})
    lines = [
        "# Tree-file format",
        "",
        "Generated from the JSON Schema `pegbt schema` writes (`pegbt.trees.engine.schema.tree_schema`), the one "
        "editors use (yaml-language-server) to complete and check tree files; the semantics are in "
        "[Tree files](../guide/tree-files.md). The validator (`pegbt validate`) checks more than the schema "
        "can say: units, ranges, includes, blackboard keys, capabilities.",
        "",
        "## Top-level keys",
        "",
        *table(
            ("key", "required", "value"),
            [(f"`{k}`", "yes" if k in schema.get("required", []) else "", _describe(v)) for k, v in top.items()],
        ),
        "",
        "## Node kinds",
        "",
        "A node is a mapping with exactly one kind key; `skill: NAME` and `condition: NAME` name a leaf "
        "([Skills and conditions](skills.md)) and take its parameters under `with:`.",
        "",
        *table(("kind", "value"), kinds),
        "",
        "## Modifiers",
        "",
        "Any node may carry these beside its kind key.",
        "",
        *table(("modifier", "value"), [(f"`{k}`", _describe(v)) for k, v in modifiers.items()]),
        "",
        "## The whole schema",
        "",
        "`pegbt schema --out tree.schema.json` writes it; its top level:",
        "",
        "```json",
        json.dumps({k: v for k, v in schema.items() if k != "$defs"}, indent=2),
        "```",
    ]
    return "\n".join(lines) + "\n"


def _shape(schema: dict[str, Any]) -> str:
    if "$ref" in schema:
        return "a node"
    kind = schema.get("type")
    if kind == "array":
        items = schema.get("items", {})
        count = f"{schema.get('minItems', '')}-{schema.get('maxItems', '')}" if "maxItems" in schema else ""
        return f"a list of {count + ' ' if count else ''}{'nodes' if '$ref' in items else _shape(items)}".strip()
    if "enum" in schema:
        return " or ".join(f"`{v}`" for v in schema["enum"])
    if "const" in schema:
        return f"`{json.dumps(schema['const'])}`"
    if "anyOf" in schema:
        return " or ".join(_shape(s) for s in schema["anyOf"])
    if kind == "object" and "properties" in schema:
        return "a mapping of " + ", ".join(f"`{k}`" for k in schema["properties"])
    return " or ".join(kind) if isinstance(kind, list) else str(kind or "any value")


def _describe(schema: dict[str, Any]) -> str:
    described = schema.get("description", "")
    return f"{_shape(schema)}{': ' + described if described else ''}"


def _all_parsers(parser: argparse.ArgumentParser, prefix: str) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    yield prefix, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _all_parsers(sub, f"{prefix} {name}")


def cli_page() -> str:
    from pegbt.trees.cli.main import build_parser

    before = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = HELP_COLUMNS
    try:
        parsers = list(_all_parsers(build_parser(), "pegbt"))
        helps = [(name, sub.format_help()) for name, sub in parsers]
    finally:
        if before is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = before
    lines = [
        "# Command line",
        "",
        "Every `pegbt` command's `--help`, generated from its argparse parser when the site is built "
        "(plug-in commands of installed packages included). What the options do, with examples: "
        "[The CLI](../guide/cli.md).",
    ]
    for name, text in helps:
        lines += ["", f"## `{name}`", "", "```text", text.rstrip(), "```"]
    return "\n".join(lines) + "\n"


def schemas_page() -> str:
    from pegbt.trees.results.results_schema import _TRACE_RECORDS, TRACE_FORMAT, results_schema

    lines = [
        "# Results-file and trace schemas",
        "",
        "Generated from `pegbt.trees.results.results_schema`, the schemas `pegbt report`, `--resume` and "
        "`--replay` validate a file against before they use it. `pegbt schema --results` writes the "
        "first.",
        "",
        "## Results file (`pegbt run --json OUT`)",
        "",
        "```json",
        json.dumps(results_schema(), indent=2),
        "```",
        "",
        f"## Trace (`pegbt run --trace OUT`), format {TRACE_FORMAT}",
        "",
        "JSON Lines: one record a line, each an object whose `type` is one of these; a record of "
        "another type is left alone.",
    ]
    for kind, schema in _TRACE_RECORDS.items():
        lines += ["", f"### `{kind}`", "", "```json", json.dumps(schema, indent=2), "```"]
    return "\n".join(lines) + "\n"


# --- results -------------------------------------------------------------------------------------


def _module(name: str) -> Any:
    import importlib

    return importlib.import_module(f"benchmarks.{name}")


def _recorded_command(data: dict[str, Any]) -> str:
    argv = data.get("argv") or data.get("command")
    if isinstance(argv, list):
        return " ".join(argv)
    return argv or ""


Renderer = Callable[[dict[str, Any], str], str]


def _with_command(module: str, bench: str | None = None) -> Renderer:
    def render(data: dict[str, Any], command: str) -> str:
        mod = _module(module)
        if bench is None:
            return str(mod.markdown(data, command))
        return str(mod.markdown(data, command, getattr(_module(bench.split(":")[0]), bench.split(":")[1])))

    return render


def _data_only(module: str, key: str | None = None) -> Renderer:
    return lambda data, _command: str(_module(module).markdown(data[key] if key else data))


def _exception_strategies(data: dict[str, Any], command: str) -> str:
    load = data.get("load") or data.get("machine", {}).get("load") or "not recorded"
    return str(
        _module("exception_strategies").markdown(data["groups"], data.get("command") or command, data["wall_s"], load)
    )


def _contact_state(data: dict[str, Any], _command: str) -> str:
    return str(_module("contact_state").markdown("fig3", data))


# page, title, paper page, [(results file, what it is, renderer)]; every file named must exist
RESULT_PAGES: list[tuple[str, str, str, list[tuple[str, str, Renderer]]]] = [
    (
        "assembly_angle",
        "000: tilted insertion from demonstrations",
        "000-assembly-angle.md",
        [("assembly_angle.json", "sec. 4, search and insertion", _data_only("assembly_angle"))],
    ),
    (
        "perturbation_insertion",
        "001: four-stage perturbation insertion, Table I",
        "001-perturbation.md",
        [("perturbation_insertion.json", "Table I on `keyhole`", _with_command("perturbation_insertion"))],
    ),
    (
        "keyhole_hand",
        "001: in-hand reorientation, Table I",
        "001-in-hand.md",
        [("keyhole_hand.json", "Table I on `keyhole_hand`", _with_command("keyhole_hand"))],
    ),
    (
        "dual_arm_keyhole",
        "001: the dual-arm cell, Table I",
        "001-dual-arm.md",
        [
            (
                "dual_arm_keyhole.json",
                "Table I on `keyhole_dual_arm`",
                _with_command("keyhole_hand", "dual_arm_keyhole:DUAL_ARM_KEYHOLE"),
            )
        ],
    ),
    (
        "vision_bls",
        "002: vision and force-guided adjustment, Tables 1-3",
        "002-vision.md",
        [("vision_bls.json", "Tables 1-3", _data_only("vision_bls", "blocks"))],
    ),
    (
        "exception_strategies",
        "003: exception strategies, Tables I-IV",
        "003-exception-strategies.md",
        [("exception_strategies.json", "Tables I-IV", _exception_strategies)],
    ),
    ("lfd", "003: learning from a demonstration", "003-lfd.md", [("lfd.json", "Tables I-II", _data_only("lfd"))]),
    (
        "lock_insertion",
        "004: six-state lock insertion, Table 5",
        "004-lock-insertion.md",
        [("lock_insertion.json", "Table 5", _data_only("lock_insertion", "blocks"))],
    ),
    (
        "contact_state",
        "004: contact-state classifiers, Table 2",
        "004-lock-insertion.md",
        [
            (
                "contact_state_fig3_random.json",
                "Table 2, 004's random 70/30 split",
                lambda d, c: _contact_state({"random": d}, c),
            ),
            ("contact_state_fig3_seed.json", "Table 2, held out by seed", lambda d, c: _contact_state({"seed": d}, c)),
        ],
    ),
    (
        "contact_state_inputs",
        "004: classifier inputs, F/T against F/T + twist",
        "004-lock-insertion.md",
        [("contact_state_inputs.json", "inputs", _data_only("contact_state_inputs"))],
    ),
    (
        "contact_state_rate",
        "004: the F/T sensor rate",
        "004-lock-insertion.md",
        [("contact_state_rate.json", "rates", _data_only("contact_state_rate"))],
    ),
    (
        "embodiments",
        "The shipped trees on each arm",
        "embodiments.md",
        [("embodiments.json", "floating, UR5e, dual UR5e", _with_command("embodiments"))],
    ),
]


def _versions(machine: dict[str, Any]) -> str:
    versions = machine.get("versions")
    if isinstance(versions, dict):
        return ", ".join(f"{k} {v}" for k, v in versions.items())
    return (
        f"python {machine['python']} (this older file records no library versions)"
        if "python" in machine
        else "not recorded"
    )


def _seeds(data: dict[str, Any]) -> str:
    for key in ("seeds", "held_out_seeds"):
        if key in data:
            return str(data[key])
    if "seed" in data:
        return f"from {data['seed']}"
    blocks = data.get("blocks")
    if isinstance(blocks, dict):
        return "; ".join(f"{name}: {_block_seeds(block)}" for name, block in blocks.items())
    return "as the table below gives them"


def _block_seeds(block: Any) -> str:
    if isinstance(block, dict):
        for key in ("seeds", "seed", "start"):
            if key in block:
                return str(block[key])
    return "see below"


def _command(module: str, data: dict[str, Any]) -> tuple[str, str]:
    """The command line that made `data` and how it is known: recorded in the file, or rebuilt
    from the episodes and the first seed the file records (the options it does not record were
    the benchmark's defaults of its day)."""
    recorded = _recorded_command(data)
    if recorded:
        return recorded, ""
    words = [f"python -m benchmarks.{module}"]
    if isinstance(data.get("episodes"), int):
        words.append(f"--episodes {data['episodes']}")
    seeds = data.get("seeds")
    first = seeds.split("-")[0] if isinstance(seeds, str) else data.get("seed")
    if first is not None:
        words.append(f"--seed {first}")
    how = "rebuilt from the file's episodes and seeds" if len(words) > 1 else "the file records no options"
    return " ".join(words), f" ({how})"


def _load(value: Any) -> str:
    return " / ".join(f"{v:.1f}" for v in value) if isinstance(value, list) else str(value)


def result_page(module: str, title: str, paper: str, files: list[tuple[str, str, Renderer]]) -> str:
    lines = [
        f"# {title}",
        "",
        f"Generated from `benchmarks/results/` when the site was built; the tree and how "
        f"it works: [the paper's page](../papers/{paper}). Older tables: `benchmarks/results/history/`.",
    ]
    for filename, what, render in files:
        data = json.loads((RESULTS / filename).read_text())
        command, how = _command(module, data)
        machine = data.get("machine", {})
        load = machine.get("load_average") or data.get("machine_load") or data.get("load_average_at_end")
        lines += [
            "",
            f"## {what}",
            "",
            f"- **results file**: `benchmarks/results/{filename}`",
            f"- **command**: `{command}`{how}",
            f"- **seeds**: {_seeds(data)}",
            f"- **machine**: {machine.get('cpu', '?')}, {machine.get('cores', '?')} cores"
            + (f", load average {_load(load)}" if load else "")
            + " (a shared box: no wall time here is a speed figure)",
            f"- **versions**: {_versions(machine)}",
        ]
        if isinstance(data.get("settings"), dict):
            lines.append("- **settings**: " + ", ".join(f"`{k}={v}`" for k, v in data["settings"].items()))
        body = [line for line in render(data, command).splitlines() if not line.startswith("<!--")]  # "do not edit"
        lines += ["", "\n".join(body).strip()]
    return "\n".join(lines) + "\n"


def results_index() -> str:
    rows = []
    for path in sorted(RESULTS.glob("*.json")):
        data = json.loads(path.read_text())
        machine = data.get("machine") or {}
        versions = machine.get("versions") if isinstance(machine.get("versions"), dict) else {}
        mujoco = (
            versions.get("mujoco") or data.get("mujoco") or (data.get("config", {}).get("versions", {}).get("mujoco"))
        )
        page = next((p for p, _, _, files in RESULT_PAGES if any(f == path.name for f, _, _ in files)), None)
        rows.append(
            (
                f"`{path.name}`",
                data.get("benchmark", "a `pegbt run --json` results file"),
                f"[{page}]({page}.md)" if page else "",
                str(mujoco or "not recorded"),
            )
        )
    return (
        "\n".join(
            [
                "# Results",
                "",
                "Every results file in `benchmarks/results/`, and the page that shows its figures. The figures on "
                "the pages are generated from these files when the site is built, never pasted; a benchmark run "
                "rewrites its file, and the next `make docs` shows the new figures. How to run each benchmark: "
                "[Benchmarks](../benchmarks.md).",
                "",
                *table(("file", "benchmark", "page", "mujoco"), rows),
            ]
        )
        + "\n"
    )


def pages() -> dict[str, str]:
    """Every generated page: its path in the site's docs tree and its markdown."""
    generated = {
        "reference/skills.md": skills_page(),
        "reference/cell-params.md": cell_params_page(),
        "reference/tree-format.md": tree_format_page(),
        "reference/cli.md": cli_page(),
        "reference/schemas.md": schemas_page(),
        "results/index.md": results_index(),
    }
    for page, title, paper, files in RESULT_PAGES:
        generated[f"results/{page}.md"] = result_page(page, title, paper, files)
    return generated


def on_files(files: Any, config: Any) -> Any:
    """MkDocs hook: add the generated pages to the site as virtual files."""
    from mkdocs.structure.files import File

    sys.path.insert(0, str(ROOT))  # `benchmarks` is the checkout's package, not installed
    for path, text in pages().items():
        files.append(File.generated(config, path, content=text))
    return files


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "site-pages")
    for path, text in pages().items():
        (out / path).parent.mkdir(parents=True, exist_ok=True)
        (out / path).write_text(text)
        print(out / path)
