"""Tick a tree against a cell on simulation time and ask the cell's task what came of it
(docs/design.md, "The loop" and "The task and judge"). What happened along the way is recorded
by observers (`pegbt.trees.observers`): the runner's own give the stages, fallbacks, peak force
and trace of the EpisodeResult, and callers may attach more."""

from __future__ import annotations

import logging
import time
import traceback
from collections.abc import Mapping, Sequence
from typing import Any

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.skills.base import Context
from pegbt.trees.build import Substitutions, build
from pegbt.trees.cell import Cell
from pegbt.trees.cells import check_cell
from pegbt.trees.composites import skipped
from pegbt.trees.observers import Observer, PeakForce, Run, StageRecorder, TickWatcher, TraceRecorder, hooks
from pegbt.trees.result import EpisodeResult
from pegbt.trees.spec import NodeSpec, TreeSpec

__all__ = ["check_cell", "run_episode"]

_DONE = (Status.SUCCESS, Status.FAILURE)
_INVALID = Status.INVALID
logger = logging.getLogger("pegbt")


def run_episode(
    tree: TreeSpec,
    cell: Cell,
    seed: int,
    substitutions: Substitutions = (),
    trace: bool = False,
    blackboard: Mapping[str, Any] | None = None,
    observers: Sequence[Observer] = (),
    models: Mapping[str, Any] | None = None,
) -> EpisodeResult:
    """One episode: tick once per control period until the root finishes, the task ends the
    episode, the time limit passes or Ctrl-C; then stop the root so every running leaf
    terminates, and let the task judge. `observers` see every tick besides the runner's own;
    `models` go to the leaves as `Context.models` (role -> model, in place of the ones they
    would load). Raises InputError, before anything ticks, when the cell lacks a capability a
    leaf needs."""
    check_cell(tree, cell, substitutions)
    wall_start = time.perf_counter()
    try:
        episode = cell.episode(seed)
    except Exception as exc:  # noqa: BLE001 - a cell that cannot start this seed fails this episode only
        logger.warning("episode %d could not start\n%s", seed, traceback.format_exc())
        return EpisodeResult(seed, "FAILURE", f"error: the episode did not start: {exc}", 0.0, 0.0)
    clock, task = episode.clock, episode.task
    ctx = Context(
        clock, episode.capabilities, {**tree.blackboard, **(blackboard or {})}, seed, models=dict(models or {})
    )
    root = build(tree.root, ctx, substitutions)
    run = Run(tree, cell, seed, episode, ctx, root)
    stages, peak = StageRecorder(), PeakForce()
    recorder = TraceRecorder() if trace else None
    everyone: list[Observer] = [stages, peak, *([recorder] if recorder else []), *observers]
    watcher = TickWatcher(ctx, everyone)
    advanced, stoppers = hooks(everyone, "advanced"), hooks(everyone, "should_stop")
    stop_reason = error = ""
    try:
        for observer in everyone:
            observer.episode_started(run)
        while True:
            now = clock.time
            for node in root.tick():
                path = node.pegbt_path  # type: ignore[attr-defined]
                if path is not None and node.status is not _INVALID:  # a skipped node did not start
                    watcher.visit(node, path, now)
            watcher.end_tick(now)
            if root.status in _DONE or skipped(root):
                break
            episode.advance()
            for hook in advanced:
                hook(run)
            stop_reason = task.should_terminate_episode() or next(
                (reason for reason in (stop(run) for stop in stoppers) if reason), ""
            )
            if stop_reason:
                break
            if clock.time >= episode.time_limit - 1e-9:
                stop_reason = f"time limit {episode.time_limit:g} s reached"
                break
    except Exception as exc:  # noqa: BLE001 - a broken episode must not end the batch
        error = _error_reason(exc, "error")
        logger.warning("episode %d ended by an exception\n%s", seed, traceback.format_exc())
    finally:  # also on Ctrl-C, which propagates once every running leaf has terminated
        end_time = clock.time
        tree_status = root.status.name if root.status in _DONE else "SKIPPED" if skipped(root) else "RUNNING"
        if tree_status == "RUNNING":  # RUNNING, or INVALID when a tick broke off half-way
            try:
                root.stop(Status.INVALID)
            except Exception as exc:  # noqa: BLE001 - a leaf's terminate() must not end the batch
                error = error or _error_reason(exc, "error while stopping")
                logger.warning("episode %d: stopping raised\n%s", seed, traceback.format_exc())
            watcher.end_tick(end_time)
        episode.close()
    # the first thing that ended the episode is its reason: a terminate() that raises while the
    # time limit stops the tree still fails the episode, as the time limit
    status, reason = "FAILURE", stop_reason or error
    if tree_status == "SKIPPED" and not error:  # BT.CPP: a tree whose root was skipped did nothing
        status, reason = "SKIPPED", "the root was skipped"
    elif not error:
        try:
            verdict = task.judge(tree_status)
        except Exception as exc:  # noqa: BLE001 - as any other error of the episode
            verdict, reason = None, _error_reason(exc, "error in the task's judge")
            logger.warning("episode %d: the judge raised\n%s", seed, traceback.format_exc())
        if verdict is not None and verdict.success:
            status = "SUCCESS"
        elif verdict is not None:
            reason = stop_reason or _failure_reason(ctx, tree_status, verdict.reason)
    result = EpisodeResult(
        seed=seed,
        status=status,
        reason=reason,
        sim_time_s=end_time,
        wall_time_s=time.perf_counter() - wall_start,
        tree_status=tree_status,
        stages=stages.stages,
        fallbacks_entered=stages.fallbacks,
        peak_force_n=peak.peak,
        trace=recorder.records if recorder is not None else [],
    )
    try:
        for observer in everyone:
            observer.episode_ended(run, result)
    except Exception as exc:  # noqa: BLE001 - an observer's bug fails this episode, not the batch
        result.status, result.reason = "FAILURE", _error_reason(exc, "error")
        logger.warning("episode %d: an observer raised\n%s", seed, traceback.format_exc())
    return result


def _failure_reason(ctx: Context, tree_status: str, verdict_reason: str) -> str:
    """Why a finished episode failed: the judge's word when the tree itself succeeded, else the
    last failure a node reported."""
    if tree_status == "SUCCESS":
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
