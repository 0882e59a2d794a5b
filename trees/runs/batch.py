"""Run episodes for a range of seeds, serially, in worker processes or on a Ray cluster, with
identical results.

The batch loop (`_stream`) is one for every backend: it draws the episodes lazily, keeps at most
2 per slot in flight, yields results as they finish, runs an episode lost with its worker again
up to the backend's `retries`, and stops every worker at once when left early. A backend only
submits, waits and hands back (`Backend`); this module's is the local process pool,
`trees/runs/ray_backend.py` has Ray's.

A worker gets the job (plain data) and the skill registry, which pickles as the names and
classes it holds: classes travel by reference, so a worker imports their modules again. Without
a registry, each process builds `SkillRegistry.default()`."""

from __future__ import annotations

import contextlib
import itertools
import json
import multiprocessing
import os
import signal
import threading
import time
from collections import OrderedDict, deque
from collections.abc import Callable, Collection, Container, Hashable, Iterable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass, field, replace
from typing import Any, Protocol

from pegbt.core.diagnostics import InputError
from pegbt.core.verdict import Outcome
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.engine.cell_contract import Cell, Episode
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.engine.sources import Digests, first_difference, run_digests
from pegbt.trees.engine.spec import TreeSpec
from pegbt.trees.results.result import BatchResult, EpisodeResult
from pegbt.trees.runs.cell_choice import cell_capabilities, check_capabilities, open_cell
from pegbt.trees.runs.grid import Grid, point_key

STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))
OPENED_PER_PROCESS = 8  # trees and cells a process keeps open: a sweep's combinations come one after another


@dataclass(frozen=True)
class RunRequest:
    """Everything a worker needs to rebuild the run; plain data, so it crosses processes."""

    tree_file: str
    params: dict[str, Any] = field(default_factory=dict)
    cell: str | None = None
    cell_params: dict[str, Any] = field(default_factory=dict)
    trace: bool = False
    scene: bool = False  # the trace also holds what a recording needs (`--rerun`: pegbt.trees.watching.scene_trace)
    include_path: tuple[str, ...] = ()  # --include-path folders a tree may include from

    def key(self) -> str:
        return json.dumps(asdict(self), sort_keys=True, default=str)


RECORDING_CHOICES = ("trace", "scene")  # RunRequest's fields that say what a run records, not what it runs


def request_record(request: RunRequest) -> dict[str, Any]:
    """A request as a trace's header holds it: what the run ran, less what it recorded (`trace`,
    `scene`), which a re-run chooses for itself."""
    return {
        key: list(value) if isinstance(value, tuple) else value
        for key, value in asdict(request).items()
        if key not in RECORDING_CHOICES
    }


def request_from_record(record: Mapping[str, Any], trace: bool = False) -> RunRequest:
    """The request a trace's header holds (see `request_record`)."""
    return RunRequest(**{**record, "include_path": tuple(record.get("include_path", ())), "trace": trace})


@dataclass(frozen=True)
class Job:
    """One episode: its request (a sweep's combination already in `cell_params`), its seed, and
    the combination as the command line wrote it (empty outside a sweep)."""

    request: RunRequest
    seed: int
    point: Mapping[str, Any] = field(default_factory=dict)
    sources: Digests = ()  # the driver's files; a worker whose copies differ fails the episode


@dataclass(frozen=True)
class RunPlan:
    """A batch as the driver decides it, once (docs/design.md, "The loop"): the request, the
    validated tree, the cell's name and capabilities known from its file (so a batch on workers
    compiles no MuJoCo model in the driver), the digests of every file the tree and cell read,
    the seeds, a sweep's combinations, the episodes a resumed batch already has, and the
    results file's record of the run. `run_plan` runs it; the workers get its jobs."""

    request: RunRequest
    tree: TreeSpec
    cell_ref: str | None
    cell_name: str
    capabilities: frozenset[str]
    sources: Digests
    seeds: Sequence[int]  # a sweep walks them once per combination: a range, not an iterator
    points: Grid | None = None
    previous: tuple[EpisodeResult, ...] = ()
    config: Mapping[str, Any] = field(default_factory=dict)

    def jobs(self) -> Iterator[Job]:
        """Every episode still to run, lazily."""
        done = {(point_key(e.grid), e.seed) for e in self.previous}
        return sweep_jobs(self.request, self.seeds, self.points, done, self.sources)


def plan_run(
    request: RunRequest,
    seeds: Sequence[int],
    registry: SkillRegistry | None = None,
    *,
    points: Grid | None = None,
    previous: Iterable[EpisodeResult] = (),
) -> RunPlan:
    """Load and validate the tree, hash its sources and check its leaves' needs against the
    cell's capabilities from the cell file (InputError on bad input, before any worker starts)."""
    tree = load_tree(request.tree_file, request.params, registry=registry, include_path=request.include_path)
    cell_ref = request.cell or tree.cell
    digests = run_digests(tree.sources, cell_ref)  # before the cell opens: what it reads is what was hashed
    name, capabilities = cell_capabilities(cell_ref, request.cell_params)
    check_capabilities(tree, name, capabilities)
    return RunPlan(request, tree, cell_ref, name, capabilities, digests, seeds, points, tuple(previous))


class OpenedRuns:
    """The trees and cells one process has opened, by request and registry, the least recently
    used closed past OPENED_PER_PROCESS (a sweep's combinations come one after another, so a
    worker opens each cell once and its memory stays bounded). The driver's serial batch holds
    one for its run; a worker process holds its own (`worker_runs`)."""

    def __init__(self) -> None:
        self._opened: OrderedDict[tuple[str, RegistryKey], tuple[TreeSpec, Cell[Episode], Digests]] = OrderedDict()

    def add(self, request: RunRequest, registry: SkillRegistry | None, tree: TreeSpec, digests: Digests) -> None:
        """A tree the caller validated, with its cell opened here: what the jobs of `request` run."""
        self._keep(
            (request.key(), _registry_key(registry)),
            (tree, open_cell(_cell_ref(request, tree), request.cell_params), digests),
        )

    def open(self, request: RunRequest, registry: SkillRegistry | None) -> tuple[TreeSpec, Cell[Episode], Digests]:
        """The tree, the cell and the digests of the files as this process read them."""
        key = (request.key(), _registry_key(registry))
        if key in self._opened:
            self._opened.move_to_end(key)
            return self._opened[key]
        tree = load_tree(request.tree_file, request.params, registry=registry, include_path=request.include_path)
        digests = run_digests(tree.sources, _cell_ref(request, tree))
        return self._keep(key, (tree, open_cell(_cell_ref(request, tree), request.cell_params), digests))

    def _keep(
        self, key: tuple[str, RegistryKey], opened: tuple[TreeSpec, Cell[Episode], Digests]
    ) -> tuple[TreeSpec, Cell[Episode], Digests]:
        self._opened[key] = opened
        while len(self._opened) > OPENED_PER_PROCESS:
            self._opened.popitem(last=False)
        return opened


RegistryKey = tuple[tuple[str, str, str], ...] | None


def open_request(request: RunRequest, registry: SkillRegistry | None = None) -> tuple[TreeSpec, Cell[Episode]]:
    """The validated tree and the opened cell of one request, for a caller that runs or films
    its episodes itself (`pegbt render`, the tests); nothing is kept."""
    tree, cell, _ = OpenedRuns().open(request, registry)
    return tree, cell


def _registry_key(registry: SkillRegistry | None) -> RegistryKey:
    """What a registry holds, by value: a registry that crossed into a worker is a new object."""
    if registry is None:
        return None
    return tuple((name, cls.__module__, cls.__qualname__) for name, cls in registry.items())


def _cell_ref(request: RunRequest, tree: TreeSpec) -> str | None:
    return request.cell or tree.cell


_worker: OpenedRuns | None = None  # a worker process's own; the driver never makes one


def worker_runs() -> OpenedRuns:
    """The runs this worker process has opened (a pool's or a Ray task's process): state that
    lives as long as the worker, made on its first job."""
    global _worker
    if _worker is None:
        _worker = OpenedRuns()
    return _worker


def run_job(
    job: Job,
    registry: SkillRegistry | None = None,
    opened: OpenedRuns | None = None,
    observers: Sequence[Observer[Any]] = (),
) -> EpisodeResult:
    """One episode, in whichever process runs it (`opened`: the serial batch's runs, else the
    worker's), with `observers` watching it (in that process); its result carries the sweep's
    combination. A worker whose tree or cell files are
    not the driver's (a Ray node's synced folder that lags, a file edited while the batch runs)
    fails the episode with the reason instead of ticking it."""
    try:
        tree, cell, digests = (opened or worker_runs()).open(job.request, registry)
    except InputError as exc:  # a sweep's combination the cell refuses as a whole (each value alone passed)
        what = "this combination" if job.point else "the tree and cell"
        return failed(job, f"error: cannot open {what}: {'; '.join(d.message for d in exc.diagnostics)}")
    if job.sources and (difference := first_difference(job.sources, digests)) is not None:
        return failed(job, f"error: the worker's files are not the driver's: {difference}")
    result = run_episode(tree, cell, job.seed, trace=job.request.trace, scene=job.request.scene, observers=observers)
    result.grid = dict(job.point)
    return result


def failed(job: Job, reason: str) -> EpisodeResult:
    """The result of an episode whose worker gave none back."""
    return EpisodeResult(job.seed, Outcome.FAILURE, reason, 0.0, 0.0, grid=dict(job.point))


class WorkerLost(Exception):
    """The worker of an episode (its process, or its node) went away before handing back a
    result: the episode may run again."""


class Backend(Protocol):
    """Where episodes run. `retries`: how many more times an episode lost with its worker runs."""

    retries: int

    def slots(self) -> int:
        """How many episodes run at once."""

    def submit(self, job: Job) -> Hashable:
        """Start `job`; the handle is what `wait` and `result` take."""

    def wait(self, handles: Collection[Hashable]) -> Collection[Hashable]:
        """Those of `handles` that finished: at least one, or none after a short while (so that
        a signal handler gets to run)."""

    def result(self, handle: Hashable) -> EpisodeResult:
        """The result of a finished handle; raises WorkerLost when its worker went away."""

    def kill(self, handles: Collection[Hashable]) -> None:
        """Stop every running episode at once (Ctrl-C, a signal, the caller giving up)."""

    def close(self) -> None:
        """The batch is done: let the workers go."""


def _stream(backend: Backend, jobs: Iterable[Job]) -> Iterator[EpisodeResult]:
    """Results as they finish, with at most 2 x `slots` episodes in flight: the jobs are drawn
    lazily, so a billion episodes cost no more memory than ten. An episode lost with its worker
    runs again (before new ones) up to `backend.retries` times, then fails; a lost attempt gives
    no result, so no episode is ever counted twice."""
    pending: dict[Hashable, tuple[Job, int]] = {}
    again: deque[tuple[Job, int]] = deque()
    todo = iter(jobs)
    bound = 2 * backend.slots()
    try:
        while True:
            while len(pending) < bound:
                if not again:
                    new = next(todo, None)
                    if new is None:
                        break
                    again.append((new, 0))
                job, lost = again.popleft()
                pending[backend.submit(job)] = (job, lost)
            if not pending:
                break
            for handle in backend.wait(list(pending)):
                job, lost = pending.pop(handle)
                try:
                    outcome = backend.result(handle)
                except WorkerLost as exc:
                    if lost < backend.retries:
                        again.append((job, lost + 1))
                        continue
                    attempts = f" ({lost + 1} attempts)" if lost else ""
                    outcome = failed(job, f"error: {exc}{attempts}")
                yield outcome
    except BaseException:  # Ctrl-C, a signal, or the caller giving up: no worker goes on
        backend.kill(list(pending))
        raise
    backend.close()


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


class ProcessPool:
    """`workers` local processes. A worker that dies (an OOM kill) breaks the pool: the episodes
    in flight fail, and a fresh pool runs the rest. They are not run again (`retries` 0): on one
    machine, what killed a worker would most likely kill the retry as well."""

    retries = 0

    def __init__(self, workers: int, registry: SkillRegistry | None) -> None:
        self.workers, self.registry = workers, registry
        self.context = multiprocessing.get_context("spawn")
        self.pool = self._new_pool()

    def _new_pool(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(
            max_workers=self.workers, mp_context=self.context, initializer=_worker_init, initargs=(os.getpid(),)
        )

    def slots(self) -> int:
        return self.workers

    def submit(self, job: Job) -> Future[EpisodeResult]:
        try:
            return self.pool.submit(run_job, job, self.registry)
        except BrokenProcessPool:
            self.pool.shutdown(wait=True)
            self.pool = self._new_pool()
            return self.pool.submit(run_job, job, self.registry)

    def wait(self, handles: Collection[Any]) -> Collection[Any]:
        return wait(handles, return_when=FIRST_COMPLETED).done

    def result(self, handle: Any) -> EpisodeResult:
        try:
            return handle.result()
        except Exception as exc:  # noqa: BLE001 - a broken worker (killed, out of memory): the batch goes on
            raise WorkerLost(f"the worker process failed: {type(exc).__name__}: {exc}") from None

    def kill(self, handles: Collection[Any]) -> None:
        """Kill the pool's processes at once: waiting for their running episodes made Ctrl-C
        take as long as an episode. SIGKILL, because the workers ignore SIGTERM (see
        `_worker_init`); then the executor notices them gone and is joined, which frees its
        queues. `_processes` is private, but the only handle on them before Python 3.14's
        `ProcessPoolExecutor.kill_workers`."""
        for process in list((getattr(self.pool, "_processes", None) or {}).values()):
            with contextlib.suppress(Exception):
                process.kill()
        self.pool.shutdown(wait=True, cancel_futures=True)

    def close(self) -> None:
        self.pool.shutdown(wait=True)


def open_backend(name: str, workers: int | None, registry: SkillRegistry | None, address: str | None) -> Backend:
    """The backend `--backend` names: the local pool of `workers` processes, or Ray (a local
    instance of `workers` CPUs, or the cluster at `address`), imported only when asked for."""
    if name == "ray":
        from pegbt.trees.runs.ray_backend import RayBackend

        return RayBackend(registry, address, workers)
    return ProcessPool(workers or 1, registry)


def sweep_jobs(
    request: RunRequest,
    seeds: Iterable[int],
    points: Grid | None,
    skip: Container[tuple[str, int]],
    sources: Digests = (),
) -> Iterator[Job]:
    """Every (combination, seed) not in `skip`, lazily: a batch without a grid is one
    combination, the empty one. The combinations come one after another, every seed of each (so
    a worker opens each cell once, and an interrupted sweep holds whole combinations)."""
    for point in points if points else ({},):
        combined = replace(request, cell_params=request.cell_params | dict(point)) if point else request
        key = point_key(point)
        yield from (Job(combined, seed, point, sources) for seed in seeds if (key, seed) not in skip)


class EpisodeSink(Protocol):
    """What takes each episode as it finishes: the results file, the trace, the progress bar."""

    def add(self, episode: EpisodeResult) -> None: ...


def run_plan(
    plan: RunPlan,
    workers: int | None = 1,
    sinks: Sequence[EpisodeSink] = (),
    registry: SkillRegistry | None = None,
    *,
    backend: str = "local",
    address: str | None = None,
    observers: Sequence[Observer[Any]] = (),
    watch_first: Sequence[Observer[Any]] = (),
) -> BatchResult:
    """Run the episodes `plan` has still to run, each handed to every sink as it finishes, and
    return the finished batch: the plan's earlier episodes and these, sorted by combination
    then seed, with the plan's config. Serially, the driver ticks the tree it validated and
    opens each cell once; on workers, each worker loads its own and checks its files against
    the plan's digests. Ctrl-C keeps the episodes already finished (`interrupted`).
    `observers` watch every episode: only in this process (the local backend, one worker).
    `watch_first`: observers of the first episode alone, which then runs in this process before
    the others start (`pegbt run --live`)."""
    serial = backend == "local" and (workers or 1) <= 1
    if observers and not serial:
        raise ValueError("observers watch the episodes of this process: the local backend, one worker")
    jobs = plan.jobs()
    opened = OpenedRuns()
    if plan.points is None and (serial or watch_first):  # a sweep's jobs each have a request of their own
        opened.add(plan.request, registry, plan.tree, plan.sources)  # workers alone: no cell in the driver
    watched = [job for job in [next(jobs, None)] if job is not None] if watch_first else []
    first = (run_job(job, registry, opened, [*observers, *watch_first]) for job in watched)
    rest: Iterator[EpisodeResult] = (
        (run_job(job, registry, opened, observers) for job in jobs)
        if serial
        # opened when first drawn: a watched first episode that fails leaves no backend behind
        else _lazily(lambda: _in_backend(open_backend(backend, workers, registry, address), jobs))
    )
    results = itertools.chain(first, rest)
    done: list[EpisodeResult] = [*plan.previous]
    interrupted = False
    try:
        for result in results:
            done.append(result)
            for sink in sinks:
                sink.add(result)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        close = getattr(rest, "close", None)
        if close is not None:
            close()  # the backend's generator kills its workers when left early
    episodes = sorted(done, key=episode_order(plan.points))
    return BatchResult(plan.request.tree_file, plan.cell_name, episodes, interrupted, dict(plan.config))


class _Callback:
    """`run_batch`'s `on_result` as a sink."""

    def __init__(self, call: Callable[[EpisodeResult], None]) -> None:
        self.add = call


def run_batch(
    request: RunRequest,
    seeds: Sequence[int],
    workers: int | None = 1,
    on_result: Callable[[EpisodeResult], None] | None = None,
    registry: SkillRegistry | None = None,
    *,
    points: Grid | None = None,
    backend: str = "local",
    address: str | None = None,
    observers: Sequence[Observer[Any]] = (),
) -> BatchResult:
    """`run_plan` of the plan of `request` over `seeds` (for each sweep combination in `points`
    if any), `on_result` called with each episode as it finishes, `observers` watching each."""
    plan = plan_run(request, seeds, registry, points=points)
    sinks = [_Callback(on_result)] if on_result is not None else []
    return run_plan(plan, workers, sinks, registry, backend=backend, address=address, observers=observers)


def episode_order(points: Grid | None) -> Callable[[EpisodeResult], tuple[int, int]]:
    """The sort key of a batch's episodes: the combination's place in the grid, then the seed."""
    if points is None:
        return lambda episode: (0, episode.seed)
    grid = points
    return lambda episode: (grid.place(episode.grid) or 0, episode.seed)


def _lazily(make: Callable[[], Iterator[EpisodeResult]]) -> Iterator[EpisodeResult]:
    """`make()`'s results, made when the first is drawn (closing this closes it)."""
    yield from make()


def _in_backend(backend: Backend, jobs: Iterable[Job]) -> Iterator[EpisodeResult]:
    with _no_sigpipe():
        yield from _stream(backend, jobs)
