"""004 Table 5 on the inclined_lock cell: trees/lock_insertion.yaml with the shipped classifier on
the four lock poses (alpha, beta) of Table 5 and on random inclinations up to 35 deg. Per case:
success rate, mean time, time per state, peak force, and why each failure failed.

    python -m benchmarks.lock_insertion [--episodes 100] [--blocks dev,fresh] [--fresh-index K] [--seed S]
                                        [--workers 2] [--param NAME=VALUE] [--out FILE]

Two seed blocks (issue 14), each `--episodes` seeds per case:
- `dev`: seeds 0-99, the development block the tree was tuned on;
- `fresh`: a block fixed by a rule chosen before looking, so that nobody can have tuned on it:
  it starts at 1000 x the month and day (MMDD) of the measuring run, e.g. seeds 1216000-1216099
  on 16 December. A run on another day measures another fresh block; the JSON names the date.
Develop on `--blocks dev`; the docs quote `fresh`. Once a day's fresh block has been
looked at, the next measurement takes the next block by the same rule: `--fresh-index 1` makes
1216100-1216199 the fresh block on 16 December, and `--blocks dev,previous,fresh` measures
1216000-1216099 again beside it. `--seed S` measures one block starting at S instead (`custom`).

`--param` overrides a tree parameter, e.g. `--param model=my_model.npz` to measure your own
classifier. The markdown table is written only for the shipped tree with dev and fresh measured.
"""

from __future__ import annotations

import argparse
import datetime
import math
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks._common import HISTORY, write_result
from pegbt.core.fields import parse_assignment
from pegbt.core.pose import quat_from_axis_angle, quat_mul, quat_to_matrix
from pegbt.trees.runs.batch import RunRequest, run_batch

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


def fresh_seed(day: datetime.date, index: int = 0, episodes: int = 100) -> int:
    """The first seed of the fresh block measured on `day`: 1000 x MMDD (issue 14's fixed rule;
    MMDD <= 1231, so the block never reaches the 1,000,000+ seeds the classifier is tested on),
    and after `index` blocks of that day have been looked at, the next one along."""
    return 1000 * int(day.strftime("%m%d")) + index * episodes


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
    case: str,
    episodes: int,
    workers: int,
    params: dict[str, Any] | None = None,
    seed: int = 0,
    cell_params: dict[str, Any] | None = None,
) -> dict[str, object]:
    """One case of Table 5 over seeds seed..seed+episodes-1; `cell_params` adds to the case's own
    (e.g. the F/T sensor's rate)."""
    cell = {**case_cell_params(case), **(cell_params or {})}
    request = RunRequest(TREE, params=params or {}, cell="inclined_lock", cell_params=cell)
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


def markdown(blocks: dict[str, dict[str, Any]]) -> str:
    """Table 5 with one success / mean time / peak column group per seed block."""
    names = list(blocks)
    head = ["case", "pose (alpha, beta) deg"]
    for name in names:
        first, last = blocks[name]["seeds"]
        head += [f"{name} {first}-{last}: success", "mean time (s)", "max peak force (N)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    totals = {name: [0, 0] for name in names}
    for case in blocks[names[0]]["cases"]:
        r0 = blocks[names[0]]["cases"][case]
        row = [case, f"({r0['pose'][0]}, {r0['pose'][1]})" if case in TABLE5 else str(r0["pose"])]
        for name in names:
            r = blocks[name]["cases"][case]
            peak = r["peak_force_n"]["max"] if r["peak_force_n"] else "-"
            row += [f"{r['success_rate'] * 100:.0f} %", str(r["mean_time_s"]), str(peak)]
            totals[name][0] += round(r["success_rate"] * r["episodes"])
            totals[name][1] += r["episodes"]
        lines.append("| " + " | ".join(row) + " |")
    row = ["all", ""]
    for name in names:
        row += [f"{totals[name][0]}/{totals[name][1]}", "", ""]
    lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100, help="episodes per case and block (004: 100)")
    parser.add_argument(
        "--blocks", default="dev,fresh", help="seed blocks: dev (0-...), fresh (1000 x MMDD), previous (see below)"
    )
    parser.add_argument(
        "--fresh-index",
        type=int,
        default=0,
        help="blocks of the day already looked at: fresh is the next one, 1000 x MMDD + index x episodes; "
        "`previous`, the one before it, is measured again for continuity",
    )
    parser.add_argument("--seed", type=int, default=None, help="one custom block instead: episode i has seed S+i")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--cases", default=",".join([*TABLE5, "random"]))
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="tree parameter")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    params = dict(parse_assignment(text, "--param") for text in args.param)
    cases = args.cases.split(",")
    today = datetime.date.today()
    starts = {"dev": 0, "fresh": fresh_seed(today, args.fresh_index, args.episodes)}
    if args.fresh_index > 0:
        starts["previous"] = fresh_seed(today, args.fresh_index - 1, args.episodes)
    if args.seed is not None:
        starts = {"custom": args.seed}
    else:
        unknown = set(args.blocks.split(",")) - set(starts)
        if unknown:
            parser.error(f"unknown block(s) {sorted(unknown)}: {', '.join(starts)}")
        starts = {name: starts[name] for name in args.blocks.split(",")}
    blocks: dict[str, dict[str, Any]] = {}
    for name, start in starts.items():
        results = {}
        for case in cases:  # printed as each case ends: a run stopped early still tells its cases
            r = results[case] = run_case(case, args.episodes, args.workers, params, start)
            print(name, case, r["success_rate"], r["mean_time_s"], r["peak_force_n"], r["failures"], flush=True)
        blocks[name] = {"seeds": [start, start + args.episodes - 1], "cases": results}
    blocks_rule = (
        "dev: seeds 0..; fresh: 1000 x MMDD of the measuring run + fresh_index x episodes, the day's "
        "blocks already looked at; previous: the block before it (issue 14)"
    )
    path = write_result(
        "lock_insertion",
        {
            "episodes_per_case": args.episodes,
            "date": today.isoformat(),
            "blocks_rule": blocks_rule,
            "fresh_index": args.fresh_index,
            "params": params,
            "blocks": blocks,
        },
        args.out,
    )
    print(f"wrote {path}")
    if not params and {"dev", "fresh"} <= set(blocks) and args.episodes == 100 and args.out is None:
        table = HISTORY / "lock_insertion_table5.md"
        table.write_text(markdown(blocks))
        print(f"wrote {table}")


if __name__ == "__main__":
    main()
