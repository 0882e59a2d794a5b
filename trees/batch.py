"""Run episodes for a range of seeds, serially or in worker processes, with identical results."""

from __future__ import annotations

import json
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from typing import Any

from pegbt.trees.cell import Cell
from pegbt.trees.cells import open_cell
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


_opened: dict[str, tuple[TreeSpec, Cell]] = {}


def open_request(request: RunRequest) -> tuple[TreeSpec, Cell]:
    """The validated tree and the cell of a request, loaded once per process."""
    key = request.key()
    if key not in _opened:
        tree = load_tree(request.tree_file, request.params)
        _opened[key] = (tree, open_cell(request.cell or tree.cell, request.cell_params))
    return _opened[key]


def _run_one(request: RunRequest, seed: int) -> EpisodeResult:
    tree, cell = open_request(request)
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
) -> BatchResult:
    """Episodes for `seeds`, in seed order. Ctrl-C keeps the episodes already finished."""
    _, cell = open_request(request)  # validates before any worker starts
    batch = BatchResult(tree=request.tree_file, cell=cell.name, episodes=[])
    done: dict[int, EpisodeResult] = {}

    def finished(result: EpisodeResult) -> None:
        done[result.seed] = result
        if on_result is not None:
            on_result(result)

    try:
        if workers <= 1:
            for seed in seeds:
                finished(_run_one(request, seed))
        else:
            context = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
                futures: dict[Future[EpisodeResult], int] = {pool.submit(_run_one, request, s): s for s in seeds}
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
