"""The tables a run ends with: success rate and times, time per stage, fallbacks entered, peak
force, failures grouped by node and reason. Units sit in the labels and column headers, so a
cell holds a bare number. Each table's title is a line of its own above it: a rich table title
is folded to the table's width, and a tree path in it would break over lines."""

from __future__ import annotations

from collections import Counter, defaultdict

from rich.console import Group, RenderableType
from rich.table import Table
from rich.text import Text

from pegbt.trees.failures import group_failures
from pegbt.trees.result import BatchResult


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
    stages = Table()
    for column in ("node", "episodes", "mean time [s]", "outcomes"):
        stages.add_column(Text(column), justify="left" if column in ("node", "outcomes") else "right", overflow="fold")
    for path, count in entered.items():
        result = ", ".join(f"{k} {v}" for k, v in sorted(outcomes[path].items()))
        stages.add_row(Text(path), str(count), f"{time_in[path] / count:.3f}", result)

    parts = [*_titled(f"{batch.tree} on {batch.cell}", head), *_titled("stages", stages)]
    fallbacks = Counter(path for e in episodes for path in e.fallbacks_entered)
    if fallbacks:
        table = Table()
        table.add_column("branch")
        table.add_column("episodes", justify="right")
        for path, count in fallbacks.items():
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
