"""`pegbt run --backend ray`: episodes as Ray tasks, on a local Ray instance or a cluster
(`--address auto|HOST:PORT`). Only a backend (`pegbt.trees.runs.batch.Backend`): the batch loop,
streaming, retries and progress are those of every backend. Ray is imported here alone, so
`pegbt --help`, `validate` and local runs never import it.

Every node runs `pegbt.trees.runs.batch.run_job` in its own Python, so it needs pegbt (with the
leaves the tree uses) installed at the driver's version, and the tree, its includes and the
cell file at the paths the driver gives (a shared or synced folder): docs/guide/cli.md, "Ray backend".

Retries: Ray's own are off (`max_retries=0`); an episode whose worker process or node dies, or
whose result is lost with its node, is run again by the batch loop, at most `RETRIES` more
times, then fails with the reason. One counter, one place, and never Ray's unbounded retries of
a task its memory monitor killed. An exception raised by the episode itself is no loss: it would
be raised again, so it fails the episode at once."""

from __future__ import annotations

import contextlib
import logging
import os
import socket
from collections.abc import Collection
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.runs.batch import Job, WorkerLost, failed, run_job

RETRIES = 2  # runs after the first of an episode lost with its worker or node
CONNECT_S = 5.0  # how long --address HOST:PORT may take to answer
POLL_S = 0.5  # ray.wait returns this often, so that Ctrl-C and signals are handled


class RayBackend:
    """Ray tasks of one CPU each; the batch keeps 2 per cluster CPU in flight."""

    retries = RETRIES

    def __init__(self, registry: SkillRegistry | None, address: str | None, workers: int | None) -> None:
        try:
            import ray
        except ImportError:
            message = "ray is not installed; `pip install 'pegbt[ray]'`"
            raise InputError([Diagnostic("--backend ray", 0, 0, message)]) from None
        self.ray = ray
        self._jobs: dict[Any, Job] = {}  # what each running task is, for the reason when it raises
        self.started = not ray.is_initialized()  # a caller's own ray.init (a test, a notebook) stays theirs
        if self.started:
            if address and address != "auto":
                _check_reachable(address)
            try:
                ray.init(
                    address=address,
                    num_cpus=None if address else (workers or os.cpu_count()),
                    include_dashboard=False,  # seconds of start-up and a port; `ray start` gives a cluster one
                    log_to_driver=False,  # worker output would tear through the progress bar
                    logging_level=logging.WARNING,
                )
            except (ConnectionError, ValueError, RuntimeError) as exc:
                raise InputError(
                    [Diagnostic("--address", 0, 0, f"cannot reach a Ray cluster at {address}: {exc}")]
                ) from None
        self.task = ray.remote(run_job).options(num_cpus=1, max_retries=0)
        self.registry = ray.put(registry)  # once, not with every task

    def slots(self) -> int:
        return max(1, int(self.ray.cluster_resources().get("CPU", 1)))

    def submit(self, job: Job) -> Any:
        ref = self.task.remote(job, self.registry)
        self._jobs[ref] = job
        return ref

    def wait(self, handles: Collection[Any]) -> Collection[Any]:
        ready, rest = self.ray.wait(list(handles), num_returns=1, timeout=POLL_S, fetch_local=False)
        if ready and rest:  # everything else that finished meanwhile, without waiting for it
            more, _ = self.ray.wait(rest, num_returns=len(rest), timeout=0, fetch_local=False)
            ready += more
        return ready

    def result(self, handle: Any) -> EpisodeResult:
        job = self._jobs.pop(handle)
        try:
            return self.ray.get(handle)
        except self.ray.exceptions.RayTaskError as exc:  # the episode itself raised: it would again
            return failed(job, f"error: the episode raised on its Ray worker: {exc.cause!r}")
        except self.ray.exceptions.RayError as exc:  # its worker process or node is gone
            raise WorkerLost(f"the Ray worker was lost: {type(exc).__name__}: {_first_line(exc)}") from None

    def kill(self, handles: Collection[Any]) -> None:
        """Cancel the running episodes at once (force: their worker processes are killed), then
        let go of a local instance this backend started."""
        for ref in handles:
            self.ray.cancel(ref, force=True)
        self.close()

    def close(self) -> None:
        if self.started:
            self.ray.shutdown()


# HTTP/2's client preface and an empty SETTINGS frame: a Ray head's GCS is a gRPC server, which
# answers with a SETTINGS frame of its own (RFC 9113, sec. 3.4); anything else listening there
# (a web server, a database) does not, and ray.init would retry it without end.
_HTTP2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])
_SETTINGS = 4


def _check_reachable(address: str) -> None:
    """Refuse a HOST:PORT nothing listens on, or where what listens is no gRPC server, at once:
    ray.init retries either for minutes, in C++ where neither Ctrl-C nor SIGTERM reaches Python."""
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        raise InputError([Diagnostic("--address", 0, 0, f"expected auto or HOST:PORT, got {address!r}")])
    try:
        connection = socket.create_connection((host, int(port)), timeout=CONNECT_S)
    except OSError as exc:  # refused, unreachable, or no answer to the connect within CONNECT_S
        message = f"no Ray cluster at {address}: {exc.strerror or exc} (`ray start --head` on that node gives one)"
        raise InputError([Diagnostic("--address", 0, 0, message)]) from None
    answer = b""
    with connection, contextlib.suppress(OSError):  # a listener that says nothing, or hangs up
        connection.sendall(_HTTP2_PREFACE)
        while len(answer) < 4:  # a frame header's type is its 4th byte; TCP may hand it over in pieces
            piece = connection.recv(9 - len(answer))
            if not piece:
                break
            answer += piece
    if len(answer) < 4 or answer[3] != _SETTINGS:
        message = f"what listens at {address} is not a Ray head (it does not answer as a gRPC server)"
        raise InputError([Diagnostic("--address", 0, 0, message)])


def _first_line(exc: Exception) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else ""
