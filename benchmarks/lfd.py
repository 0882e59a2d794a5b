"""003 Tables I-II and sec. 5 for learning from a demonstration on the Cranfield cells.

Groups of N episodes (default 50) at random plate poses, round peg (`cranfield`) and square peg
(`cranfield_square`), perception error as the cell sets it (1 mm std at the workspace centre,
3.5 mm at its edge, at most 5 mm), the shipped demonstrations (recorded by the teacher on seed 0's
plate) replayed by trees/lfd_cranfield.yaml in four variants:

  (a) plain replay: K_s1 = K_s2 = 0, no phase stopping, no exceptions;
  (b) with force/torque feedback (eq. 8-9);
  (c) with feedback and phase stopping (eq. 15);
  (d) with feedback, phase stopping and the exception strategies on a persistent wrench error.

(a)-(c) replay to the end of the phase (no persistent-error exit, as there is nothing to hand
over to); their tree's exception branch is stood in by a failing leaf. Plate poses: 003's
0.5 x 0.2 m area, `--shift X Y` (default +-250 mm in x, +-100 mm in y), and the cells' +-20 deg of
yaw. Then ILC (sec. 3.3): `--ilc-iterations` executions on each of
`--ilc-seeds` part poses with exact perception, the wrench error and the replay time per
iteration. Writes benchmarks/results/lfd.json and benchmarks/results/history/lfd_table.md.

Seeds: development used block 0-49; reports use `--seed 1000` (episode i of a group has seed
1000 + i), never tuned on.

    python -m benchmarks.lfd [--episodes 50] [--workers 2] [--seed 1000]
"""

from __future__ import annotations

import argparse
import multiprocessing
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from benchmarks._common import HISTORY, write_result

ROOT = Path(__file__).resolve().parents[1]
TREE = str(ROOT / "trees" / "lfd_cranfield.yaml")
TABLE = HISTORY / "lfd_table.md"
PEGS = {"round": ("cranfield", "cranfield_round_demo.npz"), "square": ("cranfield_square", "cranfield_square_demo.npz")}
OFF = [0.0, 0.0, 0.0]
VARIANTS: dict[str, dict[str, Any]] = {
    "a": {"force_compliance": OFF, "torque_compliance": OFF, "stopping_gain": 0, "max_error": "1000 N"},
    "b": {"stopping_gain": 0, "max_error": "1000 N"},
    "c": {"max_error": "1000 N"},
    "d": {},
}
LABELS = {
    "a": "(a) plain replay",
    "b": "(b) + force feedback",
    "c": "(c) + phase stopping",
    "d": "(d) + exception strategies",
}
EXACT = {
    "sensors.perception.error_centre": 0.0,
    "sensors.perception.error_edge": 0.0,
    "sensors.perception.angle_error": 0.0,
}

_opened: dict[tuple, tuple] = {}


def _episode(job: tuple[str, str, tuple[float, float], int]) -> dict[str, Any]:
    """One episode in a worker; the tree and cell are built once per process and group."""
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.engine.runner import run_episode
    from pegbt.trees.engine.standins import StandIn
    from pegbt.trees.runs.cell_choice import open_cell

    peg, variant, (shift_x, shift_y), seed = job
    cell_name, demo = PEGS[peg]
    key = (peg, variant, shift_x, shift_y)
    if key not in _opened:
        tree = load_tree(TREE, {"demo": demo, **VARIANTS[variant]})
        _opened[key] = (
            tree,
            open_cell(
                cell_name, {"random.hole_shift": [-shift_x, shift_x], "random.hole_shift_y": [-shift_y, shift_y]}
            ),
        )
    tree, cell = _opened[key]
    removed = () if variant == "d" else (("*/recover", StandIn.fail(reason="no exception strategies")),)
    result = run_episode(tree, cell, seed, removed)
    replay = result.stages_of("*/replay")
    return {
        "seed": seed,
        "success": result.status == "SUCCESS",
        "sim_time_s": result.sim_time_s,
        "replay_s": (replay[0].end_s or result.sim_time_s) - replay[0].start_s if replay else None,
        "exceptions": bool(result.stages_of("*/recover")) and variant == "d",
        "reason": result.reason,
        "peak_force_n": result.peak_force_n,
    }


def summarise(episodes: list[dict[str, Any]]) -> dict[str, Any]:
    wins = [e for e in episodes if e["success"]]
    return {
        "episodes": len(episodes),
        "success_rate": len(wins) / len(episodes),
        "mean_time_s": sum(e["sim_time_s"] for e in wins) / len(wins) if wins else None,
        "through_exceptions": sum(e["exceptions"] and e["success"] for e in episodes),
        "peak_force_n": max((e["peak_force_n"] or 0.0) for e in episodes),
    }


def ilc(peg: str, seeds: list[int], iterations: int) -> list[dict[str, Any]]:
    from pegbt.sim import load_cell
    from pegbt.trees.learning.lfd.ilc import learn

    cell_name, demo = PEGS[peg]
    cell, runs = load_cell(cell_name, EXACT), []
    for seed in seeds:
        with tempfile.TemporaryDirectory() as work:
            history, _ = learn(TREE, cell, seed, demo, iterations, Path(work))
        runs.append(
            {
                "seed": seed,
                "wrench_error": [h.wrench_error for h in history],
                "replay_s": [h.replay_time for h in history],
                "status": [h.status for h in history],
            }
        )
    return runs


def markdown(data: dict[str, Any]) -> str:
    def num(value: float | None, fmt: str) -> str:
        return "-" if value is None else format(value, fmt)

    first, last = data["seed"], data["seed"] + data["episodes_per_group"] - 1
    lines = [
        f"Measured by `python -m benchmarks.lfd --episodes {data['episodes_per_group']} --seed {first}` "
        f"({data['wall_s']:.0f} s wall on this machine): seeds {first}-{last}, "
        f"plate shifted within +-{data['shift_m'][0] * 1e3:g} mm in x and +-{data['shift_m'][1] * 1e3:g} mm in y "
        "and turned within the cells' +-20 deg, "
        "perception as the cells set it. Times are simulated seconds, of the successes.",
        "",
        "| peg | variant | success | mean time (s) | through exceptions | peak force (N) |",
        "|---|---|---|---|---|---|",
    ]
    for g in data["groups"]:
        s = g["summary"]
        lines.append(
            f"| {g['peg']} | {LABELS[g['variant']]} | {100 * s['success_rate']:.0f} % ({s['episodes']}) | "
            f"{num(s['mean_time_s'], '.1f')} | {s['through_exceptions']} | {s['peak_force_n']:.1f} |"
        )
    lines += [
        "",
        f"ILC (003 sec. 3.3) with exact perception, {data['ilc_iterations']} iterations per part pose: the RMS "
        "force/torque error e (eq. 16) over the phase grid and the replay time per iteration "
        f"(demonstrations: round {data['demo_s']['round']:.2f} s, square {data['demo_s']['square']:.2f} s).",
        "",
        "| peg | seed | wrench error per iteration (N) | replay time per iteration (s) |",
        "|---|---|---|---|",
    ]
    for peg, runs in data["ilc"].items():
        for run in runs:
            errors = " / ".join(num(e, ".2f") for e in run["wrench_error"])
            times = " / ".join(num(t, ".2f") for t in run["replay_s"])
            lines.append(f"| {peg} | {run['seed']} | {errors} | {times} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    from pegbt.skills.dmp.demonstration import load_demonstration
    from pegbt.skills.leaves.demonstration import resolve_demonstration

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=50, help="episodes per group (003: 50)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=1000, help="first seed of every group")
    parser.add_argument(
        "--shift", type=float, nargs=2, default=[0.25, 0.1], metavar=("X", "Y"), help="plate shift bounds in x, y, m"
    )
    parser.add_argument("--ilc-seeds", type=int, default=3, help="part poses for ILC (seeds from --seed)")
    parser.add_argument("--ilc-iterations", type=int, default=5)
    parser.add_argument("--out", default=None, help="JSON path (default benchmarks/results/)")
    args = parser.parse_args(argv)

    grid = [(peg, variant) for peg in PEGS for variant in VARIANTS]
    seeds = list(range(args.seed, args.seed + args.episodes))
    jobs = [(peg, variant, tuple(args.shift), seed) for peg, variant in grid for seed in seeds]
    started = time.monotonic()
    with ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        results = list(pool.map(_episode, jobs, chunksize=max(1, args.episodes // 2)))
        ilc_seeds = list(range(args.seed, args.seed + args.ilc_seeds))
        runs = dict(zip(PEGS, pool.map(ilc, PEGS, [ilc_seeds] * 2, [args.ilc_iterations] * 2), strict=True))
    wall_s = time.monotonic() - started
    groups = []
    for i, (peg, variant) in enumerate(grid):
        episodes = results[i * args.episodes : (i + 1) * args.episodes]
        groups.append({"peg": peg, "variant": variant, "summary": summarise(episodes), "runs": episodes})
    data = {
        "episodes_per_group": args.episodes,
        "seed": args.seed,
        "shift_m": args.shift,
        "wall_s": wall_s,
        "demo_s": {peg: load_demonstration(resolve_demonstration(demo)).duration for peg, (_, demo) in PEGS.items()},
        "groups": groups,
        "ilc_iterations": args.ilc_iterations,
        "ilc": runs,
    }
    path = write_result("lfd", data, args.out)
    table = markdown(data)
    TABLE.write_text(table)
    print(table)
    print(f"wrote {path} and {TABLE}")


if __name__ == "__main__":
    main()
