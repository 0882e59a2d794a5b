"""Episodes per hour with each batch backend on this machine, and Ray's own costs.

- throughput: `--episodes` physics episodes (the round-hole tree on its cell, seeds 0..N-1)
  through `run_batch` with the process pool of 1 and 2 workers and a local Ray instance of 2
  CPUs; the rate over the whole batch as a user meets it (pool start-up included, Ray's
  start-up not: it is measured on its own), and whether the results equal the serial run's.
- Ray start-up: `ray.init(num_cpus=2)` until the first task's result is back, and shutdown.
- per-episode overhead: `--tiny` episodes of a clock-cell tree that take about a millisecond,
  serially in this process, in the pool of 2 and on Ray: what each adds per episode.

Other work may share the machine: each figure carries the load average (`os.getloadavg`) before
and after it, and `uptime` is recorded. `python -m benchmarks.batch_backends [--episodes N]
[--tiny M]`; results in benchmarks/results/batch_backends.json."""

from __future__ import annotations

import argparse
import logging
import os
import subprocess
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from benchmarks._common import write_result
from pegbt.trees.results.result import BatchResult
from pegbt.trees.runs.batch import RunRequest, run_batch

ROOT = Path(__file__).resolve().parents[1]
PHYSICS = RunRequest(str(ROOT / "trees" / "round_hole_insertion.yaml"))
TINY = RunRequest(str(ROOT / "examples" / "logic.yaml"), cell_params={"time_limit": 0.3})


def _load() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()]


def _measured(run: Callable[[], Any]) -> tuple[Any, dict[str, Any]]:
    before = _load()
    started = time.perf_counter()
    value = run()
    wall = time.perf_counter() - started
    return value, {"wall_s": round(wall, 3), "load_before": before, "load_after": _load()}


def _plain(batch: BatchResult) -> list[dict[str, Any]]:
    return [{k: v for k, v in e.to_json().items() if k != "wall_time_s"} for e in batch.episodes]


def _rate(count: int, figure: dict[str, Any]) -> dict[str, Any]:
    return figure | {"episodes": count, "episodes_per_hour": round(count / figure["wall_s"] * 3600)}


def _start_ray(ray: Any) -> int:
    """A local instance as `--backend ray` starts one, up to the first task's result."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level=logging.WARNING)
    return ray.get(ray.remote(_nothing).remote())


def _nothing() -> int:
    return 0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=8, help="physics episodes per backend")
    parser.add_argument("--tiny", type=int, default=300, help="millisecond episodes per backend, for the overhead")
    parser.add_argument("--out", help="the JSON (default benchmarks/results/batch_backends.json)")
    args = parser.parse_args()
    import ray

    seeds = range(args.episodes)
    serial, one = _measured(lambda: run_batch(PHYSICS, seeds))
    pool, two = _measured(lambda: run_batch(PHYSICS, seeds, workers=2))
    _, start = _measured(lambda: _start_ray(ray))
    on_ray, on_ray_figure = _measured(lambda: run_batch(PHYSICS, seeds, backend="ray"))
    tiny_ray, tiny_ray_figure = _measured(lambda: run_batch(TINY, range(args.tiny), backend="ray"))
    _, stop = _measured(ray.shutdown)
    tiny_serial, tiny_serial_figure = _measured(lambda: run_batch(TINY, range(args.tiny)))
    tiny_pool, tiny_pool_figure = _measured(lambda: run_batch(TINY, range(args.tiny), workers=2))

    def per_episode(figure: dict[str, Any]) -> dict[str, Any]:
        return figure | {"episodes": args.tiny, "ms_per_episode": round(figure["wall_s"] / args.tiny * 1e3, 3)}

    serial_ms = tiny_serial_figure["wall_s"] / args.tiny * 1e3
    data = {
        "uptime": subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip(),
        "physics": {
            "tree": "trees/round_hole_insertion.yaml on round_hole",
            "mean_sim_time_s": round(serial.mean_sim_time_s, 3),
            "success_rate": serial.success_rate,
            "pool_1_worker": _rate(args.episodes, one),
            "pool_2_workers": _rate(args.episodes, two),
            "ray_local_2_cpus": _rate(args.episodes, on_ray_figure),
            "identical_results": _plain(serial) == _plain(pool) == _plain(on_ray),
        },
        "ray_startup": {"init_and_first_task": start, "shutdown": stop},
        "per_episode_overhead": {
            "tree": "examples/logic.yaml on clock, time_limit 0.3 s",
            "serial_in_process": per_episode(tiny_serial_figure),
            "pool_2_workers": per_episode(tiny_pool_figure),
            "ray_local_2_cpus": per_episode(tiny_ray_figure),
            "ray_minus_serial_ms": round(tiny_ray_figure["wall_s"] / args.tiny * 1e3 - serial_ms, 3),
            "identical_results": _plain(tiny_serial) == _plain(tiny_pool) == _plain(tiny_ray),
        },
    }
    print(write_result("batch_backends", data, args.out))


if __name__ == "__main__":
    main()
