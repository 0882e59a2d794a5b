"""The shipped trees on the UR5e arm against the floating end effector: success rate, mean
simulated time of the successes, the failure reasons, and the throughput (x real time: simulated
seconds per wall-clock second of the whole batch) of each embodiment; and the cost of one
physics step on each embodiment, with the Python controller's share on the arms.

    python -m benchmarks.embodiments [--episodes 100] [--seed 0] [--workers 2]

Each tree runs on its own cell, with `embodiment.kind` set by `--cell-param` (the arm's default
base at the world origin reaches every shipped fixture); dual_ur5e on the two cells whose part a
second arm holds in the papers. Writes
benchmarks/results/embodiments.json and benchmarks/results/history/embodiments_table.md.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from benchmarks._common import HISTORY, machine, publish
from pegbt.sim import load_cell
from pegbt.trees.cli.console import console, episode_progress
from pegbt.trees.results.failures import group_failures
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.runs.batch import RunRequest, run_batch

ROOT = Path(__file__).resolve().parents[1]
TABLE = HISTORY / "embodiments_table.md"
KINDS = ("floating", "ur5e", "dual_ur5e")
# each tree on its own cell; dual_ur5e where the paper's part sits in a second arm's hold (the
# cells with a compliant mount: 001's keyhole, 004's lock)
TREES = {
    "round_hole_insertion": ("floating", "ur5e"),
    "cranfield_insertion": ("floating", "ur5e"),
    "perturbation_insertion": KINDS,
    "lock_insertion": KINDS,
}


def step_cost(kind: str, steps: int = 4000) -> dict[str, float]:
    """Microseconds per physics step of the round_hole cell holding still at its start (no
    contact), the whole step and, on the arms, the controllers' `before_step` alone."""
    episode = load_cell("round_hole", {"embodiment.kind": kind}).episode(0)
    model, data, controllers = episode.model, episode.data, episode.physics.controllers
    episode.capabilities["arm"].hold()
    controller_time = 0.0
    start = time.perf_counter()
    for _ in range(steps):
        if not controllers:
            mujoco.mj_step(model, data)
            continue
        mujoco.mj_step1(model, data)
        before = time.perf_counter()
        for controller in controllers:
            controller.before_step()
        controller_time += time.perf_counter() - before
        mujoco.mj_step2(model, data)
    total = time.perf_counter() - start
    assert np.isfinite(data.qpos).all()
    return {
        "step_us": 1e6 * total / steps,
        "controller_us": 1e6 * controller_time / steps,
        "x_real_time": steps * model.opt.timestep / total,
    }


def summarise(episodes: list[EpisodeResult]) -> dict[str, Any]:
    successes = [e for e in episodes if e.success]
    sim, wall = sum(e.sim_time_s for e in episodes), sum(e.wall_time_s for e in episodes)
    groups = group_failures(e.reason for e in episodes if not e.success)  # numbers elided as `pegbt run` does
    return {
        "episodes": len(episodes),
        "successes": len(successes),
        "success_rate": len(successes) / len(episodes),
        "mean_time_s": statistics.fmean(e.sim_time_s for e in successes) if successes else None,
        "sim_time_s": sim,
        "wall_time_s": wall,
        "x_real_time": sim / wall if wall > 0 else None,
        "failures": {f"{g.node}: {g.reason}" if g.node else g.reason: g.episodes for g in groups[:5]},
    }


def markdown(summary: dict[str, Any], command: str) -> str:
    lines = [
        "# Shipped trees on the UR5e arm and the floating end effector",
        "",
        f"`{command}` on {summary['machine']['cores']} cores, seeds {summary['seeds']}; mean time of the "
        "successes in simulated seconds; x real time is simulated over wall-clock seconds of the episodes.",
        "",
        "| tree | embodiment | success | mean time [s] | x real time |",
        "|---|---|---|---|---|",
    ]
    for row in summary["runs"]:
        mean = f"{row['mean_time_s']:.2f}" if row["mean_time_s"] is not None else "-"
        rate = f"{row['successes']}/{row['episodes']} ({100 * row['success_rate']:.0f} %)"
        lines.append(f"| {row['tree']} | {row['embodiment']} | {rate} | {mean} | {row['x_real_time']:.1f} |")
    lines += [
        "",
        "Cost of one physics step (1 ms) on the round_hole cell holding still, no contact, one process:",
        "",
        "| embodiment | step [us] | of which Python controller [us] | x real time |",
        "|---|---|---|---|",
    ]
    for kind, cost in summary["step_cost"].items():
        lines.append(f"| {kind} | {cost['step_us']:.1f} | {cost['controller_us']:.1f} | {cost['x_real_time']:.1f} |")
    lines += ["", "Most frequent failure reasons:", ""]
    for row in summary["runs"]:
        for reason, count in row["failures"].items():
            lines.append(f"- {row['tree']} on {row['embodiment']}: {count} x `{reason}`")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0, help="first seed")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--trees", nargs="*", default=list(TREES), choices=list(TREES))
    parser.add_argument("--out", help="JSON path (default benchmarks/results/embodiments.json)")
    parser.add_argument("--table", default=str(TABLE), help="markdown table path ('' for none)")
    args = parser.parse_args(argv)
    seeds = list(range(args.seed, args.seed + args.episodes))
    runs = []
    with episode_progress(console(stderr=True)) as progress:
        total = len(seeds) * sum(len(TREES[tree]) for tree in args.trees)
        task = progress.add_task("run", total=total, ok=0)
        successes = 0

        def advance(result: EpisodeResult) -> None:
            nonlocal successes
            successes += result.success
            progress.update(task, advance=1, ok=successes)

        for tree in args.trees:
            for kind in TREES[tree]:
                request = RunRequest(str(ROOT / "trees" / f"{tree}.yaml"), cell_params={"embodiment.kind": kind})
                batch = run_batch(request, seeds, workers=args.workers, on_result=advance)
                runs.append({"tree": tree, "embodiment": kind, **summarise(batch.episodes)})
    costs = {kind: step_cost(kind) for kind in KINDS}
    summary = {"seeds": f"{seeds[0]}-{seeds[-1]}", "machine": machine(), "runs": runs, "step_cost": costs}
    publish("embodiments", summary, markdown, argv, args.out, args.table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
