"""The skill registry: the names a tree file may use under `skill:` and `condition:`, as an
object handed to the loader (BehaviorTree.CPP's factory), never a module-global table.

Leaf modules mark their classes with `@register`; a registry takes them in by module:
`SkillRegistry.default()` holds this project's leaf families and every module named by the
`pegbt.skills` entry point group (`[project.entry-points."pegbt.skills"] mine = "my_pkg.skills"`;
an entry point may also name a function `my_pkg.skills:install`, called with the registry).
Tests build their own: `SkillRegistry.default().with_skills(Probe)`.
"""

from __future__ import annotations

import importlib
import sys
import warnings
from collections.abc import Iterable, Iterator
from importlib.metadata import entry_points
from typing import TypeVar

from pegbt.core.capability_names import Capability
from pegbt.core.units import UnitError
from pegbt.skills.base import Skill

ENTRY_POINT_GROUP = "pegbt.skills"
LEAF_MODULES = tuple(
    f"pegbt.skills.leaves.{family}"
    for family in (
        "builtin",
        "script",
        "conditions",
        "servo",
        "admittance",
        "perturbation",
        "pressing",
        "demonstration",
        "hand",
        "vision",
        "adjustment",
        "assembly_angle",
        "holding",
    )
)

S = TypeVar("S", bound=type[Skill])

_MARK = "pegbt_registered"  # set on the class itself by @register: a subclass is not marked


def register(cls: S) -> S:
    """Class decorator: mark a leaf for the registries that take in its module. It is used in
    tree files under its class name. The mark is on the class: no table outside the registries."""
    setattr(cls, _MARK, True)
    return cls


def marked(prefix: str = "") -> Iterator[type[Skill]]:
    """The leaves `@register` marked in the imported modules named `prefix` or below it (every
    imported module: ""), module by module in import order, each in the order it defines them."""
    for name, module in list(sys.modules.items()):
        if prefix and name != prefix and not name.startswith(prefix + "."):
            continue
        for value in list(vars(module).values()):
            # type(), not isinstance(): a foreign module's lazy proxy must not be asked its __class__
            if issubclass(type(value), type) and vars(value).get(_MARK) and value.__module__ == name:
                yield value


def leaves_providing(capability: str) -> list[type[Skill]]:
    """The leaves marked so far (those of imported modules) that provide `capability`
    (`Skill.provides`): what a diagnostic suggests putting in a tree."""
    return sorted({cls for cls in marked() if capability in cls.provides}, key=lambda cls: cls.__name__)


class SkillRegistry:
    """Leaf classes by the name tree files use (skills and conditions share one namespace)."""

    def __init__(self, skills: Iterable[type[Skill]] = ()) -> None:
        self._skills: dict[str, type[Skill]] = {}
        # plug-ins that failed to load: entry point -> why, which an unknown-skill error names
        self.broken: dict[str, str] = {}
        for cls in skills:
            self.add(cls)

    @classmethod
    def default(cls) -> SkillRegistry:
        """This project's leaves and the third-party ones of the `pegbt.skills` entry points."""
        registry = cls()
        for module in LEAF_MODULES:
            registry.add_module(module)
        for entry in entry_points(group=ENTRY_POINT_GROUP):
            try:
                if entry.attr:
                    entry.load()(registry)
                else:
                    registry.add_module(entry.module)
            except Exception as exc:  # noqa: BLE001 - a broken plug-in must not take the CLI down
                cause = f"{type(exc).__name__}: {exc}".splitlines()[0]
                registry.broken[f"{entry.name} ({entry.value})"] = cause
                warnings.warn(f"pegbt: skill plug-in {entry.name} ({entry.value}) not loaded: {cause}", stacklevel=2)
        return registry

    def add(self, cls: type[Skill], name: str | None = None) -> type[Skill]:
        """Add `cls` under `name` (default its class name). Raises ValueError for a name taken by
        another class, or for a default that its own field refuses: a tree that leaves the
        parameter out would otherwise tick with a value no tree file may write."""
        name = name or cls.__name__
        existing = self._skills.get(name)
        if existing is not None and existing is not cls:
            raise ValueError(f"skill name '{name}' is registered twice ({existing.__module__}, {cls.__module__})")
        unknown = sorted(set(cls.needs | cls.provides) - set(Capability))
        if unknown:  # a misspelt capability would be one no cell provides, found only at validate
            raise ValueError(
                f"skill '{name}': no capability {', '.join(map(repr, unknown))}; one of {', '.join(Capability)}"
            )
        for param, spec in cls.params.items():
            if spec.required or spec.default is None:  # None: an optional parameter left unset
                continue
            try:
                spec.coerce(spec.default)
            except UnitError as exc:
                raise ValueError(f"skill '{name}': parameter '{param}': default {spec.default!r}: {exc}") from None
        self._skills[name] = cls
        return cls

    def add_module(self, module: str) -> None:
        """Import `module` and add every leaf it or its submodules marked with `@register`."""
        importlib.import_module(module)
        for cls in marked(module):
            self.add(cls)

    def with_skills(self, *classes: type[Skill]) -> SkillRegistry:
        """A copy with `classes` added: a test's own leaves, leaving this registry as it was."""
        copy = SkillRegistry()
        copy._skills, copy.broken = dict(self._skills), dict(self.broken)
        for cls in classes:
            copy.add(cls)
        return copy

    def get(self, name: str) -> type[Skill] | None:
        return self._skills.get(name)

    def __contains__(self, name: object) -> bool:
        return name in self._skills

    def __iter__(self) -> Iterator[str]:
        return iter(self._skills)

    def __len__(self) -> int:
        return len(self._skills)

    def items(self) -> Iterator[tuple[str, type[Skill]]]:
        return iter(self._skills.items())
