"""Run episodes for a range of seeds, serially or in worker processes, with identical results.

A worker process gets the request (plain data) and the skill registry, which pickles as the
names and classes it holds: classes travel by reference, so a worker imports their modules
again. Without a registry, each process builds `SkillRegistry.default()`."""

from __future__ import annotations

import json
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from typing import Any

from pegbt.skills.registry import SkillRegistry
from pegbt.trees.cell import Cell
from pegbt.trees.cells import check_cell, open_cell
from pegbt.trees.loader import load_tree
from pegbt.trees.result import BatchResult, EpisodeResult
from pegbt.trees.runner import run_episode
from pegbt.trees.spec import TreeSpec


@dataclass(frozen=True)
class RunRequest:
    """Everything a worker needs to rebuild the run; plain data, so it crosses processes."""

    tree_file: str
    params: dict[str, Any] = field(default_factory=dict)
    cell: str | None = None
    cell_params: dict[str, Any] = field(default_factory=dict)
    trace: bool = False

    def key(self) -> str:
        return json.dumps(asdict(self), sort_keys=True, default=str)


_opened: dict[tuple[str, tuple[tuple[str, str, str], ...] | None], tuple[TreeSpec, Cell]] = {}


def _registry_key(registry: SkillRegistry | None) -> tuple[tuple[str, str, str], ...] | None:
    """What a registry holds, by value: a registry that crossed into a worker is a new object."""
    if registry is None:
        return None
    return tuple((name, cls.__module__, cls.__qualname__) for name, cls in registry.items())


def open_request(request: RunRequest, registry: SkillRegistry | None = None) -> tuple[TreeSpec, Cell]:
    """The validated tree and the cell of a request, loaded once per process and registry."""
    key = (request.key(), _registry_key(registry))
    if key not in _opened:
        tree = load_tree(request.tree_file, request.params, registry=registry)
        _opened[key] = (tree, open_cell(request.cell or tree.cell, request.cell_params))
    return _opened[key]


def _run_one(request: RunRequest, seed: int, registry: SkillRegistry | None = None) -> EpisodeResult:
    tree, cell = open_request(request, registry)
    return run_episode(tree, cell, seed, trace=request.trace)


def _outcome(future: Future[EpisodeResult], seed: int) -> EpisodeResult:
    """A worker's result, or a failed episode when the worker itself broke (killed, out of memory)."""
    try:
        return future.result()
    except Exception as exc:  # noqa: BLE001 - the batch keeps every other episode
        return EpisodeResult(
            seed, "FAILURE", f"error: the worker process failed: {type(exc).__name__}: {exc}", 0.0, 0.0
        )


def run_batch(
    request: RunRequest,
    seeds: Sequence[int],
    workers: int = 1,
    on_result: Callable[[EpisodeResult], None] | None = None,
    registry: SkillRegistry | None = None,
) -> BatchResult:
    """Episodes for `seeds`, in seed order. Ctrl-C keeps the episodes already finished. The
    tree, the cell and the cell's capabilities are checked here, before any worker starts, so
    bad input is an InputError rather than a batch of failed episodes."""
    tree, cell = open_request(request, registry)
    check_cell(tree, cell)
    batch = BatchResult(tree=request.tree_file, cell=cell.name, episodes=[])
    done: dict[int, EpisodeResult] = {}

    def finished(result: EpisodeResult) -> None:
        done[result.seed] = result
        if on_result is not None:
            on_result(result)

    try:
        if workers <= 1:
            for seed in seeds:
                finished(_run_one(request, seed, registry))
        else:
            context = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
                futures: dict[Future[EpisodeResult], int] = {
                    pool.submit(_run_one, request, s, registry): s for s in seeds
                }
                try:
                    for future in as_completed(futures):
                        finished(_outcome(future, futures[future]))
                except KeyboardInterrupt:
                    pool.shutdown(wait=False, cancel_futures=True)
                    raise
    except KeyboardInterrupt:
        batch.interrupted = True
    batch.episodes = [done[s] for s in seeds if s in done]
    return batch
