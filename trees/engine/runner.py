"""Tick a tree against a cell on simulation time and ask the cell's task what came of it
(docs/design.md, "The loop" and "The task and judge"). What happened along the way is recorded
by observers (`pegbt.trees.engine.observers`): the runner's own give the stages, fallbacks, peak force
and trace of the EpisodeResult, and callers may attach more."""

from __future__ import annotations

import logging
import time
import traceback
from collections.abc import Mapping, Sequence
from typing import Any, Generic, TypeVar

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.core.verdict import Outcome
from pegbt.skills.base import Context
from pegbt.skills.filters import FilteredWrist
from pegbt.trees.engine.build import Substitutions, build
from pegbt.trees.engine.cell_contract import Cell, Episode
from pegbt.trees.engine.composites import outcome, skipped
from pegbt.trees.engine.observers import Observer, PeakForce, Run, StageRecorder, TickWatcher, TraceRecorder, hooks
from pegbt.trees.engine.spec import NodeSpec, TreeSpec
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.runs.cell_choice import check_cell
from pegbt.trees.watching.scene_trace import SceneRecorder

__all__ = ["EpisodeLoop", "check_cell", "run_episode"]

_DONE = (Status.SUCCESS, Status.FAILURE)
_INVALID = Status.INVALID
logger = logging.getLogger("pegbt")

EpisodeT = TypeVar("EpisodeT", bound=Episode)  # what the cell opens, and what its observers may watch


def run_episode(
    tree: TreeSpec,
    cell: Cell[EpisodeT],
    seed: int,
    substitutions: Substitutions = (),
    trace: bool = False,
    blackboard: Mapping[str, Any] | None = None,
    observers: Sequence[Observer[EpisodeT]] = (),
    models: Mapping[str, Any] | None = None,
    scene: bool = False,
) -> EpisodeResult:
    """One episode: tick once per control period until the root finishes, the task ends the
    episode, the time limit passes or Ctrl-C; then stop the root so every running leaf
    terminates, and let the task judge. `observers` see every tick besides the runner's own;
    `models` go to the leaves as `Context.models` (role -> model, in place of the ones they
    would load); `scene` adds to the trace what a recording of the episode needs (the parts'
    poses, the tree's graph, the blackboard, camera frames: pegbt.trees.watching.scene_trace). Raises
    InputError, before anything ticks, when the cell lacks a capability a leaf needs."""
    loop = EpisodeLoop(tree, cell, seed, substitutions, trace, blackboard, observers, models, scene)
    try:
        while loop.tick() and loop.advance():
            pass
    finally:  # also on Ctrl-C, which propagates once every running leaf has terminated
        loop.stop()
    return loop.result()


class EpisodeLoop(Generic[EpisodeT]):
    """One episode as steps, for a caller that acts between them (`run_episode` drives it to
    the end; an environment steps it once per control period): `tick()` ticks the tree,
    `advance()` moves the world one control period; each returns False once the episode is
    over. `stop()` then stops the root and closes the episode, and `result()` asks the task.
    An exception inside a step ends the episode with its reason, as in `run_episode`."""

    def __init__(
        self,
        tree: TreeSpec,
        cell: Cell[EpisodeT],
        seed: int,
        substitutions: Substitutions = (),
        trace: bool = False,
        blackboard: Mapping[str, Any] | None = None,
        observers: Sequence[Observer[EpisodeT]] = (),
        models: Mapping[str, Any] | None = None,
        scene: bool = False,
    ) -> None:
        check_cell(tree, cell, substitutions)
        self.seed = seed
        self.wall_start = time.perf_counter()
        self.stop_reason = self.error = ""
        self.over = False
        self.stopped = False
        self.early: EpisodeResult | None = None  # an episode that never started
        try:
            self.episode = cell.episode(seed)
        except Exception as exc:  # noqa: BLE001 - a cell that cannot start this seed fails this episode only
            logger.warning("episode %d could not start\n%s", seed, traceback.format_exc())
            self.early = EpisodeResult(seed, Outcome.FAILURE, f"error: the episode did not start: {exc}", 0.0, 0.0)
            self.over = self.stopped = True
            return
        self.clock, self.task = self.episode.clock, self.episode.task
        capabilities = dict(self.episode.capabilities)  # leaves that provide one add to this, not to the episode's
        wrist = capabilities.get("wrist")
        # the cell's declared filter, on the skills side: stepped once a period, as samples come
        self.filtered = FilteredWrist(wrist, wrist.filtering) if wrist is not None and wrist.filtering else None
        if self.filtered is not None:
            capabilities["wrist"] = self.filtered
        self.ctx = Context(
            self.clock,
            capabilities,
            {**tree.blackboard, **(blackboard or {})},
            seed,
            models=dict(models or {}),
        )
        self.root = build(tree.root, self.ctx, substitutions)
        self.run = Run(tree, cell, seed, self.episode, self.ctx, self.root)
        self.stages, self.peak = StageRecorder(), PeakForce()
        self.recorder = TraceRecorder() if trace or scene else None
        self.observers: list[Observer[EpisodeT]] = [
            self.stages,
            self.peak,
            *([self.recorder] if self.recorder else []),
            *([SceneRecorder(self.recorder.records)] if scene and self.recorder else []),
            *observers,
        ]
        self.watcher = TickWatcher(self.ctx, self.observers)
        self.advanced, self.stoppers = hooks(self.observers, "advanced"), hooks(self.observers, "should_stop")
        self.end_time = 0.0
        self.tree_status = Outcome.RUNNING
        try:
            for observer in self.observers:
                observer.episode_started(self.run)
        except Exception as exc:  # noqa: BLE001 - as any other error of the episode
            self._broke(exc)

    def _broke(self, exc: Exception) -> None:
        self.error = _error_reason(exc, "error")
        logger.warning("episode %d ended by an exception\n%s", self.seed, traceback.format_exc())
        self.over = True

    def tick(self) -> bool:
        """Tick the tree once, at the current time. False when the episode is over (the root
        finished or was skipped, or something raised)."""
        if self.over:
            return False
        root, watcher = self.root, self.watcher
        try:
            now = self.clock.time
            for node in root.tick():
                path = node.pegbt_path  # type: ignore[attr-defined]
                if path is not None and node.status is not _INVALID:  # a skipped node did not start
                    watcher.visit(node, path, now)
            watcher.end_tick(now)
            if root.status in _DONE or skipped(root):
                self.over = True
        except Exception as exc:  # noqa: BLE001 - a broken episode must not end the batch
            self._broke(exc)
        return not self.over

    def advance(self) -> bool:
        """Move the world one control period and ask whether the episode ends: the task, the
        observers (truncation from outside the tree), the time limit. False when it is over."""
        if self.over:
            return False
        try:
            self.episode.advance()
            if self.filtered is not None:
                self.filtered.step()
            for hook in self.advanced:
                hook(self.run)
            self.stop_reason = self.task.should_terminate_episode() or next(
                (reason for reason in (stop(self.run) for stop in self.stoppers) if reason), ""
            )
            if not self.stop_reason and self.clock.time >= self.episode.time_limit - 1e-9:
                self.stop_reason = f"time limit {self.episode.time_limit:g} s reached"
            self.over = bool(self.stop_reason)
        except Exception as exc:  # noqa: BLE001 - a broken episode must not end the batch
            self._broke(exc)
        return not self.over

    def stop(self) -> None:
        """End the episode: stop a root still running so every running leaf terminates, and
        close the episode. Safe to call more than once."""
        if self.stopped:
            return
        self.stopped = self.over = True
        root = self.root
        try:
            self.end_time = self.clock.time
            done = root.status in _DONE
            self.tree_status = outcome(root) if done or skipped(root) else Outcome.RUNNING
            if self.tree_status is Outcome.RUNNING:  # RUNNING, or INVALID when a tick broke off half-way
                try:
                    root.stop(Status.INVALID)
                except Exception as exc:  # noqa: BLE001 - a leaf's terminate() must not end the batch
                    self.error = self.error or _error_reason(exc, "error while stopping")
                    logger.warning("episode %d: stopping raised\n%s", self.seed, traceback.format_exc())
                self.watcher.end_tick(self.end_time)
        finally:
            self.episode.close()

    def result(self) -> EpisodeResult:
        """What came of the stopped episode: the task's verdict, the stages, the peak force and
        the trace. The first thing that ended the episode is its reason: a terminate() that
        raises while the time limit stops the tree still fails the episode, as the time limit."""
        if self.early is not None:
            return self.early
        self.stop()
        status, reason = Outcome.FAILURE, self.stop_reason or self.error
        if self.tree_status is Outcome.SKIPPED and not self.error:  # BT.CPP: a tree whose root was skipped did nothing
            status, reason = Outcome.SKIPPED, "the root was skipped"
        elif not self.error:
            try:
                verdict = self.task.judge(self.tree_status)
            except Exception as exc:  # noqa: BLE001 - as any other error of the episode
                verdict, reason = None, _error_reason(exc, "error in the task's judge")
                logger.warning("episode %d: the judge raised\n%s", self.seed, traceback.format_exc())
            if verdict is not None and verdict.success:
                status = Outcome.SUCCESS
            elif verdict is not None:
                reason = self.stop_reason or _failure_reason(self.ctx, self.tree_status, verdict.reason)
        result = EpisodeResult(
            seed=self.seed,
            status=status,
            reason=reason,
            sim_time_s=self.end_time,
            wall_time_s=time.perf_counter() - self.wall_start,
            tree_status=self.tree_status,
            stages=self.stages.stages,
            fallbacks_entered=self.stages.fallbacks,
            peak_force_n=self.peak.peak,
            trace=self.recorder.records if self.recorder is not None else [],
        )
        try:
            for observer in self.observers:
                observer.episode_ended(self.run, result)
        except Exception as exc:  # noqa: BLE001 - an observer's bug fails this episode, not the batch
            result.status, result.reason = Outcome.FAILURE, _error_reason(exc, "error")
            logger.warning("episode %d: an observer raised\n%s", self.seed, traceback.format_exc())
        return result


def _failure_reason(ctx: Context, tree_status: Outcome, verdict_reason: str) -> str:
    """Why a finished episode failed: the judge's word when the tree itself succeeded, else the
    last failure a node reported."""
    if tree_status is Outcome.SUCCESS:
        return verdict_reason or "the task judged the episode a failure"
    if not ctx.failures:
        return "the root failed"
    _, path, reason = ctx.failures[-1]
    return f"{path}: {reason}"


def _error_reason(exc: BaseException, what: str) -> str:
    """`error in /tree/node (file:line:col): KeyError: 'x'`, naming the innermost node whose
    code was running when `exc` was raised (found from the traceback, so the happy path pays
    nothing), or `error: KeyError: 'x'` when no node's code was (the cell, an observer)."""
    node = _raising_node(exc)
    where = f" in {node.path} ({node.file}:{node.line}:{node.col})" if node is not None else ""
    return f"{what}{where}: {type(exc).__name__}: {exc}"


def _raising_node(exc: BaseException) -> NodeSpec | None:
    """The NodeSpec of the innermost behaviour whose method is on `exc`'s traceback: the leaf
    whose initialise/update/terminate raised, or the decorator or composite if none did."""
    for frame, _ in reversed(list(traceback.walk_tb(exc.__traceback__))):
        owner = frame.f_locals.get("self")
        if isinstance(owner, Behaviour):
            spec = getattr(owner, "pegbt_node", None)
            if spec is not None:
                return spec
    return None
