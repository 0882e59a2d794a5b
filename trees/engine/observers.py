"""What the runner records, as observers anyone can attach to an episode (docs/design.md,
"Observers"; the models are BehaviorTree.CPP's StatusChangeLogger / TreeObserver and py_trees'
visitors): stages and fallbacks for the results, the peak wrist force, the trace; a benchmark or
a test adds its own without touching the runner.

    class CountAligns(Observer):
        def __init__(self) -> None:
            self.count = 0

        def status_changed(self, now, path, old, new, reason) -> None:
            if path.endswith("/S3_Align") and new == Status.RUNNING:
                self.count += 1

    run_episode(tree, cell, seed, observers=[CountAligns()])

Hooks, in the order the runner calls them (every one a no-op here; override those you need):

- `episode_started(run)`: once, after the tree is built, before the first tick.
- `node_ticked(node, path, status, now, reason)`: each node with a path that a tick visited,
  children before their parent, with its status after the tick (py_trees `Status`) and, for a
  FAILURE, the reason the node or a node below it reported.
- `status_changed(now, path, old, new, reason)`: a node's status differs from the one it had
  last; also for a RUNNING node its parent stopped without ticking it (then `reason` is "").
- `tick_ended(now)`: once per tick, after every `node_ticked` and `status_changed` of it.
- `advanced(run)`: after each control period of the world (`episode.advance()`).
- `should_stop(run)`: right after `advanced`: a reason to end the episode now, or None. This is
  truncation from outside the tree (Gymnasium's `truncated`): a data generator that has the
  windows it came for, a benchmark's own bound. The tree is stopped as at the time limit.
- `episode_ended(run, result)`: once, with the EpisodeResult the runner built.

`run` is the Run: the episode (its capabilities and its task: observers may read ground truth,
which skills never may), the Context and the root behaviour. Status-change detection happens in
one place, the TickWatcher, which feeds every observer; a hook an observer does not override is
never called, so attaching observers costs a call per node ticked for those that need one.

An observer is typed by the episodes it can watch: `Observer[Episode]` any (the runner's own),
`Observer[MujocoEpisode]` a MuJoCo cell's (a teacher reading the true part pose); `run_episode`
takes it only with a cell that opens such episodes (`Cell[MujocoEpisode]`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from contextlib import suppress
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Generic, TypeVar

import numpy as np
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.core.capability_names import Capability
from pegbt.core.pose import Pose
from pegbt.core.vectors import norm
from pegbt.skills.base import Context
from pegbt.trees.engine.cell_contract import Cell, Episode, EpisodeT_co, HoleTask
from pegbt.trees.results.result import EpisodeResult, Stage

if TYPE_CHECKING:
    from pegbt.trees.engine.spec import TreeSpec

__all__ = ["Observer", "PeakForce", "Run", "StageRecorder", "TickWatcher", "TraceRecorder", "perceived_hole"]

# module constants: the per-node path of every tick compares against them
_RUNNING, _FAILURE, _INVALID = Status.RUNNING, Status.FAILURE, Status.INVALID


EpisodeT_contra = TypeVar("EpisodeT_contra", bound=Episode, contravariant=True)


@dataclass(frozen=True)
class Run(Generic[EpisodeT_co]):
    """One episode as observers see it: the tree, the cell and its episode (capabilities and
    task), the seed, the Context every node shares and the root behaviour."""

    tree: TreeSpec
    cell: Cell[EpisodeT_co]
    seed: int
    episode: EpisodeT_co
    ctx: Context
    root: Behaviour


class Observer(Generic[EpisodeT_contra]):
    """Base of every observer: no-op hooks (see the module docstring for when each is called)."""

    def episode_started(self, run: Run[EpisodeT_contra]) -> None:
        pass

    def node_ticked(self, node: Behaviour, path: str, status: Status, now: float, reason: str) -> None:
        pass

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        pass

    def tick_ended(self, now: float) -> None:
        pass

    def advanced(self, run: Run[EpisodeT_contra]) -> None:
        pass

    def should_stop(self, run: Run[EpisodeT_contra]) -> str | None:
        return None

    def episode_ended(self, run: Run[EpisodeT_contra], result: EpisodeResult) -> None:
        pass


def hooks(observers: Iterable[Observer[Any]], name: str) -> list[Callable[..., Any]]:
    """The bound `name` hooks of the observers that override it: the no-ops are left out, so
    an observer costs nothing on the hooks it does not use."""
    default = getattr(Observer, name)
    return [getattr(o, name) for o in observers if getattr(type(o), name, default) is not default]


class TickWatcher:
    """Feeds the observers what each tick did: every visited node, and every status change,
    detected here once for all of them. Work per tick is proportional to the nodes ticked plus
    the nodes running, never the size of the tree."""

    def __init__(self, ctx: Context, observers: Iterable[Observer[Any]]) -> None:
        observers = list(observers)
        self.ctx = ctx
        self._ticked = hooks(observers, "node_ticked")
        self._changed = hooks(observers, "status_changed")
        self._ended = hooks(observers, "tick_ended")
        self._status: dict[str, Status] = {}  # the last status each path was seen with
        self._running: dict[str, Behaviour] = {}  # paths last seen RUNNING

    def _reason(self, path: str, now: float) -> str:
        """What the node at `path`, or a node below it, reported failing this tick."""
        for when, where, reason in reversed(self.ctx.failures):
            if when < now - 1e-12:
                break
            if where == path or where.startswith((path + "/", path + "@")):
                return reason if where == path else f"{where}: {reason}"
        return ""

    def visit(self, node: Behaviour, path: str, now: float) -> None:
        """A node the tick yielded (the runner calls this for those with a path)."""
        status = node.status
        reason = self._reason(path, now) if status is _FAILURE else ""
        for hook in self._ticked:
            hook(node, path, status, now, reason)
        old = self._status.get(path, _INVALID)
        if status is not old:
            self._status[path] = status
            for hook in self._changed:
                hook(now, path, old, status, reason)
        if status is _RUNNING:
            self._running[path] = node
        elif path in self._running:
            del self._running[path]

    def end_tick(self, now: float) -> None:
        """Report the nodes a parent stopped without ticking them, then end the tick."""
        if self._running:
            stopped = [(path, node) for path, node in self._running.items() if node.status is not _RUNNING]
            for path, node in stopped:
                del self._running[path]
                self._status[path] = node.status
                for hook in self._changed:
                    hook(now, path, _RUNNING, node.status, "")
        for hook in self._ended:
            hook(now)


class StageRecorder(Observer[Episode]):
    """Stages (one activation of a node, from the tick it started to the tick it stopped) and
    the fallback branches entered, for EpisodeResult. A condition that gives the same answer on
    consecutive ticks is one stage; within a tick a parent is listed before its children."""

    def __init__(self) -> None:
        self.stages: list[Stage] = []
        self.fallbacks: list[str] = []
        self._open: dict[str, Stage] = {}  # the stages of running nodes
        self._last: dict[str, Stage] = {}
        self._previous_tick = -1.0
        self._tick_start = 0  # index of the first stage opened this tick

    def node_ticked(self, node: Behaviour, path: str, status: Status, now: float, reason: str) -> None:
        running = self._open.get(path)
        if running is not None:
            if status is not _RUNNING:
                running.status, running.end_s, running.reason = status.name, now, reason
                del self._open[path]
            return
        if node.pegbt_branch and path not in self.fallbacks:  # type: ignore[attr-defined]
            self.fallbacks.append(path)
        last = self._last.get(path)
        if (
            status is not _RUNNING
            and last is not None
            and last.status == status.name
            and last.end_s is not None
            and last.end_s >= self._previous_tick - 1e-12
        ):
            last.end_s = now  # a check repeated every tick with the same outcome is one stage
            return
        stage = Stage(path, status.name, now, None if status is _RUNNING else now, reason)
        self._insert(stage)
        self._last[path] = stage
        if status is _RUNNING:
            self._open[path] = stage

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        if new is not _RUNNING and self._open:  # a running node its parent stopped: node_ticked did not see it
            stage = self._open.pop(path, None)
            if stage is not None:
                stage.status, stage.end_s = new.name, now

    def tick_ended(self, now: float) -> None:
        self._previous_tick = now
        self._tick_start = len(self.stages)

    def _insert(self, stage: Stage) -> None:
        # ticks yield children before their parent: list a parent before its children of this tick
        inner = (stage.path + "/", stage.path + "@")
        for index in range(self._tick_start, len(self.stages)):
            if self.stages[index].path.startswith(inner):
                self.stages.insert(index, stage)
                return
        self.stages.append(stage)


class PeakForce(Observer[Episode]):
    """The largest norm of the wrist sensor's force over the episode, read after each control
    period; None for an episode without a "wrist" capability."""

    def __init__(self) -> None:
        self.peak: float | None = None
        self._wrist: Any = None

    def episode_started(self, run: Run[Episode]) -> None:
        self._wrist = run.episode.capabilities.get("wrist")

    def advanced(self, run: Run[Episode]) -> None:
        if self._wrist is not None:
            force = norm(np.asarray(self._wrist.wrench())[:3])
            self.peak = force if self.peak is None else max(self.peak, force)


HOLE_MOVED = 1e-5  # m: a hole that moved less is not recorded again (a compliant plate creeps)


def _moved(holes: dict[str, list[float]], last: dict[str, list[float]]) -> bool:
    if holes.keys() != last.keys():
        return True
    return any(float(np.max(np.abs(np.subtract(holes[k], last[k])))) > HOLE_MOVED for k in holes)


class TraceRecorder(Observer[Episode]):
    """The `--trace` records of one episode, as JSON Lines objects: `{"type": "status", "seed",
    "t", "path", "old", "new", "reason"}` per status change, and `{"type": "sample", "seed", "t",
    "wrench", "tcp", ...}` whenever the world has moved (at the start and after each control
    period): the measured wrench and the tcp position from the capabilities the episode has,
    plus the task's ground truth (`task.metrics()`, e.g. `depth`); and `{"type": "hole", "seed",
    "t", "true", "perceived"}` (positions, world, m) at the start and whenever either moved by
    more than HOLE_MOVED. An
    episode with nothing to sample (the clock cell) has status records only."""

    def __init__(self) -> None:
        self.records: list[dict[str, Any]] = []
        self.seed: int | None = None
        self._holes: dict[str, list[float]] = {}
        self._hole_task: HoleTask | None = None

    def episode_started(self, run: Run[Episode]) -> None:
        self.seed = run.seed
        task = run.episode.task
        self._hole_task = task if isinstance(task, HoleTask) else None
        self.advanced(run)

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        self.records.append(
            {
                "seed": self.seed,
                "type": "status",
                "t": now,
                "path": path,
                "old": old.name,
                "new": new.name,
                "reason": reason,
            }
        )

    def advanced(self, run: Run[Episode]) -> None:
        capabilities = run.episode.capabilities
        sample: dict[str, Any] = {"seed": self.seed, "type": "sample", "t": run.ctx.clock.time}
        wrist, arm = capabilities.get("wrist"), capabilities.get("arm")
        if wrist is not None:
            sample["wrench"] = np.asarray(wrist.wrench()).tolist()
        if arm is not None:
            sample["tcp"] = np.asarray(arm.tcp_pose().position).tolist()
        sample.update(run.episode.task.metrics())
        if len(sample) > 3:
            self.records.append(sample)
        self._record_holes(run)

    def _record_holes(self, run: Run[Episode]) -> None:
        """A `hole` record whenever the true hole or the perceived one has moved (a held or
        perturbed fixture moves each period, a perceived hole only when perception reports):
        the task's ground truth beside what the skills are told, for the tip-path plot."""
        holes: dict[str, list[float]] = {}
        if self._hole_task is not None:
            holes["true"] = np.asarray(self._hole_task.true_hole_pose().position).tolist()
        perceived = perceived_hole(run)
        if perceived is not None:
            holes["perceived"] = np.asarray(perceived.position).tolist()
        if holes and _moved(holes, self._holes):
            self._holes = holes
            self.records.append({"seed": self.seed, "type": "hole", "t": run.ctx.clock.time, **holes})


def perceived_hole(run: Run[Any]) -> Pose | None:
    """The hole pose the skills are told now: the tree's perception (the cell's, or the one a leaf
    provided, as `LocateHole` does on a camera cell), or None without one or before it has one."""
    perception = run.ctx.capabilities.get(Capability.PERCEPTION)
    if perception is None:
        return None
    with suppress(RuntimeError):  # a camera's perception before anything located the hole
        return perception.perceived_hole_pose()
    return None
