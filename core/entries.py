"""What a blackboard entry holds: its Python type, its unit dimension and, for a pose, a point or
a height, the frame it is expressed in. Leaves declare the entries they read and write with these
(`Skill.reads`/`writes`), the loader refuses a reader whose declaration disagrees with a writer's,
and the BehaviorTree.CPP export types the entry's port by it. In core, so that a declaration means
the same to the skills that make it and the trees that check it."""

from __future__ import annotations

from dataclasses import dataclass

from pegbt.core.units import DIMENSIONS

Dimension = str | tuple[str, ...] | None  # a tuple: one per component of a vector, as core.fields.Field


@dataclass(frozen=True)
class Entry:
    """One blackboard entry's meaning. `type` is what a value is an instance of (`object`: not
    declared, as a script's entries); `dimension` a core.units dimension (None: not a quantity,
    or not declared); `frame` names the frame a position or height is measured in ("world",
    "perceived hole", "tcp"; None: frameless, or not declared). Only what both sides declare is
    compared: a script, which knows no units, agrees with any reader."""

    name: str
    type: type = object
    dimension: Dimension = None
    frame: str | None = None
    doc: str = ""

    def __post_init__(self) -> None:
        dimensions = self.dimension if isinstance(self.dimension, tuple) else (self.dimension,)
        for dimension in dimensions:
            if dimension is not None and dimension not in DIMENSIONS:
                raise ValueError(f"entry '{self.name}': unknown dimension {dimension!r}")

    def conflict(self, other: Entry) -> bool:
        """Whether `other`, a declaration of the same entry, means something else: another type
        (an integer is a number), dimension or frame, where both declare one."""
        return (
            not _types_agree(self.type, other.type)
            or (self.dimension is not None and other.dimension is not None and self.dimension != other.dimension)
            or (self.frame is not None and other.frame is not None and self.frame != other.frame)
        )

    def holds(self, value: object) -> bool:
        """Whether `value` is of the declared type (an integer is a number)."""
        if isinstance(value, self.type):
            return self.type is not int or not isinstance(value, bool)
        return self.type is float and isinstance(value, int) and not isinstance(value, bool)

    def meaning(self) -> str:
        """The declaration as a message shows it: `float, length, in the perceived hole frame`."""
        parts = [getattr(self.type, "__name__", str(self.type))]
        if self.dimension is not None:
            parts.append(self.dimension if isinstance(self.dimension, str) else "/".join(dict.fromkeys(self.dimension)))
        if self.frame is not None:
            parts.append(f"in the {self.frame} frame")
        return ", ".join(parts)


def _types_agree(a: type, b: type) -> bool:
    if a is b or object in (a, b):
        return True
    if bool in (a, b):  # a flag is no number, though Python's bool is an int
        return False
    return issubclass(a, b) or issubclass(b, a) or {a, b} == {int, float}  # a count read as a number
