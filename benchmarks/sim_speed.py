"""Speed of each shipped cell (docs/design.md, "Runner, CLI, tests":
benchmarks write JSON, never timed test assertions).

physics_steps_per_s: mj_step alone, the peg pressed into its hole.
closed_loop_rtf: simulated seconds per wall second with one arm command every control period
(8 ms), reading the wrench and pose each period, as a tree would.

    python -m benchmarks.sim_speed [--out FILE] [--seconds 5]

Target (issue 3): closed-loop real-time factor >= 12 on round_hole.

Whole episodes of the shipped trees, with mj_step timed inside them, are measured by
`benchmarks.throughput` (issue 11). This benchmark stays for what that one does not give: every
cell, including those no shipped tree runs on, and the physics alone on a peg at rest in its
hole, the upper bound of a cell's speed.
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from benchmarks._common import write_result
from pegbt.sim import load_cell
from pegbt.sim.cell import MujocoCell
from pegbt.sim.cellfile import cell_names
from pegbt.sim.episode import MujocoEpisode

SOFT = np.array([300.0, 300.0, 0.0, 2.0, 2.0, 4.0])
DAMP = np.array([90.0, 90.0, 250.0, 0.3, 0.3, 0.3])


def closed_loop(cell: MujocoCell, seconds: float) -> tuple[float, MujocoEpisode]:
    ep = cell.episode(0)
    hole = ep.task.true_hole_pose()
    arm, wrist = ep.capabilities["arm"], ep.capabilities["wrist"]
    start = time.perf_counter()
    while ep.clock.time < seconds and ep.task.should_terminate_episode() is None:
        wrist.wrench()
        arm.tcp_pose()
        arm.command_wrench(np.array([0, 0, -10.0, 0, 0, 0]), hole, SOFT, DAMP, hole)
        ep.advance()
    return ep.clock.time / (time.perf_counter() - start), ep


def raw_steps(ep: MujocoEpisode, steps: int = 4000) -> float:
    start = time.perf_counter()
    mujoco.mj_step(ep.model, ep.data, steps)
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", help="default: benchmarks/results/sim_speed.json")
    parser.add_argument("--seconds", type=float, default=5.0, help="simulated seconds per cell")
    args = parser.parse_args()
    results = {}
    for name in cell_names():
        cell = load_cell(name)
        rtf, ep = closed_loop(cell, args.seconds)  # ends with the peg in contact, in its hole
        results[name] = {
            "physics_steps_per_s": round(raw_steps(ep)),
            "closed_loop_rtf": round(rtf, 2),
            "contacts": int(ep.data.ncon),
        }
        print(name, results[name], flush=True)
    write_result("sim_speed", {"mujoco": mujoco.__version__, "target_round_hole_rtf": 12.0, "cells": results}, args.out)


if __name__ == "__main__":
    main()
