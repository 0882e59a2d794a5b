"""Tables I-IV of 003 on the Cranfield cells: success with and without the exception strategies.

Groups of N episodes (default 50) at random plate poses (the cells' `random:` ranges), round peg
(`cranfield`) and square peg (`cranfield_square`), perception error bound 0, 2 and 5 mm (the
cell's model scaled: std 0.2 e at the workspace centre, 0.7 e at its edge, clipped at e), with the
exception branch of trees/cranfield_insertion.yaml and with it removed (substituted by a leaf
that fails). Per group: success rate, mean simulated time of the successes, the mean time the
exception branch took where it ran, and which branch inserted the peg. Writes
benchmarks/results/exception_strategies.json and benchmarks/results/history/exception_strategies_table.md.

`--search` picks the search: stochastic_search (003 eq. 18, random increments), stochastic_points
(pegbt's points in the circle) or spiral_search; `--errors` the error bounds (mm); `--seed` the
first seed of every group (development used 0-49; report a fresh block); `--out` elsewhere than
benchmarks/results/ (no table then).

    python -m benchmarks.exception_strategies [--episodes 50] [--workers 2] [--search stochastic_search]
        [--errors 0 2 5] [--seed S]
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from benchmarks._common import HISTORY, write_result

ROOT = Path(__file__).resolve().parents[1]
TREE = str(ROOT / "trees" / "cranfield_insertion.yaml")
TABLE = HISTORY / "exception_strategies_table.md"
RECOVER = "/cranfield/nominal_or_exceptions/recover"
BRANCHES = f"{RECOVER}/exception_strategies"
PEGS = {"round": "cranfield", "square": "cranfield_square"}
ERRORS_MM = (0.0, 2.0, 5.0)

_opened: dict[tuple, tuple] = {}


def perception(error_mm: float) -> dict[str, float]:
    e = error_mm * 1e-3
    return {
        "sensors.perception.error_centre": 0.2 * e,
        "sensors.perception.error_edge": 0.7 * e,
        "sensors.perception.error_max": e,
    }


def _episode(job: tuple[str, float, bool, str, int]) -> dict[str, Any]:
    """One episode in a worker: the tree and cell are built once per process and group."""
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.engine.runner import run_episode
    from pegbt.trees.engine.standins import StandIn
    from pegbt.trees.runs.cell_choice import open_cell

    cell_name, error_mm, exceptions, search, seed = job
    key = (cell_name, error_mm, search)
    if key not in _opened:
        _opened[key] = (load_tree(TREE, {"search": search}), open_cell(cell_name, perception(error_mm)))
    tree, cell = _opened[key]
    removed = () if exceptions else ((BRANCHES, StandIn.fail(reason="exception strategies removed")),)
    result = run_episode(tree, cell, seed, removed)
    recover = result.stages_of(RECOVER)
    succeeded = [
        s.path.rsplit("/", 1)[1]
        for s in result.stages_of(f"{BRANCHES}/*")
        if s.status == "SUCCESS" and s.path.rsplit("/", 1)[0] == BRANCHES  # the branch, not its leaves
    ]
    branch = "nominal" if not recover else (succeeded[0] if succeeded else "none")
    exception_time_s: float | None = None
    if recover and exceptions:
        end_s = recover[0].end_s
        assert end_s is not None  # the runner ends every stage when it stops the tree
        exception_time_s = end_s - recover[0].start_s
    return {
        "seed": seed,
        "success": result.status == "SUCCESS",
        "sim_time_s": result.sim_time_s,
        "exception_time_s": exception_time_s,
        "branch": branch if result.status == "SUCCESS" else "failed",
        "reason": result.reason,
        "peak_force_n": result.peak_force_n,
    }


def summarise(episodes: list[dict[str, Any]]) -> dict[str, Any]:
    wins = [e for e in episodes if e["success"]]
    extra = [e["exception_time_s"] for e in episodes if e["exception_time_s"] is not None]
    branches: dict[str, int] = {}
    for e in episodes:
        branches[e["branch"]] = branches.get(e["branch"], 0) + 1
    return {
        "episodes": len(episodes),
        "success_rate": len(wins) / len(episodes),
        "mean_time_s": sum(e["sim_time_s"] for e in wins) / len(wins) if wins else None,
        "mean_exception_time_s": sum(extra) / len(extra) if extra else None,
        "branches": branches,
        "peak_force_n": max((e["peak_force_n"] or 0.0) for e in episodes),
    }


def markdown(groups: list[dict[str, Any]], command: str, wall_s: float, load: str) -> str:
    def num(value: float | None, fmt: str) -> str:
        return "-" if value is None else format(value, fmt)

    lines = [
        f"Measured by `{command}` ({wall_s:.0f} s wall on a shared 2-core machine, load average {load} at the "
        "start). Times are simulated seconds; 'exception time' is the mean "
        "duration of the recovery branch (exception strategies and the second insertion) where it ran.",
        "",
        "| peg | error | exceptions | success | mean time (s) | exception time (s) | branch that inserted |",
        "|---|---|---|---|---|---|---|",
    ]
    for g in groups:
        s = g["summary"]
        branches = ", ".join(f"{k} {v}" for k, v in sorted(s["branches"].items()))
        lines.append(
            f"| {g['peg']} | {g['error_mm']:g} mm | {'with' if g['exceptions'] else 'without'} | "
            f"{100 * s['success_rate']:.0f} % ({s['episodes']}) | {num(s['mean_time_s'], '.1f')} | "
            f"{num(s['mean_exception_time_s'], '.1f')} | {branches} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=50, help="episodes per group (003: 50)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--search", default="stochastic_search", choices=("stochastic_search", "stochastic_points", "spiral_search")
    )
    parser.add_argument("--errors", type=float, nargs="+", default=list(ERRORS_MM), help="error bounds, mm")
    parser.add_argument("--seed", type=int, default=0, help="first seed of every group")
    parser.add_argument("--out", default=None, help="JSON path (default benchmarks/results/); no table then")
    args = parser.parse_args(argv)

    grid = [(peg, e, x) for peg in PEGS for e in args.errors for x in (False, True)]
    seeds = range(args.seed, args.seed + args.episodes)
    jobs = [(PEGS[peg], e, x, args.search, seed) for peg, e, x in grid for seed in seeds]
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    command = " ".join(["python -m benchmarks.exception_strategies", *(sys.argv[1:] if argv is None else argv)])
    started = time.monotonic()
    with ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        results = list(pool.map(_episode, jobs, chunksize=max(1, args.episodes // 2)))
    wall_s = time.monotonic() - started
    groups = []
    for i, (peg, e, x) in enumerate(grid):
        episodes = results[i * args.episodes : (i + 1) * args.episodes]
        groups.append({"peg": peg, "error_mm": e, "exceptions": x, "summary": summarise(episodes), "runs": episodes})
    path = write_result(
        "exception_strategies",
        {
            "command": command,
            "episodes_per_group": args.episodes,
            "seed": args.seed,
            "search": args.search,
            "wall_s": wall_s,
            "groups": groups,
        },
        args.out,
    )
    table = markdown(groups, command, wall_s, load)
    print(table)
    if args.out is None:
        TABLE.write_text(table)
    print(f"wrote {path}" + ("" if args.out else f" and {TABLE}"))


if __name__ == "__main__":
    main()
