"""What one episode and one batch produced, as the `--json` output and the tests see it."""

from __future__ import annotations

import fnmatch
from dataclasses import asdict, dataclass, field
from typing import Any

from pegbt.core.verdict import Outcome

TIME_DECIMALS = 6  # a microsecond: finer than any control period, coarse enough to hide float noise


def _time(value: float | None) -> float | None:
    """A time as stored: 1.504, not 1.5040000000000002 (sums of control periods)."""
    return None if value is None else round(value, TIME_DECIMALS)


@dataclass
class Stage:
    """One activation of a node: from the tick it started to the tick it stopped."""

    path: str
    status: str  # final status: SUCCESS, FAILURE, INVALID (stopped), RUNNING (never finished)
    start_s: float
    end_s: float | None = None
    reason: str = ""


@dataclass
class EpisodeResult:
    """One episode. `status` is the task's verdict (docs/design.md, "The loop"): a tree can
    succeed without the task agreeing (SUCCESS with the peg not in), so the tree's own final
    status is kept beside it in `tree_status`: SUCCESS, FAILURE, RUNNING when the episode was
    cut short (time limit, the task ended it, an error), INVALID when it never ticked."""

    seed: int
    status: Outcome  # SUCCESS or FAILURE; SKIPPED where the root was skipped
    reason: str
    sim_time_s: float
    wall_time_s: float
    tree_status: Outcome = Outcome.INVALID
    stages: list[Stage] = field(default_factory=list)
    fallbacks_entered: list[str] = field(default_factory=list)
    peak_force_n: float | None = None
    grid: dict[str, Any] = field(default_factory=dict)  # a sweep's combination: cell parameter path -> value
    trace: list[dict[str, Any]] = field(default_factory=list)  # written by --trace, not --json

    @property
    def success(self) -> bool:
        return self.status == Outcome.SUCCESS

    def visited(self, pattern: str = "*") -> list[str]:
        """Paths of the nodes that started, in the order they first started, matching a glob."""
        seen: dict[str, None] = {}
        for stage in self.stages:
            if fnmatch.fnmatchcase(stage.path, pattern):
                seen.setdefault(stage.path)
        return list(seen)

    def stages_of(self, pattern: str) -> list[Stage]:
        return [s for s in self.stages if fnmatch.fnmatchcase(s.path, pattern)]

    def to_json(self) -> dict[str, Any]:
        data = asdict(self)
        del data["trace"]
        if not self.grid:
            del data["grid"]  # outside a sweep the episode record stays as it was
        data["sim_time_s"], data["wall_time_s"] = _time(self.sim_time_s), _time(self.wall_time_s)
        data["stages"] = [
            {"path": s.path, "status": s.status, "start_s": _time(s.start_s), "end_s": _time(s.end_s)}
            for s in self.stages
        ]
        return data

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> EpisodeResult:
        """An episode read back from a results file (`pegbt run --resume`); raises KeyError or
        TypeError on a record that is not one."""
        fields = {k: data[k] for k in ("seed", "reason", "sim_time_s", "wall_time_s")}
        episode = cls(
            **fields, status=Outcome(data["status"]), tree_status=Outcome(data.get("tree_status", Outcome.INVALID))
        )
        episode.stages = [Stage(**s) for s in data.get("stages", [])]
        episode.fallbacks_entered = list(data.get("fallbacks_entered", []))
        episode.peak_force_n = data.get("peak_force_n")
        episode.grid = data.get("grid", {})
        if not isinstance(episode.seed, int):
            raise TypeError("seed is not an integer")
        if not isinstance(episode.grid, dict):
            raise TypeError("grid is not a mapping")
        return episode


@dataclass
class BatchResult:
    tree: str
    cell: str
    episodes: list[EpisodeResult]
    interrupted: bool = False
    config: dict[str, Any] = field(default_factory=dict)  # how to run it again (`trees/provenance.py`)

    @property
    def success_rate(self) -> float:
        return sum(e.success for e in self.episodes) / len(self.episodes) if self.episodes else 0.0

    @property
    def mean_sim_time_s(self) -> float:
        return sum(e.sim_time_s for e in self.episodes) / len(self.episodes) if self.episodes else 0.0

    def to_json(self) -> dict[str, Any]:
        return {
            "tree": self.tree,
            "cell": self.cell,
            "episodes": [e.to_json() for e in self.episodes],
            "success_rate": self.success_rate,
            "mean_sim_time_s": _time(self.mean_sim_time_s),
            "interrupted": self.interrupted,
            "config": self.config,
        }
