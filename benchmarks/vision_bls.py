"""002 on the large_hole cells: the adjustment from the contact wrench with incremental learning
(Tables 1-2), the learnt model transferred to 18/20 mm (Table 3), the comparison with small
DNNs (sec. 4.2.1), vision-only hole localisation (sec. 4.1), and the whole framework (sec. 4.3).

    python -m benchmarks.vision_bls [--blocks dev,fresh] [--seed S] [--sets 3] [--poses 50]
                                    [--dnn-poses 10] [--vision 30] [--framework 10] [--out FILE]
    python -m benchmarks.vision_bls --tables RESULT.json... (the markdown of blocks run apart)

- Tables 1-2: `--sets` sets of `--poses` start poses, OA in [3, 5] mm, OB in [17, 23] mm, alpha in
  [0, 360) deg (002 sec. 4.2.1), on large_hole (36/38 mm) with exact perception, so that what is
  measured is the adjustment alone (as 002's simulator: poses relative to the true hole). Each set
  starts from the shipped BLS and learns across its poses (eq. 8-10); the same poses are run once
  more without learning. A pose fails past 30 adjustments (002), or when a move would take the tip
  10 mm off the axis. Reported: success per set, mean adjustments of the successes per block of 5.
- Table 3: the model learnt over the sets, then learning on, on large_hole_small (18/20 mm), two
  sets: success, share done in <= 3 and <= 5 adjustments.
- DNNs: NN_3, DNN_10, DNN_20, DNN_50 trained (torch) on the same 16 samples, `--dnn-poses` poses.
- Vision: `--vision` episodes per cell, hole tilted 0-5 deg (the cell's range) and shifted up to
  +-20 mm: position and normal error of LocateHole's pipeline against the truth, time per frame
  rendered and per localisation.
- Framework: trees/vision_adjust_insertion.yaml on both cells, `--framework` episodes each.

Seed blocks as the other benchmarks: `dev` starts at 0, `fresh` at 1000 x MMDD of the measuring
day (fixed before looking); set j's poses come from numpy's generator seeded [start, j], and its
episodes have seeds start + 100 j + i. The docs quote `fresh`.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
from rich.progress import Progress

from benchmarks._common import HISTORY, write_result
from benchmarks.lock_insertion import fresh_seed
from pegbt.core.pose import Pose
from pegbt.skills.leaves.adjustment import ROLE, load_model
from pegbt.trees.cli.console import console, episode_progress
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.learning.bls.data import EXACT_PERCEPTION, collect
from pegbt.trees.runs.batch import RunRequest, run_batch
from pegbt.trees.runs.cell_choice import open_cell
from pegbt.trees.testing import FinalBlackboard

ROOT = Path(__file__).resolve().parents[1]
ADJUST = ROOT / "trees" / "learning" / "bls" / "adjust.yaml"
FRAMEWORK = str(ROOT / "trees" / "vision_adjust_insertion.yaml")
CELLS = {  # cell -> the tree's depth (1 mm past the success depth) and the diameters LocateHole seeks
    "large_hole": ("39 mm", ["30 mm", "46 mm"]),
    "large_hole_small": ("29 mm", ["15 mm", "25 mm"]),
}
LONG = {"time_limit": "80 s"}  # 30 adjustments of about 1.5 s each must fit
MAX_ADJUSTMENTS = 30


def poses(start: int, index: int, count: int) -> list[tuple[float, float, float]]:
    """(OA, OB, alpha) of set `index`: 002 sec. 4.2.1's ranges."""
    rng = np.random.default_rng([start, index])
    return [
        (float(rng.uniform(0.003, 0.005)), float(rng.uniform(0.017, 0.023)), float(rng.uniform(0.0, 2 * math.pi)))
        for _ in range(count)
    ]


def adjust_set(
    cell: str, model: Any, starts: list[tuple[float, float, float]], seed: int, learn: bool, progress: Progress
) -> list[dict[str, Any]]:
    """Each start in order with one shared model (learning carries over), one episode each."""
    opened = open_cell(cell, {**EXACT_PERCEPTION, **LONG})
    task = progress.add_task("episodes", total=len(starts), ok=0)
    rows, ok = [], 0
    for i, (oa, ob, alpha) in enumerate(starts):
        params = {"oa": oa, "ob": ob, "alpha": alpha, "learn": learn, "depth": CELLS[cell][0]}
        board = FinalBlackboard()
        result = run_episode(
            load_tree(ADJUST, params=params), opened, seed + i, observers=[board], models={ROLE: model}
        )
        ok += result.success
        rows.append(
            {
                "oa_mm": round(oa * 1e3, 3),
                "ob_mm": round(ob * 1e3, 3),
                "alpha_deg": round(math.degrees(alpha), 2),
                "success": result.success,
                "adjustments": board.values.get("adjustments"),
                "reason": result.reason,
                "sim_time_s": round(result.sim_time_s, 2),
            }
        )
        progress.update(task, advance=1, ok=ok)
    progress.remove_task(task)
    return rows


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """002's figures of a set: success, mean adjustments of the successes per block of five."""
    blocks = []
    for first in range(0, len(rows), 5):
        done = [r["adjustments"] for r in rows[first : first + 5] if r["success"]]
        blocks.append(round(float(np.mean(done)), 1) if done else None)
    done = [r["adjustments"] for r in rows if r["success"]]
    return {
        "success_rate": sum(r["success"] for r in rows) / len(rows),
        "mean_adjustments": round(float(np.mean(done)), 2) if done else None,
        "per_block_of_5": blocks,
        "within_3": sum(r["success"] and r["adjustments"] <= 3 for r in rows) / len(rows),
        "within_5": sum(r["success"] and r["adjustments"] <= 5 for r in rows) / len(rows),
        "failures": sorted({r["reason"] for r in rows if not r["success"]}),
    }


def vision(cell: str, episodes: int, seed: int) -> dict[str, Any]:
    """LocateHole's pipeline on `episodes` frames of `cell`, the peg moved out of view as the tree
    moves it: errors against the true hole, time per frame and per localisation."""
    from pegbt.sim import load_cell
    from pegbt.skills.vision.locate import NotFound, locate_hole

    shifted = {"random.hole_shift": ["-20 mm", "20 mm"]}
    mujoco_cell = load_cell(cell, shifted)
    low, high = (float(v.split()[0]) * 1e-3 for v in CELLS[cell][1])
    positions, in_plane, angles, frames, locating, missed = [], [], [], [], [], 0
    for i in range(episodes):
        episode = mujoco_cell.episode(seed + i)
        try:
            tcp = episode.capabilities["arm"].tcp_pose()
            episode.set_tcp_pose(Pose(tcp.position + np.array([0.0, 0.08, 0.06]), tcp.quaternion))
            camera = episode.capabilities["camera"]
            camera.frame()  # the renderer is made at the first frame: not a frame's cost
            started = time.perf_counter()
            frame = camera.frame()
            frames.append(time.perf_counter() - started)
            started = time.perf_counter()
            try:
                located = locate_hole(frame, (low, high))
            except NotFound:
                missed += 1
                continue
            locating.append(time.perf_counter() - started)
            truth = episode.task.true_hole_pose()
            error = located.pose.position - truth.position
            positions.append(float(np.linalg.norm(error)))
            in_plane.append(float(np.linalg.norm(error - (error @ truth.z_axis) * truth.z_axis)))
            angles.append(math.degrees(math.acos(min(1.0, float(located.pose.z_axis @ truth.z_axis)))))
        finally:
            episode.close()

    def stats(values: list[float], scale: float, digits: int) -> dict[str, float]:
        array = np.array(values) * scale
        return {"mean": round(float(array.mean()), digits), "max": round(float(array.max()), digits)}

    return {
        "episodes": episodes,
        "not_found": missed,
        "position_error_mm": stats(positions, 1e3, 3),
        "in_plane_error_mm": stats(in_plane, 1e3, 3),
        "normal_error_deg": stats(angles, 1.0, 3),
        "frame_time_s": stats(frames, 1.0, 3),
        "localisation_time_s": stats(locating, 1.0, 3),
    }


def framework(cell: str, episodes: int, seed: int) -> dict[str, Any]:
    request = RunRequest(FRAMEWORK, params={"depth": CELLS[cell][0], "diameter_range": CELLS[cell][1]}, cell=cell)
    batch = run_batch(request, range(seed, seed + episodes), workers=2)
    return {
        "episodes": len(batch.episodes),
        "success_rate": batch.success_rate,
        "mean_time_s": round(float(np.mean([e.sim_time_s for e in batch.episodes if e.success])), 2),
        "failures": sorted({e.reason for e in batch.episodes if not e.success}),
    }


def dnn_comparison(poses_: list[tuple[float, float, float]], seed: int, progress: Progress) -> dict[str, Any]:
    from pegbt.skills.bls.dnn import DEPTHS, train

    data = collect("large_hole")
    results = {}
    for name in DEPTHS:
        model, loss = train(name, data.wrenches, data.deltas)
        rows = adjust_set("large_hole", model, poses_, seed, False, progress)
        results[name] = {"training_loss_mm2": round(loss, 6), **summary(rows)}
    return results


def run_block(start: int, args: argparse.Namespace, progress: Progress) -> dict[str, Any]:
    sets = [poses(start, j, args.poses) for j in range(args.sets)]
    learning = load_model("adjustment_bls.npz")
    table: dict[str, Any] = {}
    for j, starts in enumerate(sets):
        seed = start + 100 * j
        with_learning = adjust_set("large_hole", learning, starts, seed, True, progress)
        without = adjust_set("large_hole", load_model("adjustment_bls.npz"), starts, seed, False, progress)
        table[f"set{j + 1}"] = {
            "learning": summary(with_learning),
            "no_learning": summary(without),
            "episodes": with_learning,
        }
        print(
            f"set {j + 1}: learning {table[f'set{j + 1}']['learning']}; without {table[f'set{j + 1}']['no_learning']}"
        )
    transfer = {}
    for j in range(2):
        rows = adjust_set(
            "large_hole_small", learning, poses(start, 10 + j, args.poses), start + 1000 + 100 * j, True, progress
        )
        transfer[f"set{j + 1}"] = {**summary(rows), "episodes": rows}
        print(f"transfer {j + 1}: {summary(rows)}")
    dnn = dnn_comparison(sets[0][: args.dnn_poses], start, progress) if args.dnn_poses else {}
    for name, r in dnn.items():
        print(name, {k: r[k] for k in ("success_rate", "mean_adjustments", "failures")})
    seen = {cell: vision(cell, args.vision, start) for cell in CELLS} if args.vision else {}
    print("vision", seen)
    whole = {cell: framework(cell, args.framework, start) for cell in CELLS} if args.framework else {}
    print("framework", whole)
    return {"table1_2": table, "table3_transfer": transfer, "dnn": dnn, "vision": seen, "framework": whole}


def markdown(blocks: dict[str, dict[str, Any]]) -> str:
    lines = []
    for name, block in blocks.items():
        first = block["seeds_from"]
        lines += [f"### {name} block (seeds from {first})", ""]
        lines += ["Tables 1-2 (36/38 mm): mean adjustments of the successes per block of five", ""]
        head = ["set", "learning", "success", *(f"{5 * i + 1}-{5 * i + 5}" for i in range(10)), "mean"]
        lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for set_name, r in block["table1_2"].items():
            for mode in ("learning", "no_learning"):
                s = r[mode]
                cells = [str(b) if b is not None else "-" for b in s["per_block_of_5"]]
                row = [set_name, "on" if mode == "learning" else "off", f"{s['success_rate'] * 100:.0f} %", *cells]
                lines.append("| " + " | ".join([*row, str(s["mean_adjustments"])]) + " |")
        lines += ["", "Table 3 (learnt model on 18/20 mm, learning on)", ""]
        lines += ["| set | success | <= 3 adjustments | <= 5 adjustments | mean |", "|---|---|---|---|---|"]
        for set_name, s in block["table3_transfer"].items():
            row = [set_name, f"{s['success_rate'] * 100:.0f} %", f"{s['within_3'] * 100:.0f} %"]
            lines.append("| " + " | ".join([*row, f"{s['within_5'] * 100:.0f} %", str(s["mean_adjustments"])]) + " |")
        if block["dnn"]:
            lines += ["", "DNN comparison (no learning, same 16 training samples)", ""]
            lines += ["| model | success | mean adjustments | failures |", "|---|---|---|---|"]
            for model, s in block["dnn"].items():
                failures = "; ".join(f[:90] for f in s["failures"][:2]) or "-"
                lines.append(f"| {model} | {s['success_rate'] * 100:.0f} % | {s['mean_adjustments']} | {failures} |")
        if block["vision"]:
            lines += ["", "Vision only (LocateHole's pipeline against the truth)", ""]
            lines += [
                "| cell | frames | not found | position error mean / max (mm) | normal error mean / max (deg) "
                "| frame (s) | localisation (s) |",
                "|---|---|---|---|---|---|---|",
            ]
            for cell, v in block["vision"].items():
                p, n = v["position_error_mm"], v["normal_error_deg"]
                f, t = v["frame_time_s"], v["localisation_time_s"]
                lines.append(
                    f"| {cell} | {v['episodes']} | {v['not_found']} | {p['mean']} / {p['max']} | {n['mean']} / "
                    f"{n['max']} | {f['mean']} | {t['mean']} |"
                )
        if block["framework"]:
            lines += ["", "The framework (trees/vision_adjust_insertion.yaml)", ""]
            lines += ["| cell | episodes | success | mean time (s) |", "|---|---|---|---|"]
            for cell, w in block["framework"].items():
                lines.append(f"| {cell} | {w['episodes']} | {w['success_rate'] * 100:.0f} % | {w['mean_time_s']} |")
        lines.append("")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", default="dev,fresh", help="seed blocks: dev (0-...), fresh (1000 x MMDD)")
    parser.add_argument("--seed", type=int, default=None, help="one custom block starting at S instead")
    parser.add_argument("--sets", type=int, default=3, help="sets of start poses (002: 3)")
    parser.add_argument("--poses", type=int, default=50, help="start poses per set (002: 50)")
    parser.add_argument("--dnn-poses", type=int, default=10, help="poses per DNN (0: none)")
    parser.add_argument("--vision", type=int, default=30, help="frames per cell (002: 30 tests; 0: none)")
    parser.add_argument("--framework", type=int, default=10, help="framework episodes per cell (0: none)")
    parser.add_argument("--out", default=None)
    parser.add_argument(
        "--tables", nargs="+", default=None, metavar="JSON", help="only write the markdown from these results"
    )
    args = parser.parse_args()
    if args.tables:  # blocks measured in separate runs (one process each), tabled together
        merged = {}
        for file in args.tables:
            merged.update(json.loads(Path(file).read_text())["blocks"])
        table = HISTORY / "vision_bls_tables.md"
        table.write_text(markdown(merged))
        print(f"wrote {table}")
        return
    today = datetime.date.today()
    starts = {"dev": 0, "fresh": fresh_seed(today)}
    starts = {"custom": args.seed} if args.seed is not None else {n: starts[n] for n in args.blocks.split(",")}
    blocks = {}
    with episode_progress(console(stderr=True)) as progress:
        for name, start in starts.items():
            started = time.perf_counter()
            blocks[name] = {"seeds_from": start, **run_block(start, args, progress)}
            blocks[name]["wall_time_s"] = round(time.perf_counter() - started, 1)
    settings = {k: getattr(args, k) for k in ("sets", "poses", "dnn_poses", "vision", "framework")}
    path = write_result("vision_bls", {"date": today.isoformat(), "settings": settings, "blocks": blocks}, args.out)
    print(f"wrote {path}")
    default = settings == {"sets": 3, "poses": 50, "dnn_poses": 10, "vision": 30, "framework": 10}
    if default and list(blocks) == ["dev", "fresh"] and args.out is None:
        table = HISTORY / "vision_bls_tables.md"
        table.write_text(markdown(blocks))
        print(f"wrote {table}")


if __name__ == "__main__":
    main()
