"""`pegbt skills [NAME...]`: the registered leaves for people, every value in the units a tree
file writes (`0.3 mm`, not `0.0003`). The listing gives each leaf's summary sentence on one
line; `pegbt skills NAME` one leaf in full: every parameter, its blackboard keys and defaults,
what it needs, its paper and its whole doc."""

from __future__ import annotations

import inspect
from collections.abc import Iterable

from rich.console import Group, RenderableType
from rich.table import Table
from rich.text import Text

from pegbt.core.diagnostics import Diagnostic, InputError, did_you_mean
from pegbt.core.entries import Entry
from pegbt.skills.base import Skill, declared
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.runs.cell_choice import capability_words, join_words

# A sentence ends at `.`, `!` or `?` before a capital letter, but not after the abbreviations
# the papers' citations use ("001 sec. IV.C", "004 eq. 9", "Fig. 4", "i.e. the").


def doc_of(cls: type[Skill]) -> str:
    """The leaf's whole docstring, dedented."""
    return inspect.cleandoc(cls.__doc__ or "")


def family_of(cls: type[Skill]) -> str:
    """The module under pegbt.skills.leaves; a plug-in's leaf: its own module."""
    return cls.__module__.removeprefix("pegbt.skills.leaves.")


def facts_of(cls: type[Skill]) -> dict[str, str]:
    """Family, paper, needs, provides and blackboard keys, those the leaf has."""
    defaults = ", ".join(f"{key}={value!r}" for key, value in cls.defaults.items())
    facts = {
        "family": family_of(cls),
        "paper": cls.paper,
        "needs": join_words(capability_words(cls.needs)) if cls.needs else "",
        "provides": join_words(capability_words(cls.provides)) if cls.provides else "",
        "reads": ", ".join(map(_entry, declared(cls.reads).values())),
        "writes": ", ".join(map(_entry, declared(cls.writes).values())),
        "blackboard defaults": defaults,
    }
    return {name: value for name, value in facts.items() if value}


def _entry(entry: Entry) -> str:
    """A declared entry with what it holds; a bare name as it is."""
    return entry.name if entry.type is object else f"{entry.name} ({entry.meaning()})"


def parameter_table(cls: type[Skill]) -> Table:
    """One row per parameter: type and dimension, default and range in display units, doc."""
    table = Table(expand=False)
    for column in ("parameter", "type", "default", "range", "doc"):
        table.add_column(column)
    for name, field in cls.params.items():
        cells = (name, field.describe_type(), field.display(field.default), field.describe_ranges(), field.doc)
        table.add_row(*map(Text, cells))  # Text: a `[...]` in a cell is a value, never rich markup
    return table


def listing(registry: SkillRegistry) -> Group:
    """Every leaf on one line: kind, name, family and its summary sentence; `pegbt skills NAME`
    shows one in full (the whole listing with every table ran to some 600 lines)."""
    lines: list[RenderableType] = [
        Text(f"{cls.kind} {name} ({family_of(cls)}): {cls.summary()}") for name, cls in sorted(registry.items())
    ]
    lines.append(Text(f"\n{len(lines)} skills and conditions; `pegbt skills NAME...` shows parameters, keys and paper"))
    return Group(*lines)


def details(name: str, cls: type[Skill]) -> Group:
    """One leaf in full, under the name trees use for it."""
    lines = [Text(f"{cls.kind} {name} ({family_of(cls)})", style="bold"), Text(""), Text(doc_of(cls)), Text("")]
    lines += [Text(f"{key}: {value}") for key, value in facts_of(cls).items()]
    parts: list[RenderableType] = [*lines, Text("")]
    parts += [Text("parameters"), parameter_table(cls)] if cls.params else [Text("no parameters")]
    return Group(*parts)


def chosen(registry: SkillRegistry, names: Iterable[str]) -> list[tuple[str, type[Skill]]]:
    """The leaves named, or an InputError naming each unknown one with a did-you-mean."""
    problems = [
        Diagnostic(f"pegbt skills {name}", 0, 0, f"no skill or condition named '{name}'{did_you_mean(name, registry)}")
        for name in names
        if name not in registry
    ]
    if problems:
        raise InputError(problems)
    return [(name, cls) for name in names if (cls := registry.get(name)) is not None]
