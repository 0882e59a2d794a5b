"""003 Tables I-II and sec. 5 for learning from a demonstration on the Cranfield cells.

Groups of N episodes (default 50, as 003's groups) at random plate poses, round peg (`cranfield`)
and square peg (`cranfield_square`), the shipped demonstrations (recorded by the teacher on seed
0's plate) replayed by trees/lfd_cranfield.yaml in these variants:

  (a) plain replay: K_s1 = K_s2 = 0, no phase stopping, no exceptions;
  (b) with force/torque feedback (eq. 8-9): 003's "without phase stopping";
  (c) with feedback and phase stopping (eq. 15): 003's Tables I/III, "without exception strategy";
  (d) with feedback, phase stopping and the exception strategies on a persistent wrench error
      (003's stochastic search by increments, eq. 18): Tables II/IV;
  (c-time), (d-time): (c), (d) with pegbt's whole-DMP time scaling instead of eq. 15;
  (d-points): (d) with pegbt's search by random points in the circle instead of eq. 18's walk.

(a)-(c) replay to the end of the phase (no persistent-error exit, as there is nothing to hand
over to); their tree's exception branch is stood in by a failing leaf. Plate poses: 003's
0.5 x 0.2 m area, `--shift X Y` (default +-250 mm in x, +-100 mm in y), and the cells' +-20 deg of
yaw.

`--protocol pegbt` (default): every variant, perception as the cells set it (1 mm std at the
workspace centre, 3.5 mm at its edge, clipped at 5 mm), then ILC (sec. 3.3): `--ilc-iterations`
executions on each of `--ilc-seeds` part poses with exact perception, the wrench error and the
replay time per iteration. Writes benchmarks/results/lfd.json and benchmarks/results/history/lfd_table.md.
`--protocol paper`: 003's experiment as far as the cells allow (`PAPER_PERCEPTION`, variants b-d,
and pegbt's c-time, d-time, d-points beside them;
docs/papers/003-like-for-like.md says what differs). Writes benchmarks/results/lfd_paper.json and
benchmarks/results/history/lfd_table_paper.md. Both regenerate docs/papers/003-like-for-like.md.

Seeds: development used block 0-49; reports use a fresh block (`--seed`: episode i of a group has
seed `--seed` + i), never tuned on.

    python -m benchmarks.lfd [--protocol pegbt|paper] [--episodes 50] [--workers 2] [--seed S]
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from benchmarks._common import HISTORY, write_result
from benchmarks._papers import PROTOCOLS, Comparison, Row, percent, publish_comparison, result_path

ROOT = Path(__file__).resolve().parents[1]
TREE = str(ROOT / "trees" / "lfd_cranfield.yaml")
TABLES = {"pegbt": HISTORY / "lfd_table.md", "paper": HISTORY / "lfd_table_paper.md"}
PEGS = {"round": ("cranfield", "cranfield_round_demo.npz"), "square": ("cranfield_square", "cranfield_square_demo.npz")}
OFF = [0.0, 0.0, 0.0]
VARIANTS: dict[str, dict[str, Any]] = {
    "a": {"force_compliance": OFF, "torque_compliance": OFF, "stopping_gain": 0, "max_error": "1000 N"},
    "b": {"stopping_gain": 0, "max_error": "1000 N"},
    "c": {"max_error": "1000 N"},
    "d": {"search": "stochastic_search"},  # 003's walk (eq. 18); the shipped tree searches by points
    "c-time": {"max_error": "1000 N", "phase_stopping": "time"},
    "d-time": {"phase_stopping": "time", "search": "stochastic_search"},
    "d-points": {"search": "stochastic_points"},
}
EXCEPTIONS = ("d", "d-time", "d-points")  # the variants that keep the exception branch
LABELS = {
    "a": "(a) plain replay",
    "b": "(b) + force feedback",
    "c": "(c) + phase stopping",
    "d": "(d) + exception strategies",
    "c-time": "(c-time) (c), phase stopping as pegbt's time scaling",
    "d-time": "(d-time) (d), phase stopping as pegbt's time scaling",
    "d-points": "(d-points) (d), search by points in the circle (pegbt's)",
}
GROUPS = {
    "pegbt": [(peg, variant) for peg in PEGS for variant in VARIANTS],
    "paper": [(peg, variant) for peg in PEGS for variant in ("b", "c", "d", "c-time", "d-time", "d-points")],
}
# 003 sec. 4-5: the vision error is "up to 5 mm", larger at the edges of the workspace (Fig. 7);
# the paper gives the bound, not the distribution. Read as the 2-sigma bound at the workspace
# edge (std 2.5 mm there, 0.5 mm at the centre, clipped at 5 mm); the cells read it as the clip
# of a 3.5 mm edge std, so that most edge draws are near 5 mm.
PAPER_PERCEPTION = {
    "sensors.perception.error_centre": 0.0005,
    "sensors.perception.error_edge": 0.0025,
    "sensors.perception.error_max": 0.005,
}
EXACT = {
    "sensors.perception.error_centre": 0.0,
    "sensors.perception.error_edge": 0.0,
    "sensors.perception.angle_error": 0.0,
}

_opened: dict[tuple, tuple] = {}


def _episode(job: tuple[str, str, str, tuple[float, float], int]) -> dict[str, Any]:
    """One episode in a worker; the tree and cell are built once per process and group."""
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.engine.runner import run_episode
    from pegbt.trees.engine.standins import StandIn
    from pegbt.trees.runs.cell_choice import open_cell

    protocol, peg, variant, (shift_x, shift_y), seed = job
    cell_name, demo = PEGS[peg]
    key = (protocol, peg, variant, shift_x, shift_y)
    if key not in _opened:
        tree = load_tree(TREE, {"demo": demo, **VARIANTS[variant]})
        perception = PAPER_PERCEPTION if protocol == "paper" else {}
        shift = {"random.hole_shift": [-shift_x, shift_x], "random.hole_shift_y": [-shift_y, shift_y]}
        _opened[key] = (tree, open_cell(cell_name, {**shift, **perception}))
    tree, cell = _opened[key]
    exceptions = variant in EXCEPTIONS
    removed = () if exceptions else (("*/recover", StandIn.fail(reason="no exception strategies")),)
    result = run_episode(tree, cell, seed, removed)
    replay = result.stages_of("*/replay")
    recover = result.stages_of("*/recover") if exceptions else []
    return {
        "seed": seed,
        "success": result.status == "SUCCESS",
        "sim_time_s": result.sim_time_s,
        "replay_s": (replay[0].end_s or result.sim_time_s) - replay[0].start_s if replay else None,
        "exceptions": bool(recover),
        "exception_s": ((recover[0].end_s or result.sim_time_s) - recover[0].start_s) if recover else None,
        "reason": result.reason,
        "peak_force_n": result.peak_force_n,
    }


def summarise(episodes: list[dict[str, Any]]) -> dict[str, Any]:
    wins = [e for e in episodes if e["success"]]
    extra = [e["exception_s"] for e in episodes if e["exception_s"] is not None]
    return {
        "episodes": len(episodes),
        "successes": len(wins),
        "success_rate": len(wins) / len(episodes),
        "mean_time_s": sum(e["sim_time_s"] for e in wins) / len(wins) if wins else None,
        "mean_exception_s": sum(extra) / len(extra) if extra else None,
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
    perception = (
        "perception as 003's bound read in `PAPER_PERCEPTION` (0.5 mm std at the workspace centre, 2.5 mm at its "
        "edge, clipped at 5 mm)"
        if data["protocol"] == "paper"
        else "perception as the cells set it (1 mm std at the centre, 3.5 mm at the edge, clipped at 5 mm)"
    )
    lines = [
        f"Measured by `{data['command']}` ({data['wall_s']:.0f} s wall on a shared 2-core machine, load average "
        f"{data['machine_load']}): seeds {first}-{last}, "
        f"plate shifted within +-{data['shift_m'][0] * 1e3:g} mm in x and +-{data['shift_m'][1] * 1e3:g} mm in y "
        f"and turned within the cells' +-20 deg, {perception}. Times are simulated seconds, of the successes; "
        "'exception time' is the mean duration of the recovery branch (exception strategies and the resumed "
        "replay) where it ran.",
        "",
        "| peg | variant | success | mean time (s) | through exceptions | exception time (s) | peak force (N) |",
        "|---|---|---|---|---|---|---|",
    ]
    for g in data["groups"]:
        s = g["summary"]
        lines.append(
            f"| {g['peg']} | {LABELS[g['variant']]} | {100 * s['success_rate']:.0f} % ({s['episodes']}) | "
            f"{num(s['mean_time_s'], '.1f')} | {s['through_exceptions']} | {num(s['mean_exception_s'], '.1f')} | "
            f"{s['peak_force_n']:.1f} |"
        )
    if not data["ilc"]:
        return "\n".join(lines) + "\n"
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


def headline(data: dict[str, Any]) -> dict[str, str]:
    """The figures docs/papers/003-like-for-like.md sets beside 003's (`COMPARISON`), by key."""
    found: dict[str, str] = {}
    demo_s = data["demo_s"]
    for g in data["groups"]:
        s, key = g["summary"], f"{g['peg']}_{g['variant']}"
        found[key] = percent(s["successes"], s["episodes"])
        if s["mean_exception_s"] is not None:
            found[f"{key}_exception_s"] = f"{s['mean_exception_s']:.1f} s mean ({s['through_exceptions']} ran)"
        if g["variant"] == "c" and s["mean_time_s"] is not None:
            found[f"{key}_time"] = f"{s['mean_time_s']:.1f} s mean (demonstration {demo_s[g['peg']]:.1f} s)"
    return found


TABLES_I_II = "in Tables I-II, images absent from the text copy"
COMPARISON = Comparison(
    paper="003",
    title="Solving peg-in-hole tasks by human demonstration and exception strategies",
    benchmark="lfd",
    rows=(
        Row("round peg, no phase stopping (feedback on, no exceptions)", "66 % (shaft and round peg)", "round_b"),
        Row("round peg, phase stopping + exception strategies", "100 % (shaft and round peg)", "round_d"),
        Row("round peg, phase stopping, no exceptions (Table I)", TABLES_I_II, "round_c"),
        Row("square peg, phase stopping, no exceptions (Table I)", TABLES_I_II, "square_c"),
        Row("square peg, phase stopping + exception strategies (Table II)", TABLES_I_II, "square_d"),
        Row("exception strategies: extra time, round peg", "25 s mean over the standard time", "round_d_exception_s"),
        Row("exception strategies: extra time, square peg", "25 s mean over the standard time", "square_d_exception_s"),
        Row("insertion time with phase stopping, round peg", "6.7 s mean, shaft (demonstration 5 s)", "round_c_time"),
        Row("round, (c) with pegbt's time scaling for eq. 15", "- (pegbt's variant)", "round_c-time"),
        Row("round, (d) with pegbt's time scaling for eq. 15", "- (pegbt's variant)", "round_d-time"),
        Row("square, (d) with pegbt's time scaling for eq. 15", "- (pegbt's variant)", "square_d-time"),
        Row("round, (d) with pegbt's search by points in the circle", "- (pegbt's variant)", "round_d-points"),
        Row("square, (d) with pegbt's search by points in the circle", "- (pegbt's variant)", "square_d-points"),
    ),
    headline=headline,
    differences=(
        (
            "embodiment",
            "Kuka LWR in Cartesian compliance (and a UR5, Tables III-IV)",
            "the cells' impedance-controlled arm, pose commands only",
            "the same",
        ),
        (
            "parts",
            "Cranfield benchmark: shaft, round and square pegs (some 'tight')",
            "round and square 20 mm pegs in 20.3 mm bores (0.15 mm radial), 0.5 mm chamfer; no shaft",
            "the same",
        ),
        ("clearance", "not in the text (Tables I-II are images)", "0.15 mm radial", "0.15 mm radial"),
        ("plate placement", "random in a 0.5 x 0.2 m area", "random in 0.5 x 0.2 m, +-20 deg yaw", "the same"),
        (
            "initial (vision) error",
            "Kinect pose estimate, 'up to 5 mm', larger at the edges (Fig. 7)",
            "in-plane Gaussian, std 0.5 mm at the centre to 2.5 mm at the edge, clipped at 5 mm (5 mm read as 2 sigma)",
            "std 1 mm at the centre to 3.5 mm at the edge, clipped at 5 mm",
        ),
        (
            "search",
            "random increments within a 1.5 cm circle (eq. 18), no bound given",
            "eq. 18's random walk, stopped after 25 s (pegbt's bound); pegbt's points in the circle as (d-points)",
            "the same",
        ),
        ("success", "the peg inserted", "25 mm deep and within 3 deg", "the same"),
        ("trials", "50 per group", "`--episodes` per group (003: 50): the counts are in the rows", "the same"),
    ),
    unreproducible=(
        "The shaft: no Cranfield shaft is modelled (its clearance and length are not in the paper's text); the "
        "round peg stands in for 003's shaft-and-round-peg groups.",
        "Tables I-IV's figures: the tables are images missing from the text copy, so only the 66 % and 100 % of "
        "sec. 5 are compared.",
        "The vision error's distribution: 003 gives a 5 mm bound and its growth towards the edges, not a "
        "distribution; both pegbt protocols are readings of it. The Kinect's depth (z) error is not modelled: "
        "perception errs in the table plane only (003's Approaching removes a z error by contact).",
        "The real LWR's joint-torque sensing and compliance, and the human demonstration: pegbt's demonstration "
        "is a scripted teacher in the simulation (docs/lfd.md).",
        "The UR5 experiments (Tables III-IV, a high-gain non-compliant controller): not run.",
    ),
)


def main(argv: list[str] | None = None) -> None:
    from pegbt.skills.dmp.demonstration import load_demonstration
    from pegbt.skills.leaves.demonstration import resolve_demonstration

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--protocol", choices=PROTOCOLS, default="pegbt", help="003's experiment or pegbt's own")
    parser.add_argument("--episodes", type=int, default=50, help="episodes per group (003: 50)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=1000, help="first seed of every group")
    parser.add_argument(
        "--shift", type=float, nargs=2, default=[0.25, 0.1], metavar=("X", "Y"), help="plate shift bounds in x, y, m"
    )
    parser.add_argument("--ilc-seeds", type=int, default=3, help="part poses for ILC (seeds from --seed; pegbt only)")
    parser.add_argument("--ilc-iterations", type=int, default=5)
    parser.add_argument("--out", default=None, help="JSON path (default benchmarks/results/); no tables then")
    parser.add_argument(
        "--page", action="store_true", help="only rewrite docs/papers/003-like-for-like.md from the results"
    )
    args = parser.parse_args(argv)
    if args.page:
        print(f"wrote {publish_comparison(COMPARISON)}")
        return

    grid = GROUPS[args.protocol]
    seeds = list(range(args.seed, args.seed + args.episodes))
    jobs = [(args.protocol, peg, variant, tuple(args.shift), seed) for peg, variant in grid for seed in seeds]
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    started = time.monotonic()
    runs: dict[str, list[dict[str, Any]]] = {}
    with ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        results = list(pool.map(_episode, jobs, chunksize=max(1, args.episodes // 2)))
        if args.protocol == "pegbt" and args.ilc_seeds > 0:
            ilc_seeds = list(range(args.seed, args.seed + args.ilc_seeds))
            runs = dict(zip(PEGS, pool.map(ilc, PEGS, [ilc_seeds] * 2, [args.ilc_iterations] * 2), strict=True))
    wall_s = time.monotonic() - started
    groups = []
    for i, (peg, variant) in enumerate(grid):
        episodes = results[i * args.episodes : (i + 1) * args.episodes]
        groups.append({"peg": peg, "variant": variant, "summary": summarise(episodes), "runs": episodes})
    demo_s = {peg: load_demonstration(resolve_demonstration(demo)).duration for peg, (_, demo) in PEGS.items()}
    data = {
        "protocol": args.protocol,
        "command": " ".join(["python -m benchmarks.lfd", *(sys.argv[1:] if argv is None else argv)]),
        "seeds": f"{args.seed}-{args.seed + args.episodes - 1}",
        "episodes_per_group": args.episodes,
        "seed": args.seed,
        "shift_m": args.shift,
        "wall_s": wall_s,
        "machine_load": f"{load} at the start",
        "demo_s": demo_s,
        "groups": groups,
        "ilc_iterations": args.ilc_iterations,
        "ilc": runs,
    }
    path = write_result("lfd", data, result_path("lfd", args.protocol, args.out))
    table = markdown(data)
    print(table)
    if args.out is None:
        TABLES[args.protocol].write_text(table)
        print(f"wrote {path}, {TABLES[args.protocol]} and {publish_comparison(COMPARISON)}")
    else:
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
