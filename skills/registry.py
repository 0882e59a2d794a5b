"""The skill registry: built-in leaves, this project's skills, and third-party skills from the
`pegbt.skills` entry point group (each entry point names a module that registers on import)."""

from __future__ import annotations

import importlib
import warnings
from importlib.metadata import entry_points
from typing import TypeVar

from pegbt.skills.base import Skill

ENTRY_POINT_GROUP = "pegbt.skills"
LEAF_MODULES = tuple(
    f"pegbt.skills.leaves.{family}"
    for family in ("builtin", "conditions", "servo", "admittance", "perturbation", "pressing")
)

S = TypeVar("S", bound=type[Skill])

_registered: dict[str, type[Skill]] = {}
_loaded = False


def register(cls: S) -> S:
    """Class decorator: make a leaf usable in tree files under its class name."""
    name = cls.__name__
    existing = _registered.get(name)
    if existing is not None and existing is not cls:
        raise ValueError(f"skill name '{name}' is registered twice ({existing.__module__}, {cls.__module__})")
    _registered[name] = cls
    return cls


def skills() -> dict[str, type[Skill]]:
    """Every registered leaf by name (skills and conditions), loading entry points once."""
    global _loaded
    if not _loaded:
        _loaded = True
        for module in LEAF_MODULES:
            importlib.import_module(module)
        for entry in entry_points(group=ENTRY_POINT_GROUP):
            try:
                entry.load()
            except Exception as exc:  # noqa: BLE001 - a broken plug-in must not take the CLI down
                warnings.warn(f"pegbt: cannot load skills from {entry.value}: {exc}", stacklevel=2)
    return _registered
