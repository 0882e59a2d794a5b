"""Shell completion of `pegbt` for bash and zsh, through argcomplete (the extra
`pegbt[completion]`, imported here alone and only when a shell asks): commands and options from
the parser, and for the arguments that name things, the things: tree files (`.yaml` and
folders), cells (`clock`, the shipped cells, cell files) and skills (the registry's names).

A completer is a plain function on the argparse action (`action.completer`, argcomplete's
protocol), so building the parser costs nothing when no shell asks."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

SHELLS = ("bash", "zsh")
YAML = (".yaml", ".yml")


def yaml_files(prefix: str, **_: Any) -> list[str]:
    """The folders and `.yaml` files whose path starts with `prefix` (`trees/ro`: `trees/round_hole_insertion.yaml`)."""
    folder, _slash, start = prefix.rpartition("/")
    base = Path(os.path.expanduser(folder) if folder else ".")
    try:
        entries = sorted(base.iterdir())
    except OSError:
        return []
    lead = f"{folder}/" if folder else ""
    found = []
    for entry in entries:
        if not entry.name.startswith(start) or (entry.name.startswith(".") and not start.startswith(".")):
            continue
        if entry.is_dir():
            found.append(f"{lead}{entry.name}/")
        elif entry.suffix in YAML:
            found.append(f"{lead}{entry.name}")
    return found


def cells(prefix: str, **kwargs: Any) -> list[str]:
    """`clock`, the shipped cells by name, and cell files."""
    from pegbt.sim.cellfile import cell_names  # the names only: no mujoco

    names = [name for name in ["clock", *cell_names()] if name.startswith(prefix)]
    return names + yaml_files(prefix, **kwargs)


def skills(prefix: str, **_: Any) -> list[str]:
    """Every registered skill and condition (plug-ins' too)."""
    from pegbt.skills.registry import SkillRegistry

    return [name for name in sorted(SkillRegistry.default()) if name.startswith(prefix)]


Completer = Callable[..., list[str]]


def _parsers(parser: argparse.ArgumentParser) -> Iterator[argparse.ArgumentParser]:
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _parsers(sub)


def _completer(prog: str, action: argparse.Action) -> Completer | None:
    if prog.endswith(" skills") and action.dest == "names":
        return skills
    if action.metavar == "CELL" or "--cell" in action.option_strings:
        return cells
    if action.metavar == "TREE" or action.dest in ("tree", "trees"):
        return yaml_files
    return None


def attach(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Put the completers on the arguments that name trees, cells and skills, in every command."""
    for sub in _parsers(parser):
        for action in sub._actions:
            completer = _completer(sub.prog, action)
            if completer is not None:
                action.completer = completer  # type: ignore[attr-defined]
    return parser


def complete_if_asked(parser: argparse.ArgumentParser) -> None:
    """When a shell asks (argcomplete's `_ARGCOMPLETE` protocol), print the completions and exit."""
    if "_ARGCOMPLETE" not in os.environ:
        return
    try:
        import argcomplete
    except ImportError:
        return  # the shell hook outlived the extra: no completions, and no noise in the terminal
    argcomplete.autocomplete(attach(parser))


def shellcode(shell: str) -> str:
    """The script that makes `shell` complete pegbt; raises ImportError without the extra."""
    import argcomplete

    return str(argcomplete.shellcode(["pegbt"], shell=shell))
