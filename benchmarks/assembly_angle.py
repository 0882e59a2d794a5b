"""000's evaluation (sec. 4) of the tilted insertion on the round_hole cells, with
trees/assembly_angle_insertion.yaml:

- the force/torque prediction (000 Fig. 12-13): the shipped demonstrations split 40/10, the
  weighted RBF networks (eq. 30-33) against the per-dimension LWR of 000's references [22, 24],
  RMS error per dimension over each held-out demonstration;
- the search stage (000 sec. 4.2.1): ThreePointContact from random start poses (the cell's 20-50
  deg tilt at any azimuth, its hole shift and perception error), judged from ground truth: the
  tip's lowest rim point in the bore, the peg on the edge (`InsertionTask.tip_in_mouth`);
- the insertion (000 sec. 4.2.2, 4.3) from 20, 40 and 50 deg initial tilt (the demonstrations
  span 30-40 deg, so 20 and 50 lie outside them), any azimuth, for the stiff peg (`round_hole`)
  and the soft one (`round_hole_soft`), with GeneraliseInsertion and with 003's single-
  demonstration replay (`--param insertion=replay`) on the same episodes: success of the whole
  tree, of the insertion method alone (no exception strategy entered), time and peak force.

`--methods` picks among generalise, replay and generalise-time (GeneraliseInsertion with
pegbt's whole-DMP time scaling in place of eq. 38's phase stopping).

`--protocol paper` runs 000's experiment (sec. 4.2-4.3) instead: 80 episodes per peg of the method
alone (ThreePointContact then GeneraliseInsertion; the spiral fallback stood in by a failure), the
initial tilt 20, 40 or 50 deg in turn by seed, any azimuth (every quadrant), plus the search's 50;
it writes benchmarks/results/assembly_angle_paper.json and benchmarks/results/history/assembly_angle_table_paper.md.
Both protocols regenerate docs/papers/000-like-for-like.md (what differs, and what the cells cannot reproduce).

Seeds: episode i of every group has seed `--seed` + i. Development used block 0-79 (`--seed 0`);
the reported block is a fresh one (`--seed` defaults to the day's, 1000 x MMDD), measured once
after the last change. Writes benchmarks/results/assembly_angle.json and
benchmarks/results/history/assembly_angle_table.md
(and _paper.md for 000's protocol).

    python -m benchmarks.assembly_angle [--protocol pegbt|paper] [--episodes 80] [--search-episodes 50]
        [--methods generalise replay] [--workers 2] [--seed S]
"""

from __future__ import annotations

import argparse
import datetime
import multiprocessing
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks._common import HISTORY, write_result
from benchmarks._papers import PROTOCOLS, Comparison, Row, percent, publish_comparison, result_path
from benchmarks.lock_insertion import fresh_seed

ROOT = Path(__file__).resolve().parents[1]
TREE = str(ROOT / "trees" / "assembly_angle_insertion.yaml")
TABLES = {"pegbt": HISTORY / "assembly_angle_table.md", "paper": HISTORY / "assembly_angle_table_paper.md"}
PEGS = {"stiff": "round_hole", "soft": "round_hole_soft"}
TILTS = (20, 40, 50)
METHODS = {
    "generalise": "000: DMPs, DC-DMPs, RBF reference, correction",
    "replay": "003: one demonstration replayed",
    "generalise-time": "000, with pegbt's time scaling for eq. 38",
}
METHOD_PARAMS: dict[str, dict[str, Any]] = {
    "generalise": {"insertion": "generalise"},
    "replay": {"insertion": "replay"},
    "generalise-time": {"insertion": "generalise", "phase_stopping": "time"},
}
PAPER_EPISODES = 80  # 000 sec. 4.2.2, 4.3: 80 sets per peg
SEARCH_NODE = "/assembly/tilted/ThreePointContact"
FALLBACK = "/assembly/recover"

_opened: dict[tuple, tuple] = {}


def _open(key: tuple, params: dict[str, Any], cell: str, cell_params: dict[str, Any]) -> tuple:
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.runs.cell_choice import open_cell

    if key not in _opened:
        _opened[key] = (load_tree(TREE, params), open_cell(cell, cell_params))
    return _opened[key]


def _search(seed: int) -> dict[str, Any]:
    """One search from the cell's random start; the truth is read when ThreePointContact ends."""
    from py_trees.common import Status

    from pegbt.trees.engine.observers import Observer
    from pegbt.trees.engine.runner import run_episode
    from pegbt.trees.engine.standins import StandIn

    class SearchEnd(Observer):
        in_mouth: bool | None = None

        def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
            if path == SEARCH_NODE and new in (Status.SUCCESS, Status.FAILURE) and self.in_mouth is None:
                self.in_mouth = new == Status.SUCCESS and self.run.episode.task.tip_in_mouth()
                self.time = now

        def episode_started(self, run: Any) -> None:
            self.run = run

        def should_stop(self, run: Any) -> str | None:
            return "search ended" if self.in_mouth is not None else None

    tree, cell = _open(("search",), {}, "round_hole", {})
    probe = SearchEnd()
    result = run_episode(tree, cell, seed, (("/assembly/tilted/generalise", StandIn.succeed()),), observers=[probe])
    return {
        "seed": seed,
        "success": bool(probe.in_mouth),
        "time_s": getattr(probe, "time", result.sim_time_s),
        "reason": result.reason,
        "peak_force_n": result.peak_force_n,
    }


def _insertion(job: tuple[str, str, int, str, int]) -> dict[str, Any]:
    """One insertion; the replay runs without the exception strategies (it is compared alone), and
    so does every method under 000's protocol."""
    from pegbt.trees.engine.runner import run_episode
    from pegbt.trees.engine.standins import StandIn

    protocol, peg, tilt, method, seed = job
    cell_params = {"random.peg_tilt": [f"{tilt} deg", f"{tilt} deg"]}
    tree, cell = _open((peg, tilt, method), METHOD_PARAMS[method], PEGS[peg], cell_params)
    with_fallback = protocol == "pegbt" and method != "replay"
    alone = () if with_fallback else ((FALLBACK, StandIn.fail(reason="compared alone")),)
    result = run_episode(tree, cell, seed, alone)
    stage = result.stages_of(f"/assembly/tilted/{METHOD_PARAMS[method]['insertion']}")
    fallback = with_fallback and bool(result.stages_of(FALLBACK))
    success = result.status == "SUCCESS"
    return {
        "peg": peg,
        "tilt_deg": tilt,
        "method": method,
        "seed": seed,
        "success": success,
        "method_success": success and not fallback,
        "fallback": fallback,
        "sim_time_s": result.sim_time_s,
        "insertion_s": (stage[0].end_s or result.sim_time_s) - stage[0].start_s if stage else None,
        "peak_force_n": result.peak_force_n,
        "reason": result.reason,
        "insertion_reason": stage[0].reason if stage else None,  # why the method itself failed
    }


def prediction(train: int = 40) -> dict[str, Any]:
    """000 Fig. 12-13: RMS prediction error per dimension on the held-out demonstrations."""
    from pegbt.skills.force_profile import DIMENSIONS, LocallyWeightedProfile, ProfileModel
    from pegbt.skills.leaves.assembly_angle import _load_set, profile_demonstration

    demos = _load_set("round_hole_tilted")
    profiles = [profile_demonstration(d, t) for d, t in zip(demos.demonstrations, demos.tasks, strict=True)]
    fitted, held_out = profiles[:train], profiles[train:]
    rbf, lwr = ProfileModel.fit(fitted), LocallyWeightedProfile(tuple(fitted))
    errors: dict[str, list[list[float]]] = {"rbf": [], "lwr": []}
    for demo in held_out:
        predicted = {"rbf": rbf.predict(demo.s, rbf.weights(demo.task)), "lwr": lwr.predict(demo.s, demo.task)}
        for name, values in predicted.items():
            errors[name].append(np.sqrt(((values - demo.values) ** 2).mean(axis=0)).tolist())
    summary = {}
    for name, rows in errors.items():
        table = np.array(rows)
        summary[name] = {
            dim: {"median": float(np.median(col)), "min": float(col.min()), "max": float(col.max())}
            for dim, col in zip(DIMENSIONS, table.T, strict=True)
        }
    return {"train": train, "test": len(held_out), "rms_error": summary, "per_demonstration": errors}


def summarise(episodes: list[dict[str, Any]]) -> dict[str, Any]:
    wins = [e for e in episodes if e["success"]]
    alone = [e for e in episodes if e["method_success"]]
    peaks = [e["peak_force_n"] or 0.0 for e in episodes]
    return {
        "episodes": len(episodes),
        "success_rate": len(wins) / len(episodes),
        "method_success_rate": len(alone) / len(episodes),
        "mean_time_s": float(np.mean([e["sim_time_s"] for e in wins])) if wins else None,
        "mean_insertion_s": float(np.mean([e["insertion_s"] for e in alone])) if alone else None,
        "peak_force_n": {"max": float(max(peaks)), "mean": float(np.mean(peaks))},
        "over_40_n": sum(p > 40.0 for p in peaks),
    }


def markdown(data: dict[str, Any]) -> str:
    def pct(rate: float) -> str:
        return f"{100 * rate:.1f} %"

    def num(value: float | None) -> str:
        return "-" if value is None else f"{value:.2f}"

    first = data["seed"]
    lines = [
        f"Measured by `{data['command']}` ({data['wall_s']:.0f} s wall on a shared 2-core machine, "
        f"{data['machine_load']}): seeds from {first} in every group, "
        f"{first}-{first + data['search']['episodes'] - 1} for the search. "
        + (
            "000's protocol: the method alone (no exception strategy), the tilt 20, 40, 50 deg in turn by seed "
            f"(seed - first seed modulo 3), {data['episodes_per_group']} episodes per peg and method (000: 80)."
            if data["protocol"] == "paper"
            else "The replay runs without the exception strategies (the method alone); GeneraliseInsertion with "
            "them, as the tree ships, 'insertion alone' counting only the episodes that needed none."
        )
        + " Times are simulated seconds (means of the successes).",
        "",
        f"Search (000 sec. 4.2.1, 000: 88 %): three-point contact reached in "
        f"{data['search']['successes']} of {data['search']['episodes']} random poses "
        f"({pct(data['search']['success_rate'])}), mean {num(data['search']['mean_time_s'])} s.",
        "",
        "| peg | tilt | method | episodes | success (tree) | insertion alone | mean time (s) | insertion (s) "
        "| peak force max / mean (N) | > 40 N |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for g in data["groups"]:
        s = g["summary"]
        lines.append(
            f"| {g['peg']} | {g['tilt_deg']} deg | {METHODS[g['method']]} | {s['episodes']} | "
            f"{pct(s['success_rate'])} | "
            f"{pct(s['method_success_rate'])} | {num(s['mean_time_s'])} | {num(s['mean_insertion_s'])} | "
            f"{s['peak_force_n']['max']:.1f} / {s['peak_force_n']['mean']:.1f} | {s['over_40_n']} |"
        )
    p = data["prediction"]
    lines += [
        "",
        f"Force/torque prediction (000 Fig. 12-13), {p['train']} demonstrations fitted, {p['test']} held out: RMS "
        "error per held-out demonstration, median (min-max); F in N, F_p-a in rad, T_p in N m.",
        "",
        "| method | F_z | F_p | F_p-a | T_p |",
        "|---|---|---|---|---|",
    ]
    for name, label in (("rbf", "000: weighted RBF networks (eq. 30-33)"), ("lwr", "[22, 24]: LWR per dimension")):
        cells = [f"{v['median']:.3f} ({v['min']:.3f}-{v['max']:.3f})" for v in p["rms_error"][name].values()]
        lines.append(f"| {label} | {' | '.join(cells)} |")
    return "\n".join(lines) + "\n"


def _load() -> str:
    one, five, _ = (float(x) for x in Path("/proc/loadavg").read_text().split()[:3])
    return f"load average {one:.1f} / {five:.1f} at the start"


def headline(data: dict[str, Any]) -> dict[str, str]:
    """The figures docs/papers/000-like-for-like.md sets beside 000's (`COMPARISON`), by key."""
    search = data["search"]
    found = {"search": percent(search["successes"], search["episodes"])}
    for peg in PEGS:
        for method in METHODS:
            runs = [e for g in data["groups"] if (g["peg"], g["method"]) == (peg, method) for e in g["runs"]]
            if runs:
                if data["protocol"] == "pegbt":  # the paper's protocol has no fallback to count
                    found[f"{peg}_{method}"] = percent(sum(e["success"] for e in runs), len(runs))
                found[f"{peg}_{method}_alone"] = percent(sum(e["method_success"] for e in runs), len(runs))
    return found


COMPARISON = Comparison(
    paper="000",
    title="Generalization of orientation trajectories and force-torque profiles for learning human assembly skill",
    benchmark="assembly_angle",
    rows=(
        Row("three-point-contact search", "88 % (50)", "search"),
        Row("stiff peg, the method alone", "93.75 % (80, aluminium)", "stiff_generalise_alone"),
        Row("stiff peg, the tree (exception fallback kept)", "- (pegbt's tree)", "stiff_generalise"),
        Row("stiff peg, eq. 38 as pegbt's time scaling, alone", "- (pegbt's variant)", "stiff_generalise-time_alone"),
        Row("soft peg, the method alone", "86.25 % (80, silicone sleeve)", "soft_generalise_alone"),
        Row("soft peg, the tree (exception fallback kept)", "- (pegbt's tree)", "soft_generalise"),
        Row("stiff peg, 003's single-demonstration replay", "Table 1 (compared methods [22, 24])", "stiff_replay"),
    ),
    differences=(
        (
            "embodiment",
            "a UR10 with a wrist F/T sensor, 125 Hz",
            "the cell's impedance-controlled arm, 125 Hz",
            "the same",
        ),
        (
            "peg and hole",
            "25 mm in 25.3 mm (0.15 mm radial)",
            "25 mm in 25.3 mm, 0.5 mm chamfer, 40 mm deep",
            "the same",
        ),
        (
            "soft peg",
            "3D-printed core with a silicone sleeve: deformation and adhesion",
            "a compliant contact layer (10-20 kN/m, 2 mm) on a rigid peg: no deformation of the shape, no adhesion",
            "the same",
        ),
        (
            "initial pose",
            "dragged by hand to a random pose; 20, 40, 50 deg tilt in every quadrant",
            "20, 40, 50 deg "
            "in turn, any azimuth, tip 0-3 mm off and 3-8 mm above the perceived hole, vision error as the cell's",
            "each tilt a group of its own, otherwise the same",
        ),
        (
            "method",
            "search, then the generalised insertion",
            "the same, no fallback",
            "with 003's spiral search as a fallback after a failed insertion",
        ),
        ("success", "the peg inserted", "38 mm deep (bore 40 mm) and within 3 deg", "the same"),
        (
            "trials",
            "50 searches; 80 insertions per peg",
            "`--search-episodes` (000: 50), `--episodes` per peg (000: 80): the counts are in the rows",
            "`--episodes` per tilt group",
        ),
    ),
    unreproducible=(
        "The silicone peg: MuJoCo 4.2's flex bodies could model a deformable sleeve, but a calibrated one is out of "
        "reach here: 000 gives no modulus, thickness or adhesion data to calibrate against; the contact with a "
        "0.15 mm radial clearance would need a flex mesh finer than the clearance (sub-0.1 mm elements over a "
        "25 mm peg), far slower than the rigid cell on a 2-core machine (not tried); and MuJoCo has no "
        "surface adhesion between contacting bodies (its adhesion actuators pull along the contact normal, not the "
        "stick of silicone). The soft peg is the compliant-contact stand-in, so its figure is not the 86.25 % "
        "comparison.",
        "The human dragging the robot to a random start: the cell draws the start pose from the ranges above.",
        "The vision system that 'fuzzily' locates the hole: the cell's error model stands in for it.",
    ),
    headline=headline,
)


def main(argv: list[str] | None = None) -> None:
    from pegbt.trees.cli.console import console, episode_progress

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--protocol", choices=PROTOCOLS, default="pegbt", help="000's experiment or pegbt's own")
    parser.add_argument("--episodes", type=int, default=80, help="insertion episodes per group (000: 80)")
    parser.add_argument(
        "--replay-episodes", type=int, default=40, help="of each group for the 003 replay (its first seeds)"
    )
    parser.add_argument("--search-episodes", type=int, default=50, help="search episodes (000: 50)")
    parser.add_argument(
        "--methods",
        nargs="+",
        choices=list(METHODS),
        help="default: generalise and replay (pegbt), generalise (paper)",
    )
    parser.add_argument("--pegs", nargs="+", choices=list(PEGS), default=list(PEGS))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=fresh_seed(datetime.date.today()), help="first seed of every group")
    parser.add_argument("--out", default=None, help="JSON path (default benchmarks/results/); no tables then")
    parser.add_argument(
        "--page", action="store_true", help="only rewrite docs/papers/000-like-for-like.md from the results"
    )
    args = parser.parse_args(argv)
    if args.page:
        print(f"wrote {publish_comparison(COMPARISON)}")
        return

    load = _load()
    started = time.monotonic()
    if args.protocol == "paper":
        methods = args.methods or ["generalise"]
        counts = {m: args.episodes for m in methods}
        jobs = [
            ("paper", peg, TILTS[i % len(TILTS)], method, args.seed + i)
            for peg in args.pegs
            for method in methods
            for i in range(args.episodes)
        ]
    else:
        methods = args.methods or ["generalise", "replay"]
        counts = {m: min(args.replay_episodes, args.episodes) if m == "replay" else args.episodes for m in methods}
        jobs = [
            ("pegbt", peg, tilt, method, seed)
            for peg in args.pegs
            for tilt in TILTS
            for method in methods
            for seed in range(args.seed, args.seed + counts[method])
        ]
    searches = list(range(args.seed, args.seed + args.search_episodes))
    insertions: list[dict[str, Any]] = []
    found: list[dict[str, Any]] = []
    with (
        ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn")) as pool,
        episode_progress(console(stderr=True)) as progress,
    ):
        task = progress.add_task("episodes", total=len(jobs) + len(searches), ok=0)
        futures = [pool.submit(_search, s) for s in searches] + [pool.submit(_insertion, j) for j in jobs]
        ok = 0
        for future in as_completed(futures):
            result = future.result()
            (insertions if "method" in result else found).append(result)
            ok += result["success"]
            progress.update(task, advance=1, ok=ok)
        profile = pool.submit(prediction).result()
    wall_s = time.monotonic() - started
    found.sort(key=lambda e: e["seed"])
    wins = [e for e in found if e["success"]]
    groups = []
    for peg in PEGS:
        for tilt in TILTS:
            for method in methods:
                runs = sorted(
                    (e for e in insertions if (e["peg"], e["tilt_deg"], e["method"]) == (peg, tilt, method)),
                    key=lambda e: e["seed"],
                )
                if runs:
                    group = {"peg": peg, "tilt_deg": tilt, "method": method}
                    groups.append({**group, "summary": summarise(runs), "runs": runs})
    data = {
        "protocol": args.protocol,
        "command": " ".join(["python -m benchmarks.assembly_angle", *(sys.argv[1:] if argv is None else argv)]),
        "seeds": f"{args.seed}-{args.seed + max([*counts.values(), args.search_episodes]) - 1}",
        "episodes_per_group": args.episodes,
        "replay_episodes": counts.get("replay", 0),
        "seed": args.seed,
        "wall_s": wall_s,
        "machine_load": load,
        "search": {
            "episodes": len(found),
            "successes": len(wins),
            "success_rate": len(wins) / len(found) if found else 0.0,
            "mean_time_s": float(np.mean([e["time_s"] for e in wins])) if wins else None,
            "runs": found,
        },
        "groups": groups,
        "prediction": profile,
    }
    path = write_result("assembly_angle", data, result_path("assembly_angle", args.protocol, args.out))
    table = markdown(data)
    print(table)
    if args.out is None:
        TABLES[args.protocol].write_text(table)
        print(f"wrote {path}, {TABLES[args.protocol]} and {publish_comparison(COMPARISON)}")
    else:
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
