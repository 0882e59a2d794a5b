"""004 Table 5 on the inclined_lock cell: trees/lock_insertion.yaml with the shipped classifier on
the four lock poses (alpha, beta) of Table 5 and on random inclinations up to 35 deg. Per case:
success rate, mean time, time per state, peak force, and why each failure failed.

    python -m benchmarks.lock_insertion [--episodes 100] [--seed 0] [--workers 2] [--param NAME=VALUE] [--out FILE]

`--param` overrides a tree parameter, e.g. `--param model=my_model.pt` to measure your own
classifier (the markdown table is then not written over).
"""

from __future__ import annotations

import argparse
import math
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks._common import write_result
from pegbt.core.fields import parse_assignment
from pegbt.core.pose import quat_from_axis_angle, quat_mul, quat_to_matrix
from pegbt.trees.batch import RunRequest, run_batch

TREE = str(Path(__file__).resolve().parents[1] / "trees" / "lock_insertion.yaml")
TABLE5 = {"case1": (-25, -17), "case2": (-18, 30), "case3": (23, -20), "case4": (25, 8)}  # (alpha, beta) deg
STATES = ("S1_Approach", "S2_Contact", "S3_Align", "S4_Fit", "S5_Insertion", "S6_Complete")


def tilt_of(alpha_deg: float, beta_deg: float) -> tuple[float, float]:
    """The lock base turned by alpha about x then beta about y, as the cell's tilt and its
    direction (deg): the hole axis R_x(alpha) R_y(beta) z."""
    q = quat_mul(
        quat_from_axis_angle([1, 0, 0], math.radians(alpha_deg)),
        quat_from_axis_angle([0, 1, 0], math.radians(beta_deg)),
    )
    axis = quat_to_matrix(q)[:, 2]
    return math.degrees(math.acos(axis[2])), math.degrees(math.atan2(axis[1], axis[0]))


def case_cell_params(case: str) -> dict[str, object]:
    if case == "random":
        return {}  # the cell's own range: 0-35 deg towards any direction
    tilt, direction = tilt_of(*TABLE5[case])
    return {
        "fixture.tilt": f"{tilt} deg",
        "fixture.tilt_direction": f"{direction} deg",
        "random.hole_tilt": [0, 0],
        "random.hole_tilt_direction": [0, 0],
    }


def run_case(
    case: str, episodes: int, workers: int, params: dict[str, Any] | None = None, seed: int = 0
) -> dict[str, object]:
    request = RunRequest(TREE, params=params or {}, cell="inclined_lock", cell_params=case_cell_params(case))
    batch = run_batch(request, range(seed, seed + episodes), workers=workers)
    successes = [e for e in batch.episodes if e.success]
    per_state = {}
    for state in STATES:
        times = [sum((s.end_s or e.sim_time_s) - s.start_s for s in e.stages_of(f"*/{state}")) for e in successes]
        per_state[state] = round(float(np.mean(times)), 3) if times else None
    peaks = [e.peak_force_n for e in batch.episodes if e.peak_force_n is not None]
    return {
        "pose": TABLE5.get(case, "random, 0-35 deg"),
        "episodes": len(batch.episodes),
        "success_rate": batch.success_rate,
        "mean_time_s": round(float(np.mean([e.sim_time_s for e in successes])), 3) if successes else None,
        "time_per_state_s": per_state,
        "peak_force_n": {"max": round(max(peaks), 2), "mean": round(float(np.mean(peaks)), 2)} if peaks else None,
        "failures": dict(Counter(e.reason for e in batch.episodes if not e.success)),
    }


def markdown(results: dict[str, dict[str, object]]) -> str:
    lines = [
        "| case | pose (alpha, beta) deg | episodes | success | mean time (s) | max peak force (N) |",
        "|---|---|---|---|---|---|",
    ]
    for case, r in results.items():
        peak = r["peak_force_n"]["max"] if r["peak_force_n"] else "-"
        rate = f"{r['success_rate'] * 100:.0f} %"
        pose = f"({r['pose'][0]}, {r['pose'][1]})" if case in TABLE5 else r["pose"]
        lines.append(f"| {case} | {pose} | {r['episodes']} | {rate} | {r['mean_time_s']} | {peak} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100, help="episodes per case (004: 100)")
    parser.add_argument("--seed", type=int, default=0, help="episode i of each case has seed S+i")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--cases", default=",".join([*TABLE5, "random"]))
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="tree parameter")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    params = dict(parse_assignment(text, "--param") for text in args.param)
    cases = args.cases.split(",")
    results = {case: run_case(case, args.episodes, args.workers, params, args.seed) for case in cases}
    for case, r in results.items():
        print(case, r["success_rate"], r["mean_time_s"], r["peak_force_n"], r["failures"])
    path = write_result(
        "lock_insertion",
        {
            "episodes_per_case": args.episodes,
            "seeds": [args.seed, args.seed + args.episodes - 1],
            "params": params,
            "cases": results,
        },
        args.out,
    )
    print(f"wrote {path}")
    if not params and args.seed == 0:
        table = Path(__file__).resolve().parents[1] / "docs" / "lock_insertion_table5.md"
        table.write_text(markdown(results))
        print(f"wrote {table}")


if __name__ == "__main__":
    main()
