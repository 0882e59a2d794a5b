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

Seeds: episode i of every group has seed `--seed` + i. Development used block 0-79 (`--seed 0`);
the reported block is the fresh one of the measuring day, 1000 x MMDD (`--seed` defaults to it),
measured once after the last change. Writes benchmarks/results/assembly_angle.json and
benchmarks/results/history/assembly_angle_table.md.

    python -m benchmarks.assembly_angle [--episodes 80] [--search-episodes 50] [--workers 2] [--seed S]
"""

from __future__ import annotations

import argparse
import datetime
import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks._common import HISTORY, write_result
from benchmarks.lock_insertion import fresh_seed

ROOT = Path(__file__).resolve().parents[1]
TREE = str(ROOT / "trees" / "assembly_angle_insertion.yaml")
TABLE = HISTORY / "assembly_angle_table.md"
PEGS = {"stiff": "round_hole", "soft": "round_hole_soft"}
TILTS = (20, 40, 50)
METHODS = {"generalise": "000: DMPs, DC-DMPs, RBF reference, correction", "replay": "003: one demonstration replayed"}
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


def _insertion(job: tuple[str, int, str, int]) -> dict[str, Any]:
    """One insertion; the replay runs without the exception strategies (it is compared alone)."""
    from pegbt.trees.engine.runner import run_episode
    from pegbt.trees.engine.standins import StandIn

    peg, tilt, method, seed = job
    cell_params = {"random.peg_tilt": [f"{tilt} deg", f"{tilt} deg"]}
    tree, cell = _open((peg, tilt, method), {"insertion": method}, PEGS[peg], cell_params)
    alone = () if method == "generalise" else ((FALLBACK, StandIn.fail(reason="compared alone")),)
    result = run_episode(tree, cell, seed, alone)
    stage = result.stages_of(f"/assembly/tilted/{method}")
    fallback = method == "generalise" and bool(result.stages_of(FALLBACK))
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
        f"Measured by `python -m benchmarks.assembly_angle --episodes {data['episodes_per_group']} "
        f"--replay-episodes {data['replay_episodes']} --search-episodes {data['search']['episodes']} --seed {first}` "
        f"({data['wall_s']:.0f} s wall, {data['machine_load']}): seeds from {first} in every group, "
        f"{first}-{first + data['search']['episodes'] - 1} for the search. The replay runs without the exception "
        "strategies (the method alone); GeneraliseInsertion with them, as the tree ships, 'insertion alone' "
        "counting only the episodes that needed none. Times are simulated seconds (means of the successes).",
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


def main(argv: list[str] | None = None) -> None:
    from pegbt.trees.cli.console import console, episode_progress

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=80, help="insertion episodes per group (000: 80)")
    parser.add_argument(
        "--replay-episodes", type=int, default=40, help="of each group for the 003 replay (its first seeds)"
    )
    parser.add_argument("--search-episodes", type=int, default=50, help="search episodes (000: 50)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=fresh_seed(datetime.date.today()), help="first seed of every group")
    parser.add_argument("--out", default=None, help="JSON path (default benchmarks/results/)")
    args = parser.parse_args(argv)

    load = _load()
    started = time.monotonic()
    counts = {"generalise": args.episodes, "replay": min(args.replay_episodes, args.episodes)}
    jobs = [
        (peg, tilt, method, seed)
        for peg in PEGS
        for tilt in TILTS
        for method in METHODS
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
            for method in METHODS:
                runs = sorted(
                    (e for e in insertions if (e["peg"], e["tilt_deg"], e["method"]) == (peg, tilt, method)),
                    key=lambda e: e["seed"],
                )
                group = {"peg": peg, "tilt_deg": tilt, "method": method}
                groups.append({**group, "summary": summarise(runs), "runs": runs})
    data = {
        "episodes_per_group": args.episodes,
        "replay_episodes": counts["replay"],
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
    path = write_result("assembly_angle", data, args.out)
    table = markdown(data)
    if args.out is None:
        TABLE.write_text(table)
    print(table)
    print(f"wrote {path}" + ("" if args.out else f" and {TABLE}"))


if __name__ == "__main__":
    main()
