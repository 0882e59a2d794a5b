"""Paper 001's four-stage keyhole insertion, with automatic stage switching, on randomised
keyhole episodes: success rate, mean time, Table I (count and mean time of each case), time per
stage, peak force and the reason for each failure.

    python -m benchmarks.perturbation_insertion [--episodes 100] [--workers 2] [--seed 0]

Writes benchmarks/results/perturbation_insertion.json and benchmarks/results/history/perturbation_insertion_results.md.
"""

from __future__ import annotations

import argparse
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol

from benchmarks._common import HISTORY, failure_lines, machine, publish
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.runs.batch import RunRequest, run_batch

ROOT = Path(__file__).resolve().parents[1]
TREE = ROOT / "trees" / "perturbation_insertion.yaml"
TABLE = HISTORY / "perturbation_insertion_results.md"
# the draws, stated here so the benchmark does not move when keyhole.yaml's defaults do
CELL_PARAMS = {
    "random.peg_offset": ["0 mm", "3 mm"],  # lateral, at any azimuth: +-3 mm
    "random.peg_tilt": ["0 deg", "10 deg"],
    "random.peg_axial": ["0 deg", "180 deg"],  # 001: 0-180 deg
}
STAGES = ("Reorient", "Approaching", "Searching", "Aligning", "TurnToKey", "Inserting")
PAPER = {1: (33, 19.42), 2: (41, 11.87), 3: (5, 10.20), 4: (8, 3.37), "total": (87, 13.86)}


class _Stage(Protocol):
    path: str


def table_i_case(stages: Sequence[_Stage]) -> int:
    """001 Table I / Fig. 10, from the stages of the last attempt (from its last Approaching):
    1 all stages, 2 no aligning, 3 no searching, 4 neither."""
    names = [s.path.rsplit("/", 1)[-1] for s in stages]
    starts = [i for i, name in enumerate(names) if name == "Approaching"]
    attempt = names[starts[-1] :] if starts else []
    searched, aligned = "Searching" in attempt, "Aligning" in attempt
    return {(True, True): 1, (True, False): 2, (False, True): 3, (False, False): 4}[(searched, aligned)]


def _mean(values: list[float]) -> float | None:
    return statistics.fmean(values) if values else None


def summarise(episodes: list[EpisodeResult]) -> dict[str, Any]:
    successes = [e for e in episodes if e.success]
    cases = {}
    for case in (1, 2, 3, 4):
        of_case = [e for e in successes if table_i_case(e.stages) == case]
        cases[str(case)] = {"successes": len(of_case), "mean_time_s": _mean([e.sim_time_s for e in of_case])}
    per_stage = {}
    for stage in STAGES:
        spans = [
            (s.end_s or e.sim_time_s) - s.start_s for e in episodes for s in e.stages if s.path.endswith("/" + stage)
        ]
        per_stage[stage] = {"activations": len(spans), "mean_s": _mean(spans)}
    forces = [e.peak_force_n for e in episodes if e.peak_force_n is not None]
    return {
        "episodes": len(episodes),
        "success_rate": len(successes) / len(episodes) if episodes else 0.0,
        "mean_time_s": _mean([e.sim_time_s for e in successes]),
        "mean_time_all_s": _mean([e.sim_time_s for e in episodes]),
        "table_i": cases,
        "reoriented": sum(any("/reorientation/" in s.path for s in e.stages) for e in episodes),
        "time_per_stage": per_stage,
        "peak_force_n": {"mean": _mean(forces), "max": max(forces) if forces else None},
        "failures": [
            {"seed": e.seed, "reason": e.reason, "sim_time_s": e.sim_time_s} for e in episodes if not e.success
        ],
    }


def seconds(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f} s"


def table_i_rows(summary: dict[str, Any], time_heading: str, mean_time_s: float | None) -> list[str]:
    """001 Table I as measured beside the paper's: the four cases (`summary["table_i"]`) and
    the total, its mean time `mean_time_s`."""
    lines = [
        f"| case | stages | successes | {time_heading} | paper 001 Table I |",
        "|---|---|---|---|---|",
    ]
    names = {1: "all four", 2: "no aligning", 3: "no searching", 4: "neither"}
    for case in (1, 2, 3, 4):
        row = summary["table_i"][str(case)]
        count, time = PAPER[case]
        lines.append(
            f"| {case} | {names[case]} | {row['successes']} | {seconds(row['mean_time_s'])} | {count}, {time} s |"
        )
    n, ok = summary["episodes"], round(summary["success_rate"] * summary["episodes"])
    count, time = PAPER["total"]
    return [*lines, f"| total | | {ok}/{n} | {seconds(mean_time_s)} | {count}/100, {time} s |"]


def markdown(summary: dict[str, Any], command: str) -> str:
    n = summary["episodes"]
    lines = [
        "<!-- written by benchmarks/perturbation_insertion.py: do not edit -->",
        f"`{command}` on {summary['machine']['cores']} cores, seeds {summary['seeds']}, simulated time.",
        "",
        *table_i_rows(summary, "mean time", summary["mean_time_s"]),
        "",
        "| stage | activations | mean time |",
        "|---|---|---|",
        *(
            f"| {stage} | {row['activations']} | {seconds(row['mean_s'])} |"
            for stage, row in summary["time_per_stage"].items()
        ),
        "",
        f"Reoriented first: {summary['reoriented']} of {n}. Peak wrist force: mean "
        f"{summary['peak_force_n']['mean']:.1f} N, max {summary['peak_force_n']['max']:.1f} N. "
        f"Mean time over all episodes, failures included: {seconds(summary['mean_time_all_s'])}.",
        "",
        *failure_lines(summary["failures"]),
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0, help="first seed")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", help="JSON path (default benchmarks/results/perturbation_insertion.json)")
    parser.add_argument("--table", default=str(TABLE), help="markdown table path ('' for none)")
    args = parser.parse_args(argv)
    seeds = list(range(args.seed, args.seed + args.episodes))
    request = RunRequest(str(TREE), cell="keyhole", cell_params=CELL_PARAMS)
    batch = run_batch(request, seeds, workers=args.workers)
    summary = {
        "tree": str(TREE.relative_to(ROOT)),
        "cell": "keyhole",
        "cell_params": CELL_PARAMS,
        "seeds": f"{seeds[0]}-{seeds[-1]}",
        "machine": machine(),
        **summarise(batch.episodes),
    }
    publish("perturbation_insertion", summary, markdown, argv, args.out, args.table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
