"""What `--rerun` costs per tick, and how large a trace is per episode, plain and compact.

    python -m benchmarks.rerun_recording [--episodes 8] [--repeats 3] [--tree trees/lock_insertion.yaml] [--out FILE]

For each seed the episode is run, alternately, without a trace, with the trace (`--trace`)
and with the trace and what a recording needs (`--rerun`: pegbt.trees.watching.scene_trace); the
recording is then written from the records (pegbt.trees.watching.rerun_log), as `pegbt run --rerun`
does after each episode. Per tick: the median over the repeats of each episode's CPU time
(`time.process_time`, every thread of this process: rerun-sdk encodes and writes in threads of
its own) divided by its control periods, then the mean over the episodes. CPU time rather than
wall time, because the machine is shared: another process's load lengthens the wall time of
whichever variant it falls on, not this process's CPU time. Sizes per episode: the
records as JSON Lines and as the compact form (`.gz`, pegbt.trees.results.trace_file), and the .rrd.
The machine is shared: the load average is recorded beside the figures.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from benchmarks._common import publish
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.results.results_file import episode_records
from pegbt.trees.results.trace_file import encode
from pegbt.trees.runs.batch import RunRequest, open_request
from pegbt.trees.watching.rerun_log import RerunLog

VARIANTS = ("plain", "trace", "scene")


def measure(tree_file: str, seeds: Sequence[int], repeats: int) -> dict[str, Any]:
    tree, cell = open_request(RunRequest(tree_file))
    run_episode(tree, cell, seeds[0], scene=True)  # warm: imports, the model's first copy, rerun's
    with tempfile.TemporaryDirectory() as folder, RerunLog("warm", Path(folder) / "warm.rrd") as log:
        log.add([{"type": "status", "seed": 0, "t": 0.0, "path": "/a", "old": "INVALID", "new": "RUNNING"}])
    per_tick: dict[str, list[float]] = {name: [] for name in (*VARIANTS, "rerun_write")}
    sizes: dict[str, list[int]] = {k: [] for k in ("trace_json", "trace_gz", "scene_json", "scene_gz", "rrd")}
    ticks_per_episode = []
    for seed in seeds:
        walls: dict[str, list[float]] = {name: [] for name in per_tick}
        for _ in range(repeats):
            results = {}
            for variant in VARIANTS:  # alternately, so that a change in the load falls on all three
                start = time.process_time()
                results[variant] = run_episode(tree, cell, seed, trace=variant != "plain", scene=variant == "scene")
                walls[variant].append(time.process_time() - start)
            records = episode_records(results["scene"])
            with tempfile.TemporaryDirectory() as folder:
                rrd = Path(folder) / "episode.rrd"
                start = time.process_time()
                with RerunLog("benchmark", rrd) as log:
                    log.add(records)
                walls["rerun_write"].append(time.process_time() - start)
                rrd_size = rrd.stat().st_size
        ticks = sum(r["type"] == "sample" for r in results["trace"].trace) - 1  # one sample per period, and the start
        ticks_per_episode.append(ticks)
        for name, values in walls.items():
            per_tick[name].append(1e6 * statistics.median(values) / ticks)
        trace = episode_records(results["trace"])
        sizes["trace_json"].append(len(encode("t.jsonl", trace)))
        sizes["trace_gz"].append(len(encode("t.jsonl.gz", trace)))
        sizes["scene_json"].append(len(encode("t.jsonl", records)))
        sizes["scene_gz"].append(len(encode("t.jsonl.gz", records)))
        sizes["rrd"].append(rrd_size)
    mean = {name: statistics.mean(values) for name, values in per_tick.items()}
    return {
        "tree": tree_file,
        "seeds": [seeds[0], seeds[-1]],
        "repeats": repeats,
        "ticks_per_episode_mean": statistics.mean(ticks_per_episode),
        "per_tick_us": mean,
        "rerun_cost_per_tick_us": {
            "recording_in_the_episode": mean["scene"] - mean["plain"],
            "of_which_the_plain_trace": mean["trace"] - mean["plain"],
            "writing_the_rrd": mean["rerun_write"],
            "total": mean["scene"] - mean["plain"] + mean["rerun_write"],
        },
        "bytes_per_episode_mean": {name: statistics.mean(values) for name, values in sizes.items()},
    }


def markdown(summary: dict[str, Any], command: str) -> str:
    cost, size = summary["rerun_cost_per_tick_us"], summary["bytes_per_episode_mean"]
    plain = summary["per_tick_us"]["plain"]
    load = ", ".join(f"{v:.2f}" for v in summary["load_average"])
    return "\n".join(
        [
            f"# --rerun cost and trace size ({Path(summary['tree']).name}, seeds {summary['seeds'][0]}-"
            f"{summary['seeds'][1]}, {summary['ticks_per_episode_mean']:.0f} ticks an episode)",
            "",
            f"`{command}`; load average at the end {load} (shared machine).",
            "",
            "| per tick | us |",
            "|---|---:|",
            f"| the episode, no trace | {plain:.0f} |",
            f"| --trace adds | {cost['of_which_the_plain_trace']:.0f} |",
            f"| --rerun's records add (trace included) | {cost['recording_in_the_episode']:.0f} |",
            f"| writing the .rrd | {cost['writing_the_rrd']:.0f} |",
            f"| --rerun in all | {cost['total']:.0f} |",
            "",
            "| per episode | kB |",
            "|---|---:|",
            f"| trace, JSON Lines | {size['trace_json'] / 1e3:.0f} |",
            f"| trace, compact (.gz) | {size['trace_gz'] / 1e3:.0f} |",
            f"| trace with --rerun's records, JSON Lines | {size['scene_json'] / 1e3:.0f} |",
            f"| trace with --rerun's records, compact (.gz) | {size['scene_gz'] / 1e3:.0f} |",
            f"| the .rrd | {size['rrd'] / 1e3:.0f} |",
            "",
        ]
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tree", default="trees/lock_insertion.yaml")
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", help="the JSON (default benchmarks/results/rerun_recording.json)")
    args = parser.parse_args(argv)
    summary = measure(args.tree, range(args.seed, args.seed + args.episodes), args.repeats)
    summary["load_average"] = list(os.getloadavg())
    publish("rerun_recording", summary, markdown, argv, args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
