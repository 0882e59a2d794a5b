"""The names of the capabilities a cell provides and a leaf needs, declared once: skills say what
each is (`pegbt.skills.capabilities.CAPABILITIES`), sim provides them, trees check the one against
the other. A `StrEnum`, so that a member is its name: `Capability.ARM == "arm"`, and leaves may
declare `needs = frozenset({"arm"})`; the registry refuses a name that is not one of these."""

from __future__ import annotations

from enum import StrEnum


class Capability(StrEnum):
    ARM = "arm"
    WRIST = "wrist"
    PERCEPTION = "perception"
    CAMERA = "camera"
    HAND = "hand"
    HOLDING_ARM = "holding_arm"
    LEFT_HAND = "left_hand"
