"""Run episodes for a range of seeds, serially or in worker processes, with identical results.

A worker process gets the request (plain data) and the skill registry, which pickles as the
names and classes it holds: classes travel by reference, so a worker imports their modules
again. Without a registry, each process builds `SkillRegistry.default()`."""

from __future__ import annotations

import contextlib
import itertools
import json
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass, field
from typing import Any

from pegbt.skills.registry import SkillRegistry
from pegbt.trees.cell import Cell
from pegbt.trees.cells import check_cell, open_cell
from pegbt.trees.loader import load_tree
from pegbt.trees.result import BatchResult, EpisodeResult
from pegbt.trees.runner import run_episode
from pegbt.trees.spec import TreeSpec

STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


@dataclass(frozen=True)
class RunRequest:
    """Everything a worker needs to rebuild the run; plain data, so it crosses processes."""

    tree_file: str
    params: dict[str, Any] = field(default_factory=dict)
    cell: str | None = None
    cell_params: dict[str, Any] = field(default_factory=dict)
    trace: bool = False
    include_path: tuple[str, ...] = ()  # --include-path folders a tree may include from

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
        tree = load_tree(request.tree_file, request.params, registry=registry, include_path=request.include_path)
        _opened[key] = (tree, open_cell(request.cell or tree.cell, request.cell_params))
    return _opened[key]


def _run_one(request: RunRequest, seed: int, registry: SkillRegistry | None = None) -> EpisodeResult:
    tree, cell = open_request(request, registry)
    return run_episode(tree, cell, seed, trace=request.trace)


def _watch_parent(parent: int) -> None:
    """Exit this worker once its parent is gone (reparented): a batch whose parent was killed
    must not leave workers ticking episodes nobody collects."""
    while os.getppid() == parent:
        time.sleep(0.2)
    os._exit(1)


def _worker_init(parent: int) -> None:
    """Workers leave Ctrl-C, SIGTERM and SIGHUP to the parent, which keeps the finished episodes
    and then kills them: a signal to the whole process group must not print a traceback per
    worker, nor end a worker half-way through handing back a result."""
    for signum in STOP_SIGNALS:
        signal.signal(signum, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()


def _kill_workers(pool: ProcessPoolExecutor) -> None:
    """Kill the pool's processes at once: waiting for their running episodes made Ctrl-C take as
    long as an episode. SIGKILL, because the workers ignore SIGTERM (see `_worker_init`); then
    the executor notices them gone and is joined, which frees its queues. `_processes` is
    private, but the only handle on them before Python 3.14's `ProcessPoolExecutor.kill_workers`."""
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        with contextlib.suppress(Exception):
            process.kill()
    pool.shutdown(wait=True, cancel_futures=True)


@contextlib.contextmanager
def _no_sigpipe() -> Iterator[None]:
    """SIGPIPE ignored while a pool runs: the CLI restores its default action (`| head` ends
    quietly), which would kill the parent when the executor writes to a worker just killed,
    where Python raises BrokenPipeError and the executor copes."""
    if not hasattr(signal, "SIGPIPE") or threading.current_thread() is not threading.main_thread():
        yield
        return
    before = signal.signal(signal.SIGPIPE, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGPIPE, before)


def _outcome(future: Future[EpisodeResult], seed: int) -> EpisodeResult:
    """A worker's result, or a failed episode when the worker itself broke (killed, out of memory)."""
    try:
        return future.result()
    except Exception as exc:  # noqa: BLE001 - the batch keeps every other episode
        return EpisodeResult(
            seed, "FAILURE", f"error: the worker process failed: {type(exc).__name__}: {exc}", 0.0, 0.0
        )


def _in_pool(
    request: RunRequest, seeds: Iterable[int], workers: int, registry: SkillRegistry | None
) -> Iterator[EpisodeResult]:
    """Results as they finish, with at most 2 x `workers` episodes submitted at a time: the seeds
    are drawn lazily, so a billion episodes cost no more memory than ten. A worker that dies (an
    OOM kill) breaks the pool: the episodes in flight fail and a fresh pool runs the rest."""
    context = multiprocessing.get_context("spawn")

    def new_pool() -> ProcessPoolExecutor:
        return ProcessPoolExecutor(
            max_workers=workers, mp_context=context, initializer=_worker_init, initargs=(os.getpid(),)
        )

    pool = new_pool()
    pending: dict[Future[EpisodeResult], int] = {}
    todo = iter(seeds)
    with _no_sigpipe():
        try:
            while True:
                for seed in itertools.islice(todo, 2 * workers - len(pending)):
                    try:
                        future = pool.submit(_run_one, request, seed, registry)
                    except BrokenProcessPool:
                        pool.shutdown(wait=True)
                        pool = new_pool()
                        future = pool.submit(_run_one, request, seed, registry)
                    pending[future] = seed
                if not pending:
                    break
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in finished:
                    yield _outcome(future, pending.pop(future))
        except BaseException:  # Ctrl-C, a signal, or the caller giving up: no worker goes on
            _kill_workers(pool)
            raise
        pool.shutdown(wait=True)


def run_batch(
    request: RunRequest,
    seeds: Iterable[int],
    workers: int = 1,
    on_result: Callable[[EpisodeResult], None] | None = None,
    registry: SkillRegistry | None = None,
) -> BatchResult:
    """Episodes for `seeds` (any iterable, drawn lazily), sorted by seed. Ctrl-C keeps the
    episodes already finished. The tree, the cell and the cell's capabilities are checked here,
    before any worker starts, so bad input is an InputError rather than a batch of failed
    episodes."""
    tree, cell = open_request(request, registry)
    check_cell(tree, cell)
    batch = BatchResult(tree=request.tree_file, cell=cell.name, episodes=[])
    done: list[EpisodeResult] = []
    results: Iterator[EpisodeResult] = (
        (_run_one(request, seed, registry) for seed in seeds)
        if workers <= 1
        else _in_pool(request, seeds, workers, registry)
    )
    try:
        for result in results:
            done.append(result)
            if on_result is not None:
                on_result(result)
    except KeyboardInterrupt:
        batch.interrupted = True
    finally:
        close = getattr(results, "close", None)
        if close is not None:
            close()  # the pool's generator kills its workers when left early
    batch.episodes = sorted(done, key=lambda e: e.seed)
    return batch
