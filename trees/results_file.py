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
import os
import sys
from collections.abc import Sequence
from dataclasses import asdict, fields
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any, TextIO

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.trees.batch import RunRequest, episode_order, grid_points, point_key
from pegbt.trees.result import BatchResult, EpisodeResult
from pegbt.trees.sources import cell_file, sha256


def partial_path(out: str | Path) -> Path:
    return Path(f"{out}.partial.jsonl")


def _versions() -> dict[str, str]:
    """pegbt and mujoco from their metadata (importing nothing); torch only when the run already
    imported it, since importing it for this would cost seconds."""
    found: dict[str, str] = {}
    for name in ("pegbt", "mujoco"):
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
) -> dict[str, Any]:
    """What `--replay` needs to run the batch again, and `--resume` to refuse another one: the
    request, the tree and cell files with the sha256 of their content, seeds, versions, command;
    a sweep's `grid` (`{path: [values]}`, `episodes` per combination). The backend and the trace
    file are a record only (a batch may resume elsewhere): `pegbt report` finds the trace there."""
    cell = cell_file(cell_ref)
    return {
        "request": asdict(request) | {"trace": False},
        "tree": {"path": str(Path(request.tree_file).resolve()), "sha256": sha256(request.tree_file)},
        "cell": {
            "ref": cell_ref or "clock",
            "path": str(cell.resolve()) if cell else None,
            "sha256": sha256(cell) if cell else None,
        },
        "seed": seed,
        "episodes": episodes,
        "workers": workers,
        "backend": backend or {"name": "local"},
        **({"grid": grid} if grid else {}),
        "trace": str(Path(trace).resolve()) if trace else None,
        "versions": _versions(),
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
    for what in ("tree", "cell"):
        path, digest = config[what].get("path"), config[what].get("sha256")
        if path is None:
            continue
        try:
            now = sha256(path)
        except OSError as exc:
            problems.append(Diagnostic(path, 0, 0, f"the {what} file of the results: {exc.strerror}"))
            continue
        if now != digest:
            problems.append(Diagnostic(path, 0, 0, f"the {what} file changed since the results were written"))
    if problems:
        raise InputError(problems)
    return request


def load_results(out: str | Path) -> tuple[dict[str, Any], list[EpisodeResult]]:
    """The configuration and the finished episodes of a results file: its partial file when a
    batch broke off (a superset of OUT, see `ResultsWriter`), else OUT. A truncated last line of
    the partial file (the crash came mid-write) is dropped; episodes are unique by seed (and a
    sweep's combination), sorted as the batch ran them."""
    partial = partial_path(out)
    source = partial if partial.exists() else Path(out)
    try:
        text = source.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError([Diagnostic(str(source), 0, 0, f"cannot read the results: {_why(exc)}")]) from None
    try:
        if source == partial:
            lines = text.splitlines()
            if lines and not text.endswith("\n"):
                lines.pop()  # cut off mid-write
            records = [json.loads(line) for line in lines]
            config = next(r["config"] for r in records if r.get("type") == "config")
            raw = [r["episode"] for r in records if r.get("type") == "episode"]
        else:
            data = json.loads(text)
            config, raw = data["config"], data["episodes"]
        episodes = {(point_key(e.grid), e.seed): e for e in map(EpisodeResult.from_json, raw)}
        if not isinstance(config["tree"]["path"], str) or not isinstance(config["request"], dict):
            raise TypeError("the config names no tree file or request")
        points = grid_points(config.get("grid") or {})
    except (ValueError, KeyError, TypeError, AttributeError, StopIteration) as exc:
        message = f"not a results file of `pegbt run --json` with its config: {type(exc).__name__}: {exc}"
        raise InputError([Diagnostic(str(source), 0, 0, message)]) from None
    return config, sorted(episodes.values(), key=episode_order(points))


def _why(exc: Exception) -> str:
    return exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)


def _write_atomically(path: Path, text: str) -> None:
    """Write through a temporary file beside `path` and `os.replace`: a reader or a crash sees
    the old file or the new one, never half of one."""
    temporary = path.with_name(f".{path.name}.tmp")
    with open(temporary, "w", encoding="utf-8") as file:
        file.write(text)
        file.flush()
        os.fsync(file.fileno())
    os.replace(temporary, path)


class ResultsWriter:
    """Streams the episodes of a batch to `OUT.partial.jsonl` as they finish and writes OUT
    when it ends. `previous` are the episodes a `--resume` starts from: they go into the partial
    file first, so that it alone always holds everything finished."""

    def __init__(self, out: str | Path, config: dict[str, Any], previous: Sequence[EpisodeResult] = ()) -> None:
        self.out, self.partial = Path(out), partial_path(out)
        try:
            self.out.parent.mkdir(parents=True, exist_ok=True)
            lines = [json.dumps({"type": "config", "config": config}, default=str)]
            lines += [json.dumps({"type": "episode", "episode": e.to_json()}) for e in previous]
            _write_atomically(self.partial, "".join(line + "\n" for line in lines))
            self.file: TextIO = open(self.partial, "a", encoding="utf-8")  # noqa: SIM115 - closed by finish()
        except OSError as exc:
            raise InputError([Diagnostic(str(self.partial), 0, 0, f"cannot write: {_why(exc)}")]) from None

    def add(self, episode: EpisodeResult) -> None:
        self.file.write(json.dumps({"type": "episode", "episode": episode.to_json()}) + "\n")
        self.file.flush()
        os.fsync(self.file.fileno())

    def finish(self, batch: BatchResult) -> None:
        """Write OUT whole, then drop the partial file, which OUT now supersedes."""
        self.file.close()
        try:
            _write_atomically(self.out, json.dumps(batch.to_json(), indent=2, default=str) + "\n")
        except OSError as exc:
            raise InputError(
                [Diagnostic(str(self.out), 0, 0, f"cannot write: {_why(exc)}; the episodes are in {self.partial}")]
            ) from None
        self.partial.unlink(missing_ok=True)
