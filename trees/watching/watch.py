"""What a person watching an episode sees, kept as it ticks: each node's status, the running
path, sim time, and the wrist wrench and insertion depth with their recent history. One
observer (docs/design.md, "Observers") that the terminal's live view (`trees/watching/live.py`) and the
video (`trees/watching/video.py`) both draw from, so that the two show the same thing.

It only reads: the status changes the TickWatcher reports, `wrist.wrench()` and the task's
`metrics()` (the trace reads the same, and neither draws noise or steps anything), so an episode
watched is bit-identical to one not watched."""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np
from py_trees.common import Status

from pegbt.trees.engine.cell_contract import Episode
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.engine.spec import CONDITION_MODIFIERS, NodeSpec
from pegbt.trees.results.result import EpisodeResult

HISTORY = 4096  # samples kept for the plots: 33 s of 8 ms ticks, bounded for any episode


class Watch(Observer[Episode]):
    """The state of the episode now. `statuses` maps a node's path to its latest status (absent:
    not ticked yet); `time` is the sim time of the last tick or control period; `wrench` and
    `depth` the latest sample (None where the cell has no wrist, or its task no depth);
    `history` (t, |force|, depth) per sample, the last HISTORY of them."""

    def __init__(self) -> None:
        self.statuses: dict[str, Status] = {}
        self.time = 0.0
        self.time_limit = 0.0
        self.wrench: np.ndarray | None = None
        self.depth: float | None = None
        self.history: deque[tuple[float, float, float]] = deque(maxlen=HISTORY)
        self.root: NodeSpec | None = None
        self.outcome: str = ""  # how the episode ended, once it has
        self._wrist: Any = None

    def episode_started(self, run: Run[Episode]) -> None:
        self.root = run.tree.root
        self.time_limit = run.episode.time_limit
        self._wrist = run.episode.capabilities.get("wrist")
        self._sample(run)

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        self.statuses[path] = new
        self.time = now

    def advanced(self, run: Run[Episode]) -> None:
        self._sample(run)

    def episode_ended(self, run: Run[Episode], result: EpisodeResult) -> None:
        self.outcome = result.status + (f": {result.reason}" if result.reason else "")

    def _sample(self, run: Run[Episode]) -> None:
        self.time = run.ctx.clock.time
        if self._wrist is not None:
            self.wrench = np.asarray(self._wrist.wrench(), dtype=float)
        depth = run.episode.task.metrics().get("depth")
        self.depth = None if depth is None else float(depth)
        force = float(np.linalg.norm(self.wrench[:3])) if self.wrench is not None else float("nan")
        self.history.append((self.time, force, float("nan") if self.depth is None else self.depth))

    def running_path(self) -> str:
        """The deepest running node's path (the leaf at work), or '' when none runs."""
        running = [path for path, status in self.statuses.items() if status is Status.RUNNING]
        return max(running, key=lambda path: (path.count("/"), len(path)), default="")


def guards(node: NodeSpec) -> list[NodeSpec]:
    """The condition nodes (guards, preconditions) a node carries, as the tree shows them."""
    return [m.value for m in node.modifiers if m.kind in CONDITION_MODIFIERS]
