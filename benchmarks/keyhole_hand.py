"""Paper 001's whole procedure on the hand cell as its Table I: the four-finger hand grasps the
keyhole peg standing on the table (axial error 0-180 deg), reorients it in the hand (grasp,
rotate, release, repeated), holds it by secure grasping and the floating arm inserts it by the
four perturbation stages, switched automatically. Per episode: success, the Table I case, the
assembly time (the four stages, reorientation excluded, as 001 times it), the whole procedure's
time, the reorientations, and grasp stability from ground truth (`benchmarks.grasp_slip`): the
peg's true turn against the hand's measured one in each in-hand rotation, and its slip in the
palm under the secure grasp through lift, approach and insertion (displacement, turn about its
axis, tilt of its axis).

Here the hole is on the keyhole cell's compliant mount (a second arm's grasp as a spring) and the
hand rides the floating end effector; `benchmarks.dual_arm_keyhole` runs the same Table I on
001's dual-arm cell.

    python -m benchmarks.keyhole_hand [--episodes 100] [--workers 2] [--seed 0]

Writes benchmarks/results/keyhole_hand.json and benchmarks/results/history/keyhole_hand_results.md.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import statistics
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

from benchmarks._common import HISTORY, failure_lines, machine, publish
from benchmarks.grasp_slip import GraspSlip
from benchmarks.perturbation_insertion import seconds, table_i_case, table_i_rows
from pegbt.trees.results.result import EpisodeResult

ROOT = Path(__file__).resolve().parents[1]
CELL_PARAMS = {"random.peg_axial": ["0 deg", "180 deg"]}  # 001: 0-180 deg, stated here as in the issue
ASSEMBLY = "*/held/sequence/assembly"  # the move over the hole and the four stages, retried when jammed
APPROACHING = ASSEMBLY + "/stages/Approaching"
REORIENTATION = "*/reorientation/reorientation/InHandReorient"
PAPER_WHOLE_S = 52.0  # 001 sec. V.B: the whole procedure, reorientation included


@dataclass(frozen=True)
class TableI:
    """One hand cell's Table I: the benchmark's name (its JSON and its command), the tree, the
    cell, the markdown table, and what the table's caption says the hand rides on."""

    name: str
    tree: Path
    cell: str
    table: Path
    embodiment: str


KEYHOLE_HAND = TableI(
    "keyhole_hand",
    ROOT / "trees" / "perturbation_insertion_hand.yaml",
    "keyhole_hand",
    HISTORY / "keyhole_hand_results.md",
    "the hand on the floating end effector, the hole on the compliant mount (the dual-arm cell: "
    "`benchmarks.dual_arm_keyhole`)",
)


def _episode(bench: TableI, seed: int) -> dict[str, Any]:
    from pegbt.trees.testing import run_tree  # in the worker

    slip = GraspSlip()
    result = run_tree(bench.tree, bench.cell, seed, cell_params=CELL_PARAMS, observers=[slip])
    return {"result": result, "rotations": slip.of("rotation"), "holds": slip.of("hold"), "parts": slip.of("part")}


def assembly_time(result: EpisodeResult) -> float | None:
    """From the first Approaching to the end of the assembly: 001's assembly time, the
    pre-assembly steps (grasp, reorientation, lift and the first move over the hole) excluded;
    a jammed attempt's back-out and retry count."""
    spans, approaches = result.stages_of(ASSEMBLY), result.stages_of(APPROACHING)
    if not spans or not approaches:
        return None
    return (spans[-1].end_s or result.sim_time_s) - approaches[0].start_s


def _assembly_times(successes: list[EpisodeResult]) -> list[float]:
    """`assembly_time` of each success; one without an assembly stage has none."""
    return [seconds for seconds in map(assembly_time, successes) if seconds is not None]


def _mean(values: list[float]) -> float | None:
    return statistics.fmean(values) if values else None


def _spread(values: list[float]) -> dict[str, float | None]:
    return {"mean": _mean(values), "max": max(values) if values else None}


def summarise(runs: list[dict[str, Any]]) -> dict[str, Any]:
    episodes = [r["result"] for r in runs]
    successes = [e for e in episodes if e.success]
    cases = {}
    for case in (1, 2, 3, 4):
        of_case = [e for e in successes if table_i_case(e.stages) == case]
        cases[str(case)] = {"successes": len(of_case), "mean_time_s": _mean(_assembly_times(of_case))}
    reorientations = [len(e.stages_of(REORIENTATION)) for e in episodes]
    rotations = [s for r in runs for s in r["rotations"]]
    holds = [s for r in runs for s in r["holds"]]
    lifts = [s for r in runs for s in r["parts"][:1]]  # the left hand's grasp through the lift
    held = [s for r in runs for s in r["parts"][1:]]  # and through the assembly
    return {
        "episodes": len(episodes),
        "success_rate": len(successes) / len(episodes) if episodes else 0.0,
        "mean_assembly_time_s": _mean(_assembly_times(successes)),
        "mean_whole_time_s": _mean([e.sim_time_s for e in successes]),
        "mean_time_all_s": _mean([e.sim_time_s for e in episodes]),
        "table_i": cases,
        "reorientations": {
            "mean": _mean([float(n) for n in reorientations]),
            "histogram": {str(n): reorientations.count(n) for n in sorted(set(reorientations))},
        },
        "rotation_turn_error_deg": _spread([abs(math.degrees(s.turn_error)) for s in rotations]),
        "rotation_slip_mm": _spread([s.displacement * 1e3 for s in rotations]),
        "hold_slip_mm": _spread([s.displacement * 1e3 for s in holds]),
        "hold_turn_deg": _spread([math.degrees(s.turn) for s in holds]),
        "hold_tilt_deg": _spread([math.degrees(s.tilt) for s in holds]),
        "part_lift_slip_mm": _spread([s.displacement * 1e3 for s in lifts]),
        "part_lift_turn_deg": _spread([math.degrees(s.turn) for s in lifts]),
        "part_hold_slip_mm": _spread([s.displacement * 1e3 for s in held]),
        "part_hold_turn_deg": _spread([math.degrees(s.turn) for s in held]),
        "mean_wall_time_s": _mean([e.wall_time_s for e in episodes]),
        "real_time_factor": sum(e.sim_time_s for e in episodes) / max(sum(e.wall_time_s for e in episodes), 1e-9),
        "failures": [
            {"seed": e.seed, "reason": e.reason, "sim_time_s": e.sim_time_s} for e in episodes if not e.success
        ],
    }


def _n(spread: dict[str, float | None], unit: str) -> str:
    if spread["mean"] is None:
        return "-"
    return f"mean {spread['mean']:.2f} {unit}, max {spread['max']:.2f} {unit}"


def _part_rows(summary: dict[str, Any]) -> list[str]:
    """The part in the holding arm's hand, where a second hand holds it (none on a one-hand cell)."""
    if summary["part_lift_slip_mm"]["mean"] is None:
        return []
    return [
        f"| left hand, lift: hole frame's displacement in the palm | {_n(summary['part_lift_slip_mm'], 'mm')} |",
        f"| left hand, lift: turn about the hole axis | {_n(summary['part_lift_turn_deg'], 'deg')} |",
        f"| left hand, assembly: hole frame's displacement in the palm | {_n(summary['part_hold_slip_mm'], 'mm')} |",
        f"| left hand, assembly: turn about the hole axis | {_n(summary['part_hold_turn_deg'], 'deg')} |",
    ]


def markdown(summary: dict[str, Any], command: str, bench: TableI = KEYHOLE_HAND) -> str:
    lines = [
        f"<!-- written by benchmarks/{bench.name}.py: do not edit -->",
        f"`{command}` on {summary['machine']['cores']} cores, seeds {summary['seeds']}, simulated time; "
        f"{bench.embodiment}.",
        "",
        *table_i_rows(summary, "mean assembly time", summary["mean_assembly_time_s"]),
    ]
    histogram = ", ".join(f"{k}: {v}" for k, v in summary["reorientations"]["histogram"].items())
    lines += [
        "",
        f"Whole procedure (grasp, reorientation, lift, approach, assembly), successes: "
        f"{seconds(summary['mean_whole_time_s'])} (paper 001: {PAPER_WHOLE_S:g} s); all episodes: "
        f"{seconds(summary['mean_time_all_s'])}.",
        f"Reorientations per episode: mean {summary['reorientations']['mean']:.2f} (episodes by count: {histogram}).",
        "",
        "| grasp stability (ground truth) | |",
        "|---|---|",
        f"| in-hand rotation: true less measured turn | {_n(summary['rotation_turn_error_deg'], 'deg')} |",
        f"| in-hand rotation: tip displacement in the palm | {_n(summary['rotation_slip_mm'], 'mm')} |",
        f"| secure grasp (lift, approach, insertion): tip displacement | {_n(summary['hold_slip_mm'], 'mm')} |",
        f"| secure grasp: turn about the peg axis in the palm | {_n(summary['hold_turn_deg'], 'deg')} |",
        f"| secure grasp: tilt of the peg axis in the palm | {_n(summary['hold_tilt_deg'], 'deg')} |",
        *_part_rows(summary),
        "",
        f"Real-time factor {summary['real_time_factor']:.2f} (simulated over wall time, per worker); mean wall "
        f"time per episode {seconds(summary['mean_wall_time_s'])}.",
        "",
        *failure_lines(summary["failures"]),
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None, bench: TableI = KEYHOLE_HAND, doc: str | None = __doc__) -> int:
    from pegbt.trees.cli.console import console, episode_progress

    parser = argparse.ArgumentParser(description=(doc or "").splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0, help="first seed")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", help=f"JSON path (default benchmarks/results/{bench.name}.json)")
    parser.add_argument("--table", default=str(bench.table), help="markdown table path ('' for none)")
    args = parser.parse_args(argv)
    seeds = list(range(args.seed, args.seed + args.episodes))
    started = time.monotonic()
    runs = []
    with (
        ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn")) as pool,
        episode_progress(console(stderr=True)) as progress,
    ):
        task = progress.add_task("run", total=len(seeds), ok=0)
        for future in as_completed([pool.submit(_episode, bench, seed) for seed in seeds]):
            runs.append(future.result())
            progress.update(task, advance=1, ok=sum(r["result"].success for r in runs))
    runs.sort(key=lambda r: r["result"].seed)
    summary = {
        "tree": str(bench.tree.relative_to(ROOT)),
        "cell": bench.cell,
        "cell_params": CELL_PARAMS,
        "seeds": f"{seeds[0]}-{seeds[-1]}",
        "machine": machine(),
        "wall_s": time.monotonic() - started,
        **summarise(runs),
    }
    publish(bench.name, summary, partial(markdown, bench=bench), argv, args.out, args.table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
