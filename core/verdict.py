"""How a tree ended and the task's verdict on the episode. In core so that cells (`pegbt.sim`)
and the runner (`pegbt.trees`) share them without importing each other."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum


class Outcome(StrEnum):
    """How a tree, a node or an episode ended, as the results record it: py_trees' statuses and
    BehaviorTree.CPP's SKIPPED (a precondition held, a `run_once` had run: the node did
    nothing). A `StrEnum`, so that results files hold the names (`"SUCCESS"`) and a member is
    its name: `Outcome.SUCCESS == "SUCCESS"`."""

    SUCCESS = "SUCCESS"
    FAILURE = "FAILURE"
    RUNNING = "RUNNING"  # cut short: the time limit, the task or an error ended the episode
    INVALID = "INVALID"  # never ticked
    SKIPPED = "SKIPPED"


@dataclass(frozen=True)
class Verdict:
    """The task's word on an episode: success, and why not."""

    success: bool
    reason: str = ""
