"""The `--json` results file of `pegbt run`: streamed while the batch runs, the configuration it
came from, and reading it back for `--resume` and `--replay`.

While a batch runs, `OUT.partial.jsonl` holds a `{"type": "config", ...}` line and then one
`{"type": "episode", ...}` line per finished episode, flushed and fsynced as each ends: a crash,
an OOM kill or a power cut keeps every episode that finished. When the batch ends (also on Ctrl-C
or a signal) OUT is written whole through a temporary file and `os.replace`, and the partial file
is removed. Appending lines rather than rewriting OUT every episode keeps a long batch linear."""

from __future__ import annotations

import contextlib
import json
import platform
import sys
from collections.abc import Sequence
from dataclasses import asdict, fields
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import MAX_RESULTS_BYTES, LockedFile, read_text, write_atomically
from pegbt.trees.engine.sources import cell_file, sha256
from pegbt.trees.results.result import BatchResult, EpisodeResult
from pegbt.trees.results.results_schema import RESULTS_FORMAT, check_results, loads
from pegbt.trees.results.trace_file import encode
from pegbt.trees.runs.batch import RunRequest, episode_order, request_record
from pegbt.trees.runs.grid import Grid, point_key

PARTIAL_SUFFIX = ".partial.jsonl"


def partial_path(out: str | Path) -> Path:
    return Path(f"{out}{PARTIAL_SUFFIX}")


def versions() -> dict[str, str]:
    """What made a figure: Python, and pegbt, mujoco, numpy and py_trees from their metadata
    (importing nothing; MuJoCo is bit-exact only within one release); torch only when the run
    already imported it, since importing it for this would cost seconds."""
    found = {"python": platform.python_version()}
    for name in ("pegbt", "mujoco", "numpy", "py_trees"):
        with contextlib.suppress(PackageNotFoundError):
            found[name] = version(name)
    if "torch" in sys.modules:
        found["torch"] = str(getattr(sys.modules["torch"], "__version__", "?"))
    return found


def run_config(
    request: RunRequest,
    cell_ref: str | None,
    seed: int,
    episodes: int,
    workers: int | None,
    argv: list[str],
    *,
    grid: dict[str, list[Any]] | None = None,
    backend: dict[str, Any] | None = None,
    trace: str | None = None,
    sources: dict[str, str] | None = None,
) -> dict[str, Any]:
    """What `--replay` needs to run the batch again, and `--resume` to refuse another one: the
    request, the tree and cell files with the sha256 of their content, seeds, versions, command;
    a sweep's `grid` (`{path: [values]}`, `episodes` per combination). The backend and the trace
    file are a record only (a batch may resume elsewhere): `pegbt report` finds the trace there."""
    cell = cell_file(cell_ref)
    return {
        "format": RESULTS_FORMAT,
        "request": asdict(request) | {"trace": False, "scene": False},  # what is recorded: a record only
        "tree": {"path": str(Path(request.tree_file).resolve()), "sha256": sha256(request.tree_file)},
        "cell": {
            "ref": cell_ref or "clock",
            "path": str(cell.resolve()) if cell else None,
            "sha256": sha256(cell) if cell else None,
        },
        "sources": dict(sources or {}),  # every file of the tree, includes too: what --resume checks
        "seed": seed,
        "episodes": episodes,
        "workers": workers,
        "backend": backend or {"name": "local"},
        **({"grid": grid} if grid else {}),
        "trace": str(Path(trace).resolve()) if trace else None,
        "versions": versions(),
        "argv": list(argv),
    }


def request_of(config: dict[str, Any], trace: bool) -> RunRequest:
    """The request a results file was run with, tree at its recorded absolute path; raises
    InputError when the tree or cell file is gone or its content changed since."""
    known = {f.name for f in fields(RunRequest)}
    recorded: dict[str, Any] = {k: v for k, v in config["request"].items() if k in known}
    for name, value in recorded.items():  # JSON gave lists where the request holds tuples
        if isinstance(value, list) and isinstance(getattr(RunRequest, name, None), tuple):
            recorded[name] = tuple(value)
    recorded |= {"tree_file": config["tree"]["path"], "trace": trace}
    request = RunRequest(**recorded)
    problems = []
    recorded_files = [(what, config[what].get("path"), config[what].get("sha256")) for what in ("tree", "cell")]
    recorded_files += [("source", path, digest) for path, digest in (config.get("sources") or {}).items()]
    for what, path, digest in recorded_files:
        if path is None:
            continue
        try:
            now = sha256(path)
        except InputError as exc:
            problems.append(Diagnostic(path, 0, 0, f"the {what} file of the results: {exc.diagnostics[0].message}"))
            continue
        if now != digest:
            problems.append(Diagnostic(path, 0, 0, f"the {what} file changed since the results were written"))
    if problems:
        raise InputError(problems)
    return request


def results_path(given: str | Path) -> Path:
    """OUT for OUT or its partial file `OUT.partial.jsonl`: either names the batch."""
    path = Path(given)
    return path.with_name(path.name.removesuffix(PARTIAL_SUFFIX)) if path.name.endswith(PARTIAL_SUFFIX) else path


def load_results(out: str | Path) -> tuple[dict[str, Any], list[EpisodeResult]]:
    """The configuration and the finished episodes of a results file: its partial file when a
    batch broke off (a superset of OUT, see `ResultsWriter`), else OUT; either may be named. A
    truncated last line of the partial file (the crash came mid-write) is dropped; the rest must
    pass `results_schema.check_results` whole; episodes are unique by seed (and a sweep's
    combination), sorted as the batch ran them."""
    partial = partial_path(results_path(out))
    source = partial if partial.exists() else results_path(out)
    text = read_text(source, MAX_RESULTS_BYTES)
    try:
        if source == partial:
            lines = text.splitlines()
            if lines and not text.endswith("\n"):
                lines.pop()  # cut off mid-write
            records = [loads(line) for line in lines]
            if not all(isinstance(r, dict) for r in records):
                raise TypeError("a line is not a JSON object")
            config = next(r["config"] for r in records if r.get("type") == "config")
            raw = [r["episode"] for r in records if r.get("type") == "episode"]
        else:
            data = loads(text)
            if not isinstance(data, dict):
                raise TypeError("not a JSON object")
            config, raw = data["config"], data["episodes"]
            if not isinstance(raw, list):
                raise TypeError("episodes is not a list")
    except (ValueError, KeyError, TypeError, StopIteration) as exc:
        message = f"not a results file of `pegbt run --json` with its config: {type(exc).__name__}: {exc}"
        raise InputError([Diagnostic(str(source), 0, 0, message)]) from None
    check_results(config, raw, str(source))
    grid = config.get("grid") or {}
    points = Grid(grid) if grid else None
    episodes = {(point_key(e.grid), e.seed): e for e in map(EpisodeResult.from_json, raw)}
    return config, sorted(episodes.values(), key=episode_order(points))


class ResultsWriter:
    """Streams the episodes of a batch to `OUT.partial.jsonl` as they finish and writes OUT
    when it ends. `previous` are the episodes a `--resume` starts from: they go into the partial
    file first, so that it alone always holds everything finished. The partial file is locked
    for the run (`LockedFile`): a second run on the same OUT is refused, never mixed in."""

    def __init__(
        self, out: str | Path, config: dict[str, Any], previous: Sequence[EpisodeResult] = (), resuming: bool = False
    ) -> None:
        self.out, self.partial = Path(out), partial_path(out)
        self.kept = len(previous)
        lines = [json.dumps({"type": "config", "config": config}, default=str)]
        lines += [json.dumps({"type": "episode", "episode": e.to_json()}) for e in previous]
        first = "".join(line + "\n" for line in lines).encode()
        self.out.parent.mkdir(parents=True, exist_ok=True)
        # a resumed batch takes over its own partial file (one that broke off before its first
        # episode included); a new batch never replaces one
        self.file = LockedFile.replace(self.partial, first) if resuming else LockedFile.create(self.partial, first)

    def add(self, episode: EpisodeResult) -> None:
        """Keep one more finished episode; a full disk is one line naming the file and what it kept."""
        try:
            self.file.append((json.dumps({"type": "episode", "episode": episode.to_json()}) + "\n").encode())
        except InputError as exc:
            (problem,) = exc.diagnostics
            kept = f"; it keeps the {self.kept} episodes finished before"
            raise InputError([Diagnostic(problem.path, 0, 0, problem.message + kept)]) from None
        self.kept += 1

    def finish(self, batch: BatchResult) -> None:
        """Write OUT whole, then drop the partial file, which OUT now supersedes."""
        try:
            write_atomically(self.out, json.dumps(batch.to_json(), indent=2, default=str) + "\n")
        except InputError as exc:
            self.file.close()
            (problem,) = exc.diagnostics
            message = f"{problem.message}; the {self.kept} episodes are in {self.partial}"
            raise InputError([Diagnostic(problem.path, 0, 0, message)]) from None
        self.partial.unlink(missing_ok=True)  # still locked: no other run takes the name meanwhile
        self.file.close()


class TraceWriter:
    """Streams `--trace`: created before the batch starts with its header record (a sweep's
    grid: its records name their combination by its place in it, `point`), then each episode's
    records as it finishes, and its last record, how it ended; locked for the run, so that a
    second run on the same trace is refused instead of interleaving with this one. The cell's
    name comes from the plan: the driver opens no cell for it."""

    def __init__(self, out: str | Path, request: RunRequest, cell_name: str, grid: dict[str, list[Any]]) -> None:
        from pegbt.trees.results.results_schema import TRACE_FORMAT

        header = {
            "type": "run",
            "format": TRACE_FORMAT,
            "tree": request.tree_file,
            "cell": cell_name,
            "request": request_record(request),  # what `pegbt render` re-runs an episode of the trace from
        }
        header |= {"grid": grid} if grid else {}
        self.out, self.points = out, Grid(grid) if grid else None
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        self.file = LockedFile.replace(out, encode(out, [header]))  # gzip for a .gz name (trace_file)

    def add(self, episode: EpisodeResult) -> None:
        """The episode's records, then dropped from it: a long batch never holds every sample."""
        tag = {"point": self.points.place(episode.grid)} if self.points and episode.grid else {}
        self.file.append(encode(self.out, (record | tag for record in episode_records(episode))))
        episode.trace = []

    def close(self) -> None:
        self.file.close()


_ENDED = ("seed", "status", "reason", "tree_status", "sim_time_s")  # an episode's last trace record


def episode_records(episode: EpisodeResult) -> list[dict[str, Any]]:
    """An episode's trace records, then its last, how it ended: the task's verdict included,
    which the status records alone do not hold (a time limit, a success the task did not confirm)."""
    written = episode.to_json()
    return [*episode.trace, {"type": "episode", **{key: written[key] for key in _ENDED}}]
