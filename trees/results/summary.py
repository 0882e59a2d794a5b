"""The tables a run ends with: success rate and times, time per stage, fallbacks entered, peak
force, failures grouped by node and reason. Units sit in the labels and column headers, so a
cell holds a bare number. Each table's title is a line of its own above it: a rich table title
is folded to the table's width, and a tree path in it would break over lines."""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from collections.abc import Sequence
from dataclasses import dataclass

from rich.console import Group, RenderableType
from rich.table import Table
from rich.text import Text

from pegbt.trees.results.failures import group_failures
from pegbt.trees.results.result import BatchResult, EpisodeResult

Z95 = 1.959964  # the normal quantile of a two-sided 95 % interval


@dataclass(frozen=True)
class StageRow:
    """A node over a batch: in how many episodes it started, its mean time per such episode (all
    its activations together) and how its activations ended."""

    path: str
    episodes: int
    mean_s: float
    outcomes: Counter[str]

    def outcome_text(self) -> str:
        return ", ".join(f"{k} {v}" for k, v in sorted(self.outcomes.items()))


def stage_rows(episodes: Sequence[EpisodeResult]) -> list[StageRow]:
    """Every node that started in `episodes`, in the order nodes first started."""
    entered: dict[str, int] = defaultdict(int)
    time_in: dict[str, float] = defaultdict(float)
    outcomes: dict[str, Counter[str]] = defaultdict(Counter)
    for episode in episodes:
        for path in episode.visited():
            entered[path] += 1
        for stage in episode.stages:
            end = stage.end_s if stage.end_s is not None else episode.sim_time_s
            time_in[stage.path] += end - stage.start_s
            outcomes[stage.path][stage.status] += 1
    return [StageRow(path, count, time_in[path] / count, outcomes[path]) for path, count in entered.items()]


def fallback_rows(episodes: Sequence[EpisodeResult]) -> list[tuple[str, int]]:
    """(branch path, episodes that entered it) for each fallback branch entered, in the order
    first entered."""
    return list(Counter(path for e in episodes for path in e.fallbacks_entered).items())


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a success rate: unlike rate +- z sqrt(rate (1 - rate) / n),
    it stays inside [0, 1] and is not empty at 0 or n successes, where small batches often are."""
    if n == 0:
        return 0.0, 1.0
    rate, z2 = successes / n, z * z
    centre = (rate + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(rate * (1 - rate) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    return max(0.0, centre - half), min(1.0, centre + half)


@dataclass(frozen=True)
class PointRow:
    """One combination of a sweep: its values as written and its episodes' outcome."""

    point: dict[str, object]
    episodes: int
    successes: int
    mean_sim_time_s: float

    @property
    def rate(self) -> float:
        return self.successes / self.episodes if self.episodes else 0.0


def point_rows(episodes: Sequence[EpisodeResult]) -> list[PointRow]:
    """Each sweep combination of `episodes`, in the order they come (a sweep's results are
    sorted by combination); empty outside a sweep."""
    groups: dict[str, list[EpisodeResult]] = {}
    for episode in episodes:
        if episode.grid:
            groups.setdefault(repr(sorted(episode.grid.items())), []).append(episode)
    return [
        PointRow(
            dict(group[0].grid),
            len(group),
            sum(e.success for e in group),
            sum(e.sim_time_s for e in group) / len(group),
        )
        for group in groups.values()
    ]


def _titled(title: str, table: Table) -> list[RenderableType]:
    return [Text(title, style="bold"), table]


def summary(batch: BatchResult) -> Group:
    episodes = batch.episodes
    n = len(episodes)
    head = Table(show_header=False)
    head.add_row("episodes", f"{n}" + (" (interrupted)" if batch.interrupted else ""))
    head.add_row("success rate", f"{batch.success_rate:.1%}" if n else "-")
    head.add_row(Text("mean sim time [s]"), f"{batch.mean_sim_time_s:.3f}")  # Text: "[s]" is no markup
    if n:
        head.add_row(Text("mean wall time [s]"), f"{sum(e.wall_time_s for e in episodes) / n:.3f}")
    forces = [e.peak_force_n for e in episodes if e.peak_force_n is not None]
    if forces:
        head.add_row(Text("peak force [N]"), f"max {max(forces):.2f}, mean {sum(forces) / len(forces):.2f}")

    stages = Table()
    for column in ("node", "episodes", "mean time [s]", "outcomes"):
        stages.add_column(Text(column), justify="left" if column in ("node", "outcomes") else "right", overflow="fold")
    for row in stage_rows(episodes):
        stages.add_row(Text(row.path), str(row.episodes), f"{row.mean_s:.3f}", row.outcome_text())

    parts = [*_titled(f"{batch.tree} on {batch.cell}", head)]
    points = point_rows(episodes)
    if points:
        table = Table()
        for column in (*points[0].point, "episodes", "success rate", "95 % interval", "mean sim time [s]"):
            table.add_column(Text(column), justify="left" if column in points[0].point else "right")
        for point in points:
            low, high = wilson(point.successes, point.episodes)
            values = [Text(str(value)) for value in point.point.values()]
            table.add_row(
                *values,
                str(point.episodes),
                f"{point.rate:.1%}",
                f"{low:.1%} - {high:.1%}",
                f"{point.mean_sim_time_s:.3f}",
            )
        parts += _titled("sweep: success per combination", table)
    parts += _titled("stages", stages)
    fallbacks = fallback_rows(episodes)
    if fallbacks:
        table = Table()
        table.add_column("branch")
        table.add_column("episodes", justify="right")
        for path, count in fallbacks:
            table.add_row(Text(path), str(count))
        parts += _titled("fallback branches entered", table)
    groups = group_failures(e.reason for e in episodes if not e.success)
    if groups:
        table = Table()
        table.add_column("node")
        table.add_column("reason")
        table.add_column("episodes", justify="right")
        for group in groups:
            table.add_row(Text(group.node or "-"), Text(group.reason), str(group.episodes))  # no markup in reasons
        parts += _titled("failures (measured values that differ elided as <x>)", table)
    return Group(*parts)
