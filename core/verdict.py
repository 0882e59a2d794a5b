"""A task's verdict on an episode. In core so that cells (`pegbt.sim`) and the runner
(`pegbt.trees`) share it without importing each other."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Verdict:
    """The task's word on an episode: success, and why not."""

    success: bool
    reason: str = ""
