"""Throughput of every shipped tree on its own cell (issue 11): how close whole episodes come to
the physics, where the Python time of a tick goes, episodes per hour, and start-up.

    python -m benchmarks.throughput [--episodes 4] [--batch 12] [--trees NAME,...] [--out FILE]

For each tree in `pegbt.trees` (round_hole_insertion, lock_insertion, ...), on its default cell:

- timing: `--episodes` whole episodes (seeds 0..N-1, after one warm-up episode) through
  `run_episode`, with `mujoco.mj_step` timed inside them (the only instrumentation of this
  pass: one clock read per control period). tree_rtf is simulated seconds per wall second of
  whole episodes (set-up included), physics_rtf the same per second inside mj_step,
  contact_physics_rtf that over the control periods with a contact, physics_share the share of
  wall time inside mj_step, python_us_per_tick the wall time outside it per control period;
- parts: the same episodes again with the Python time split by part, each function's own time
  (its callees' taken out) added to its part: `tree` (the composites and decorators, the root's
  tick less the leaves it ran), `leaves` (initialise/update/terminate/check of the leaf
  classes), `controllers` (pegbt.skills.controllers), `classifier` (the contact-state model),
  `sensors` (wrist sensor, tcp pose and twist, perception), `arm` (arm commands into
  actuators), `cell` (the step's fault monitor), `observers` (TickWatcher and the runner's
  observers), `setup` (episode and tree construction) and `runner` (the rest: the tick loop).
  The wrappers cost time themselves, so each part is scaled by the timing pass's Python time
  over this pass's: the split is a proportion, not a second measurement;
- batch: `--batch` episodes through `run_batch` with 1 and 2 worker processes, pool start-up
  included: episodes per hour and the 2-worker speed-up;
- start-up: `pegbt run TREE --episodes 1` in a fresh process: seconds from launching the
  process to the first control period (the first tick has run then), and whether torch was
  imported by the end of the run; for trees with a learnt model, how often it was loaded.

Also the classifier alone: microseconds per window on one thread, numpy forward pass (what the
tree runs) and torch (same weights). The box, its load and the run's settings go into the JSON:
timings on a shared 2-core machine are noisy, ratios measured in one process (physics_share)
much less so.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from benchmarks._common import write_result
from pegbt.trees.engine.loader import SHIPPED_DIR, load_tree
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.runs.batch import RunRequest, run_batch
from pegbt.trees.runs.cell_choice import open_cell

PARTS = ("tree", "leaves", "controllers", "classifier", "sensors", "arm", "cell", "observers", "setup", "runner")


def shipped_trees() -> list[str]:
    return sorted(path.stem for path in SHIPPED_DIR.glob("*.yaml"))


class PhysicsTimer:
    """Wraps `mujoco.mj_step` while active: wall time and simulated time inside it, overall and
    over the calls with a contact before or after the step."""

    def __init__(self) -> None:
        self.wall = self.contact_wall = self.sim = self.contact_sim = 0.0
        self.calls = 0

    @contextlib.contextmanager
    def active(self) -> Iterator[PhysicsTimer]:
        real = mujoco.mj_step

        def timed(model: mujoco.MjModel, data: mujoco.MjData, nstep: int = 1) -> None:
            contact = data.ncon > 0
            start = time.perf_counter()
            real(model, data, nstep)
            wall = time.perf_counter() - start
            sim = nstep * model.opt.timestep
            self.wall += wall
            self.sim += sim
            self.calls += 1
            if contact or data.ncon > 0:
                self.contact_wall += wall
                self.contact_sim += sim

        mujoco.mj_step = timed
        try:
            yield self
        finally:
            mujoco.mj_step = real


class PartProfiler:
    """Own time per part: every wrapped function adds its elapsed time less its wrapped callees'
    to its part, so nested parts (a leaf calling a controller calling the arm) do not overlap."""

    def __init__(self) -> None:
        self.own: dict[str, float] = defaultdict(float)
        self._inner = [0.0]  # per open frame: time spent in wrapped callees
        self._undo: list[Callable[[], None]] = []

    def _enter(self) -> float:
        self._inner.append(0.0)
        return time.perf_counter()

    def _leave(self, part: str, start: float) -> None:
        elapsed = time.perf_counter() - start
        inner = self._inner.pop()
        self.own[part] += elapsed - inner
        self._inner[-1] += elapsed

    def wrap(self, owner: Any, name: str, part: str) -> None:
        original = owner.__dict__[name] if isinstance(owner, type) else getattr(owner, name)
        if isinstance(original, (staticmethod, classmethod, property)):
            return
        profiler = self

        def wrapper(*args: Any, **kwargs: Any) -> Any:
            start = profiler._enter()
            try:
                return original(*args, **kwargs)
            finally:
                profiler._leave(part, start)

        setattr(owner, name, wrapper)
        self._undo.append(lambda: setattr(owner, name, original))

    def wrap_methods(self, cls: type, part: str, names: tuple[str, ...] | None = None) -> None:
        for name, value in list(vars(cls).items()):
            wanted = name in names if names is not None else not name.startswith("__")
            if callable(value) and wanted:
                self.wrap(cls, name, part)

    def timed_tick(self, tick: Callable[[], Iterator[Any]]) -> Callable[[], Iterator[Any]]:
        """The root's tick, its generator's own resumptions counted as `tree` (the runner's
        handling of each yielded node is not)."""

        def run() -> Iterator[Any]:
            nodes = tick()
            while True:
                start = self._enter()
                try:
                    node = next(nodes)
                except StopIteration:
                    return
                finally:
                    self._leave("tree", start)
                yield node

        return run

    def undo(self) -> None:
        while self._undo:
            self._undo.pop()()


class _TimeTheRoot(Observer):
    def __init__(self, profiler: PartProfiler) -> None:
        self.profiler = profiler

    def episode_started(self, run: Run) -> None:
        run.root.tick = self.profiler.timed_tick(run.root.tick)  # type: ignore[method-assign]


def instrument(profiler: PartProfiler) -> None:
    """Wrap the functions of each part (see the module docstring)."""
    import pegbt.skills.controllers as controllers
    import pegbt.trees.engine.runner as runner
    from pegbt.sim.arm import SimArm
    from pegbt.sim.cell import MujocoCell
    from pegbt.sim.perception import SimHoleEstimate
    from pegbt.sim.physics import Physics
    from pegbt.sim.wrist_sensor import SimWristSensor
    from pegbt.skills.contact_state.classifier import ContactStateClassifier
    from pegbt.skills.registry import SkillRegistry
    from pegbt.trees.engine import observers

    for module_name in (
        "admittance",
        "force_position",
        "force_velocity",
        "perturbation_patterns",
        "pose_servo",
        "spiral",
    ):
        module = __import__(f"{controllers.__name__}.{module_name}", fromlist=["_"])
        for value in list(vars(module).values()):
            if isinstance(value, type) and value.__module__ == module.__name__:
                profiler.wrap_methods(value, "controllers")
    profiler.wrap(ContactStateClassifier, "predict", "classifier")
    profiler.wrap_methods(SimWristSensor, "sensors", ("update", "wrench", "zero"))
    profiler.wrap_methods(SimArm, "sensors", ("tcp_pose", "tcp_twist"))
    profiler.wrap_methods(SimHoleEstimate, "sensors", ("perceived_hole_pose",))
    profiler.wrap_methods(SimArm, "arm", ("command_twist", "command_wrench", "hold"))
    profiler.wrap_methods(Physics, "cell", ("_fault",))
    leaf_methods = ("initialise", "update", "terminate", "check", "reset")
    seen: set[type] = set()
    for _, cls in SkillRegistry.default().items():
        for klass in cls.__mro__:
            if klass.__module__.startswith("pegbt.skills") and klass not in seen:
                seen.add(klass)
                profiler.wrap_methods(klass, "leaves", leaf_methods)
    profiler.wrap_methods(observers.TickWatcher, "observers", ("visit", "end_tick"))
    for observer_class in (observers.StageRecorder, observers.PeakForce):
        profiler.wrap_methods(observer_class, "observers")
    profiler.wrap(MujocoCell, "episode", "setup")
    profiler.wrap(runner, "build", "setup")


def episodes(tree_name: str, count: int, profiler: PartProfiler | None = None) -> dict[str, float]:
    """Run seeds 0..count-1 (after a warm-up on seed 1000); wall, sim and physics times."""
    tree = load_tree(str(SHIPPED_DIR / f"{tree_name}.yaml"))
    cell = open_cell(tree.cell)
    extra = [_TimeTheRoot(profiler)] if profiler is not None else []
    run_episode(tree, cell, 1000, observers=extra)
    if profiler is not None:
        profiler.own.clear()
    physics = PhysicsTimer()
    wall = 0.0
    successes = 0
    sim = 0.0
    with physics.active():
        for seed in range(count):
            start = time.perf_counter()
            result = run_episode(tree, cell, seed, observers=extra)
            wall += time.perf_counter() - start
            successes += result.status == "SUCCESS"
            sim += result.sim_time_s
    return {
        "wall": wall,
        "sim": sim,
        "physics": physics.wall,
        "contact_physics": physics.contact_wall,
        "contact_sim": physics.contact_sim,
        "ticks": physics.calls,
        "successes": successes,
    }


def timing(tree_name: str, count: int) -> dict[str, Any]:
    t = episodes(tree_name, count)
    python = t["wall"] - t["physics"]
    return {
        "episodes": count,
        "successes": t["successes"],
        "sim_s": round(t["sim"], 3),
        "wall_s": round(t["wall"], 3),
        "tree_rtf": round(t["sim"] / t["wall"], 2),
        "physics_rtf": round(t["sim"] / t["physics"], 2),
        "contact_physics_rtf": round(t["contact_sim"] / t["contact_physics"], 2) if t["contact_physics"] else None,
        "contact_share_of_sim": round(t["contact_sim"] / t["sim"], 3),
        "physics_share": round(t["physics"] / t["wall"], 3),
        "physics_us_per_tick": round(t["physics"] / t["ticks"] * 1e6, 1),
        "python_us_per_tick": round(python / t["ticks"] * 1e6, 1),
    }


def parts(tree_name: str, count: int, python_us: float) -> dict[str, Any]:
    profiler = PartProfiler()
    instrument(profiler)
    try:
        t = episodes(tree_name, count, profiler)
    finally:
        profiler.undo()
    python = t["wall"] - t["physics"]
    own = dict(profiler.own)
    own["runner"] = python - sum(own.values())
    scale = python_us / (python / t["ticks"] * 1e6)
    return {
        "instrumented_python_us_per_tick": round(python / t["ticks"] * 1e6, 1),
        "us_per_tick": {part: round(own.get(part, 0.0) / t["ticks"] * 1e6 * scale, 1) for part in PARTS},
    }


def batch(tree_name: str, count: int, workers: int) -> dict[str, float]:
    """`count` episodes through run_batch: the rate over the whole batch (pool start-up and
    loading included) and the steady rate, between the first `workers` results and the last."""
    request = RunRequest(str(SHIPPED_DIR / f"{tree_name}.yaml"))
    arrivals: list[float] = []
    start = time.perf_counter()
    result = run_batch(request, range(count), workers=workers, on_result=lambda _: arrivals.append(time.perf_counter()))
    wall = time.perf_counter() - start
    sim = sum(e.sim_time_s for e in result.episodes)
    steady = (count - workers) / (arrivals[-1] - arrivals[workers - 1])
    return {
        "episodes_per_hour": round(count / wall * 3600),
        "steady_episodes_per_hour": round(steady * 3600),
        "rtf": round(sim / wall, 2),
        "wall_s": round(wall, 2),
    }


STARTUP = """
import atexit, json, sys, time
import pegbt.sim.episode as episode
import pegbt.skills.contact_state.classifier as classifier
from pegbt.trees.cli import main as cli
out, first, loads = sys.argv[1], [], [0]
advance, construct = episode.MujocoEpisode.advance, classifier.ContactStateClassifier.__init__
def first_advance(self):
    if not first:
        first.append(time.time())
    advance(self)
def counted(self, *model):
    loads[0] += 1
    construct(self, *model)
episode.MujocoEpisode.advance = first_advance
classifier.ContactStateClassifier.__init__ = counted
def report():
    with open(out, "w") as f:
        json.dump({"first_tick": first[0] if first else None, "torch": "torch" in sys.modules, "loads": loads[0]}, f)
atexit.register(report)
sys.exit(cli.main(["run", sys.argv[2], "--episodes", "1"]))
"""


def startup(tree_name: str) -> dict[str, Any]:
    """`pegbt run TREE --episodes 1` in a fresh process (hooking pegbt.sim.episode and the
    classifier module imports them early, which costs only their own imports: mujoco loads
    for the cell anyway)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "startup.json"
        launched = time.time()
        subprocess.run(
            [sys.executable, "-c", STARTUP, str(out), str(SHIPPED_DIR / f"{tree_name}.yaml")],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        child = json.loads(out.read_text())
    first = child["first_tick"]
    return {
        "first_tick_s": round(first - launched, 3) if first else None,
        "imports_torch": child["torch"],
        "model_loads": child["loads"],
    }


def model_loads(tree_name: str, count: int) -> int:
    """Learnt models built over `count` episodes in this process."""
    from pegbt.skills.contact_state import classifier

    classifier.load.cache_clear()
    built = [0]
    construct = classifier.ContactStateClassifier.__init__

    def counted(self: classifier.ContactStateClassifier, *model: Any) -> None:
        built[0] += 1
        construct(self, *model)

    classifier.ContactStateClassifier.__init__ = counted  # type: ignore[method-assign, assignment]
    try:
        tree = load_tree(str(SHIPPED_DIR / f"{tree_name}.yaml"))
        cell = open_cell(tree.cell)
        for seed in range(count):
            run_episode(tree, cell, seed)
    finally:
        classifier.ContactStateClassifier.__init__ = construct  # type: ignore[method-assign]
    return built[0]


def classifier_speed(windows: int = 2000) -> dict[str, float]:
    """Microseconds per window, one at a time on one thread: the numpy forward pass the tree
    runs, and torch on the same weights (no_grad and inference_mode)."""
    import torch

    from pegbt.skills.contact_state.classifier import DEFAULT_MODEL, load, resolve
    from pegbt.skills.contact_state.networks import from_model_file

    torch.set_num_threads(1)
    classifier = load(DEFAULT_MODEL)
    net = from_model_file(resolve(DEFAULT_MODEL))
    rng = np.random.default_rng(0)
    data = (rng.standard_normal((windows, 25, 6)) * 2 * classifier.std + classifier.mean).astype(np.float32)
    normalised = torch.from_numpy((data - classifier.mean) / classifier.std)

    def per_window(step: Callable[[int], Any]) -> float:
        for i in range(50):
            step(i)
        start = time.perf_counter()
        for i in range(windows):
            step(i)
        return round((time.perf_counter() - start) / windows * 1e6, 1)

    def torch_no_grad(i: int) -> Any:
        with torch.no_grad():
            return net(normalised[i : i + 1]).argmax(1)

    def torch_inference(i: int) -> Any:
        with torch.inference_mode():
            return net(normalised[i : i + 1]).argmax(1)

    return {
        "numpy_us": per_window(lambda i: classifier.predict(data[i])),
        "torch_no_grad_us": per_window(torch_no_grad),
        "torch_inference_mode_us": per_window(torch_inference),
        "torch_threads": torch.get_num_threads(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=4, help="episodes per tree for the timing and parts passes")
    parser.add_argument("--batch", type=int, default=20, help="episodes per tree through run_batch, per worker count")
    parser.add_argument("--trees", default=",".join(shipped_trees()), help="comma-separated shipped tree names")
    parser.add_argument("--out", help="default: benchmarks/results/throughput.json")
    args = parser.parse_args()
    results: dict[str, Any] = {}
    for name in args.trees.split(","):
        row = timing(name, args.episodes)
        row["parts"] = parts(name, args.episodes, row["python_us_per_tick"])
        one, two = batch(name, args.batch, 1), batch(name, args.batch, 2)
        row["batch"] = {"episodes": args.batch, "workers_1": one, "workers_2": two}
        row["batch"]["speedup_2_workers"] = round(two["episodes_per_hour"] / one["episodes_per_hour"], 2)
        row["batch"]["steady_speedup_2_workers"] = round(
            two["steady_episodes_per_hour"] / one["steady_episodes_per_hour"], 2
        )
        row["startup"] = startup(name)
        if row["startup"]["model_loads"]:
            row["startup"]["model_loads_in_process_over_episodes"] = model_loads(name, args.episodes)
        results[name] = row
        print(name, json.dumps(row), flush=True)
    data = {
        "conditions": {
            "load_average_at_end": [round(v, 2) for v in os.getloadavg()],
            "episodes": args.episodes,
            "batch": args.batch,
            "mujoco": mujoco.__version__,
        },
        "targets": {
            "physics_share": 0.8,
            "python_us_per_tick": 250,
            "round_hole_contact_physics_rtf": 20,
            "round_hole_tree_rtf": 12,
            "speedup_2_workers": 1.8,
            "first_tick_s": 1.0,
            "classifier_us": 200,
        },
        "classifier": classifier_speed(),
        "trees": results,
    }
    print("classifier", data["classifier"])
    write_result("throughput", data, args.out)


if __name__ == "__main__":
    main()
