"""Tick a tree against a cell on simulation time (DESIGN section 2) and record what happened."""

from __future__ import annotations

import fnmatch
import logging
import time
import traceback
from collections.abc import Mapping
from typing import Any

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.skills.base import Context
from pegbt.trees.build import Substitutions, build
from pegbt.trees.cell import Cell
from pegbt.trees.result import EpisodeResult, Stage
from pegbt.trees.spec import TreeSpec

_DONE = (Status.SUCCESS, Status.FAILURE)
logger = logging.getLogger("pegbt")


class Recorder:
    """Turns the nodes each tick visits into stages, status-change events and fallback entries.

    Work per tick is proportional to the nodes ticked plus the nodes running, never the tree."""

    def __init__(self, ctx: Context, trace: bool) -> None:
        self.ctx = ctx
        self.trace = trace
        self.stages: list[Stage] = []
        self.events: list[dict[str, Any]] = []
        self.fallbacks: list[str] = []
        self._running: dict[str, tuple[Behaviour, Stage]] = {}
        self._last: dict[str, Stage] = {}
        self._status: dict[str, Status] = {}
        self._previous_tick = -1.0
        self._tick_start = 0  # index of the first stage opened this tick

    def _reason(self, path: str, now: float) -> str:
        for when, where, reason in reversed(self.ctx.failures):
            if when < now - 1e-12:
                break
            if where == path or where.startswith((path + "/", path + "@")):
                return reason if where == path else f"{where}: {reason}"
        return ""

    def _changed(self, path: str, new: Status, now: float, reason: str) -> None:
        old = self._status.get(path, Status.INVALID)
        if new == old:
            return
        self._status[path] = new
        if self.trace:
            self.events.append(
                {"type": "status", "t": now, "path": path, "old": old.name, "new": new.name, "reason": reason}
            )

    def seen(self, node: Behaviour, path: str, now: float) -> None:
        new = node.status
        reason = self._reason(path, now) if new == Status.FAILURE else ""
        running = self._running.get(path)
        if running is not None:
            if new != Status.RUNNING:
                running[1].status, running[1].end_s, running[1].reason = new.name, now, reason
                del self._running[path]
        else:
            if node.pegbt_branch and path not in self.fallbacks:  # type: ignore[attr-defined]
                self.fallbacks.append(path)
            last = self._last.get(path)
            if (
                new != Status.RUNNING
                and last is not None
                and last.status == new.name
                and last.end_s is not None
                and last.end_s >= self._previous_tick - 1e-12
            ):
                last.end_s = now  # a check repeated every tick with the same outcome is one stage
            else:
                stage = Stage(path, new.name, now, None if new == Status.RUNNING else now, reason)
                self._insert(stage)
                self._last[path] = stage
                if new == Status.RUNNING:
                    self._running[path] = (node, stage)
        self._changed(path, new, now, reason)

    def _insert(self, stage: Stage) -> None:
        # ticks yield children before their parent: list a parent before its children of this tick
        inner = (stage.path + "/", stage.path + "@")
        for index in range(self._tick_start, len(self.stages)):
            if self.stages[index].path.startswith(inner):
                self.stages.insert(index, stage)
                return
        self.stages.append(stage)

    def end_tick(self, now: float) -> None:
        """Close the stages of nodes that a parent stopped without ticking them."""
        for path, (node, stage) in list(self._running.items()):
            if node.status != Status.RUNNING:
                stage.status, stage.end_s = node.status.name, now
                del self._running[path]
                self._changed(path, node.status, now, "")
        self._previous_tick = now
        self._tick_start = len(self.stages)


def _substituted(path: str, substitutions: Substitutions) -> bool:
    """The node at `path` is replaced by a stand-in, itself or with an ancestor."""
    ancestors = [path[:i] for i, char in enumerate(path) if char == "/" and i > 0] + [path]
    return any(fnmatch.fnmatchcase(p, pattern) for p in ancestors for pattern, _ in substitutions)


def check_cell(tree: TreeSpec, cell: Cell, substitutions: Substitutions = ()) -> None:
    """Refuse, before anything ticks, a tree whose skills need a robot the cell lacks (leaves
    replaced by stand-ins need nothing: logic tests run robot trees on the clock cell)."""
    if cell.has_robot:
        return
    needing = [n for n in tree.leaves_needing_robot() if not _substituted(n.path, substitutions)]
    if needing:
        raise InputError(
            Diagnostic(n.file, n.line, n.col, f"{n.leaf.__name__} needs a robot, but cell '{cell.name}' has none")
            for n in needing
            if n.leaf is not None
        )


def run_episode(
    tree: TreeSpec,
    cell: Cell,
    seed: int,
    substitutions: Substitutions = (),
    trace: bool = False,
    blackboard: Mapping[str, Any] | None = None,
) -> EpisodeResult:
    """One episode: tick once per control period until the root finishes, the cell aborts,
    the time limit passes or Ctrl-C; then stop the root so every running leaf terminates."""
    check_cell(tree, cell, substitutions)
    wall_start = time.perf_counter()
    try:
        episode = cell.episode(seed)
    except Exception as exc:  # noqa: BLE001 - a cell that cannot start this seed fails this episode only
        logger.warning("episode %d could not start\n%s", seed, traceback.format_exc())
        return EpisodeResult(seed, "FAILURE", f"error: the episode did not start: {exc}", 0.0, 0.0)
    clock = episode.clock
    ctx = Context(clock, episode.robot, {**tree.blackboard, **(blackboard or {})}, seed)
    root = build(tree.root, ctx, substitutions)
    recorder = Recorder(ctx, trace)
    peak: float | None = None
    reason = ""
    try:
        while True:
            now = clock.time
            if trace:
                sample = episode.sample()
                if sample is not None:
                    recorder.events.append({"type": "sample", "t": now, **sample})
            for node in root.tick():
                path = node.pegbt_path  # type: ignore[attr-defined]
                if path is not None:
                    recorder.seen(node, path, now)
            recorder.end_tick(now)
            if root.status in _DONE:
                break
            episode.advance()
            force = episode.wrist_force()
            if force is not None:
                peak = force if peak is None else max(peak, force)
            abort = episode.abort_reason()
            if abort:
                reason = abort
                break
            if clock.time >= episode.time_limit - 1e-9:
                reason = f"time limit {episode.time_limit:g} s reached"
                break
    except Exception as exc:  # noqa: BLE001 - a broken episode must not end the batch
        reason = f"error: {type(exc).__name__}: {exc}"
        logger.warning("episode %d ended by an exception\n%s", seed, traceback.format_exc())
    finally:  # also on Ctrl-C, which propagates once every running leaf has terminated
        end_time = clock.time
        if root.status not in _DONE:  # RUNNING, or INVALID when a tick broke off half-way
            try:
                root.stop(Status.INVALID)
            except Exception as exc:  # noqa: BLE001 - a leaf's terminate() must not end the batch
                reason = reason or f"error while stopping: {type(exc).__name__}: {exc}"
                logger.warning("episode %d: stopping raised\n%s", seed, traceback.format_exc())
            recorder.end_tick(end_time)
        episode.close()
    status = root.status
    if status == Status.SUCCESS and not reason:
        outcome = "SUCCESS"
    else:
        outcome = "FAILURE"
        if not reason:
            reason = _failure_reason(ctx)
    return EpisodeResult(
        seed=seed,
        status=outcome,
        reason=reason,
        sim_time_s=end_time,
        wall_time_s=time.perf_counter() - wall_start,
        stages=recorder.stages,
        fallbacks_entered=recorder.fallbacks,
        peak_force_n=peak,
        trace=[{"seed": seed, **event} for event in recorder.events],
    )


def _failure_reason(ctx: Context) -> str:
    if not ctx.failures:
        return "the root failed"
    _, path, reason = ctx.failures[-1]
    return f"{path}: {reason}"
