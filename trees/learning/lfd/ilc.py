"""Iterative learning control across repetitions (003 sec. 3.3-3.4, eq. 16-19): the tree runs on
one part pose (one seed) again and again; after each execution the trajectory its
PlayDemonstration leaf adapted with force/torque feedback, sampled on the phase grid, re-fits the
DMP weights (eq. 17) and becomes the demonstration of the next execution, until the measured
wrench matches the demonstrated one. The tree is run as it is, with the params `demo` (the
trajectory of this iteration) and `ilc: true`; the leaf leaves its result on the blackboard."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pegbt.core.files import write_with
from pegbt.skills.dmp.demonstration import Demonstration
from pegbt.trees.engine.cell_contract import Cell, Episode
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.results.result import EpisodeResult

REPLAY = "*/replay"  # the PlayDemonstration node of trees/lfd_cranfield.yaml, whose time is reported


@dataclass(frozen=True)
class Iteration:
    """One execution: its wrench error (RMS of eq. 16's e over the phase grid, None when the replay
    did not reach its end), the replay's and the episode's time, and the episode's outcome."""

    index: int
    wrench_error: float | None
    replay_time: float | None
    episode_time: float
    status: str
    reason: str


class AdaptedTrajectory(Observer[Episode]):
    """Takes what the replay left on the blackboard when the episode ends (under any scope)."""

    def __init__(self) -> None:
        self.adapted: Demonstration | None = None
        self.error: float | None = None

    def episode_ended(self, run: Run[Episode], result: EpisodeResult) -> None:
        for key, value in run.ctx.blackboard.items():
            if key.rsplit("/", 1)[-1] == "adapted_demonstration":
                self.adapted = value
            elif key.rsplit("/", 1)[-1] == "wrench_error":
                self.error = float(value)


def learn(
    tree: str,
    cell: Cell[Episode],
    seed: int,
    demo: str,
    iterations: int,
    workdir: Path,
    params: Mapping[str, Any] | None = None,
    progress: Callable[[Iteration], None] = lambda _: None,
) -> tuple[list[Iteration], Demonstration | None]:
    """Run `iterations` executions of `tree` on `cell` at `seed`, each from the trajectory the last
    one adapted (the first from `demo`); the adapted trajectories are written to `workdir`. Returns
    the iterations and the last adapted trajectory (None if no replay reached its end)."""
    current, last = demo, None
    history: list[Iteration] = []
    for k in range(iterations):
        spec = load_tree(tree, params={**(params or {}), "demo": current, "ilc": True})
        taken = AdaptedTrajectory()
        result = run_episode(spec, cell, seed, observers=[taken])
        stages = result.stages_of(REPLAY)
        ended = stages[-1].end_s if stages and stages[-1].end_s is not None else result.sim_time_s
        replay = ended - stages[-1].start_s if stages and taken.error is not None else None
        step = Iteration(k, taken.error, replay, result.sim_time_s, result.status, result.reason)
        history.append(step)
        progress(step)
        if taken.adapted is not None:
            last = taken.adapted
            path = workdir / f"iteration_{k}.npz"
            last.save(path)
            current = str(path)
    return history, last


def plot(history: list[Iteration], demonstration_time: float, out: Path, title: str) -> None:
    """Wrench error and replay time per iteration, the demonstration's time as a line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    done = [h for h in history if h.wrench_error is not None]
    fig, (error_axes, time_axes) = plt.subplots(1, 2, figsize=(9, 3.5), layout="constrained")
    error_axes.plot([h.index for h in done], [h.wrench_error for h in done], "o-")
    error_axes.set(xlabel="iteration", ylabel="RMS wrench error e [N]", title="force/torque error (003 eq. 16)")
    error_axes.set_ylim(bottom=0.0)
    time_axes.plot([h.index for h in done], [h.replay_time for h in done], "o-", label="replay")
    time_axes.axhline(demonstration_time, color="grey", linestyle="--", label="demonstration")
    time_axes.set(xlabel="iteration", ylabel="time [s]", title="replay time")
    time_axes.legend()
    fig.suptitle(title)
    try:
        write_with(out, fig.savefig)
    finally:
        plt.close(fig)
