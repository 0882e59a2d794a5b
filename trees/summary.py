"""The table a run ends with: success rate, time per stage, fallbacks entered, peak force."""

from __future__ import annotations

from collections import Counter, defaultdict

from rich.console import Group
from rich.table import Table

from pegbt.trees.result import BatchResult


def summary(batch: BatchResult) -> Group:
    episodes = batch.episodes
    n = len(episodes)
    head = Table(title=f"{batch.tree} on {batch.cell}", show_header=False)
    head.add_row("episodes", f"{n}" + (" (interrupted)" if batch.interrupted else ""))
    head.add_row("success rate", f"{batch.success_rate:.1%}" if n else "-")
    head.add_row("mean sim time", f"{batch.mean_sim_time_s:.3f} s")
    if n:
        head.add_row("mean wall time", f"{sum(e.wall_time_s for e in episodes) / n:.3f} s")
    forces = [e.peak_force_n for e in episodes if e.peak_force_n is not None]
    if forces:
        head.add_row("peak force", f"max {max(forces):.2f} N, mean {sum(forces) / len(forces):.2f} N")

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
    stages = Table(title="stages")
    for column in ("node", "episodes", "mean time [s]", "outcomes"):
        stages.add_column(column, justify="left" if column in ("node", "outcomes") else "right", overflow="fold")
    for path, count in entered.items():
        result = ", ".join(f"{k} {v}" for k, v in sorted(outcomes[path].items()))
        stages.add_row(path, str(count), f"{time_in[path] / count:.3f}", result)

    parts: list = [head, stages]
    fallbacks = Counter(path for e in episodes for path in e.fallbacks_entered)
    if fallbacks:
        table = Table(title="fallback branches entered")
        table.add_column("branch")
        table.add_column("episodes", justify="right")
        for path, count in fallbacks.items():
            table.add_row(path, str(count))
        parts.append(table)
    reasons = Counter(e.reason for e in episodes if not e.success)
    if reasons:
        table = Table(title="failures")
        table.add_column("reason")
        table.add_column("episodes", justify="right")
        for reason, count in reasons.most_common():
            table.add_row(reason, str(count))
        parts.append(table)
    return Group(*parts)
