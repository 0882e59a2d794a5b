"""Which cell a run uses (the built-in clock, or a MuJoCo cell file, imported only when asked)
and whether a tree may tick on it: a tree whose leaves need capabilities the cell lacks is
refused before anything ticks, one diagnostic per leaf at the place its file wrote it
(docs/design.md, "Capability protocols")."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from collections.abc import Set as AbstractSet
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.skills.capabilities import CAPABILITIES
from pegbt.skills.registry import leaves_providing
from pegbt.trees.engine.build import Substitutions, substituted
from pegbt.trees.engine.cell_contract import Cell, Episode
from pegbt.trees.engine.clock import ClockCell
from pegbt.trees.engine.spec import TreeSpec


def open_cell(ref: str | None, overrides: Mapping[str, Any] | None = None) -> Cell[Episode]:
    """`clock` (the default without a cell) or a cell name / file for `sim.load_cell`."""
    if ref is None or ref == "clock":
        return ClockCell(overrides)
    from pegbt.sim import load_cell  # mujoco loads only for physics runs

    return load_cell(ref, dict(overrides or {}))


def cell_capabilities(ref: str | None, overrides: Mapping[str, Any] | None = None) -> tuple[str, frozenset[str]]:
    """The name and capabilities of a cell, known from its file alone (no mujoco, no physics):
    what `pegbt validate --cell` checks trees against. Raises InputError for a bad cell file."""
    if ref is None or ref == "clock":
        clock = ClockCell(overrides)
        return clock.name, clock.capabilities
    from pegbt.sim import cell_capabilities as provided  # the package, not the MuJoCo cell
    from pegbt.sim.cellfile import load_cell_config  # the schema only

    config = load_cell_config(ref, overrides)
    return config.name, provided(config)


def capability_words(names: Iterable[str]) -> list[str]:
    """Capabilities in words (`a Cartesian arm`), in the order of CAPABILITIES; a name outside
    it (a third-party capability) is shown as itself, after those."""
    names = set(names)
    known = [words for name, (_, words) in CAPABILITIES.items() if name in names]
    return known + [f"'{name}'" for name in sorted(names - set(CAPABILITIES))]


def join_words(words: list[str]) -> str:
    """`a`, `a and b`, `a, b and c`."""
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def check_capabilities(
    tree: TreeSpec, cell_name: str, available: AbstractSet[str], substitutions: Substitutions = ()
) -> None:
    """Raise InputError, one diagnostic per leaf, when leaves of `tree` need capabilities
    outside `available` and outside what the tree's own leaves provide (`Skill.provides`).
    Leaves inside a substituted node need and provide nothing: their stand-ins never touch the
    cell, so logic tests run physics trees on the clock cell."""
    leaves = [n for n in tree.root.walk() if n.leaf is not None and not substituted(n.path, substitutions)]
    provided = frozenset().union(*(n.leaf.provides for n in leaves if n.leaf is not None))
    problems = []
    for node, missing in tree.unmet_needs(available | provided):
        if substituted(node.path, substitutions):
            continue
        assert node.leaf is not None
        needs = node.leaf.needed(node.params)
        needed = join_words(capability_words(needs))
        if missing == needs:
            lacks = "has none of them" if len(missing) > 1 else "has none"
        else:
            lacks = f"lacks {join_words(capability_words(missing))}"
        message = f"{node.leaf.__name__} needs {needed}, but cell '{cell_name}' {lacks}"
        providers = [  # only those that could run on this cell
            cls.__name__
            for capability in sorted(missing)
            for cls in leaves_providing(capability)
            if cls.needs - cls.provides <= available
        ]
        if providers:
            message += f"; {' or '.join(providers)} provides it: put one in the tree before this leaf"
        problems.append(Diagnostic(node.file, node.line, node.col, message))
    if problems:
        raise InputError(problems)


def check_cell(tree: TreeSpec, cell: Cell[Episode], substitutions: Substitutions = ()) -> None:
    """Refuse, before anything ticks, a tree whose leaves need capabilities `cell` lacks."""
    check_capabilities(tree, cell.name, cell.capabilities, substitutions)
