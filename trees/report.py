"""`pegbt report TRACE --out FILE.png`: force, torque and insertion depth against time with the
stages of a run shaded (the plots of 004 Fig. 9-11, 001's likewise). Works on any tree's trace:
the stages shaded are the root's children unless a glob names other nodes."""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from fnmatch import fnmatchcase
from pathlib import Path
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError


@dataclass(frozen=True)
class Span:
    path: str
    start: float
    end: float
    status: str


def _record_problem(record: Any) -> str:
    """What makes a trace record unplottable ('' when nothing): checked here so that a trace
    from elsewhere is a message, not a TypeError deep in numpy or matplotlib."""
    if not isinstance(record, dict):
        return "a record is a JSON object"
    kind = record.get("type")
    if kind not in ("status", "sample"):
        return ""
    if not isinstance(record.get("t"), int | float) or isinstance(record.get("t"), bool):
        return "'t' is a number (seconds)"
    if kind == "status":
        if not all(isinstance(record.get(key), str) for key in ("path", "new")):
            return "'path' and 'new' of a status record are strings"
        return ""
    wrench = record.get("wrench")
    if not isinstance(wrench, list) or len(wrench) != 6 or not all(isinstance(v, int | float) for v in wrench):
        return "'wrench' of a sample is a list of 6 numbers"
    if not isinstance(record.get("depth"), int | float):
        return "'depth' of a sample is a number"
    return ""


def read_trace(trace: str | Path, seed: int | None = None) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Status records and samples of one episode (the first in the file unless `seed`). A last
    line cut off mid-write (the run was killed) is dropped with a warning: the complete episodes
    before it still plot."""
    statuses, samples = [], []
    try:
        text = Path(trace).read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError([Diagnostic(str(trace), 0, 0, f"cannot read the trace: {exc.strerror}")]) from None
    except UnicodeDecodeError as exc:
        message = f"not a trace (JSON Lines): binary content at byte {exc.start}"
        raise InputError([Diagnostic(str(trace), 0, 0, message)]) from None
    lines = text.splitlines()
    for number, line in enumerate(lines, 1):
        try:
            record = json.loads(line)
        except json.JSONDecodeError as exc:
            if number == len(lines) and not text.endswith("\n"):
                print(f"warning: {trace}:{number}: the last line is cut off; left out", file=sys.stderr)
                break
            raise InputError([Diagnostic(str(trace), number, exc.colno, f"not a trace record: {exc.msg}")]) from None
        problem = _record_problem(record)
        if problem:
            raise InputError([Diagnostic(str(trace), number, 1, f"not a trace record: {problem}")])
        if record.get("type") not in ("status", "sample"):
            continue  # the run header
        if seed is None:
            seed = record.get("seed")
        if record.get("seed") != seed:
            continue
        (statuses if record.get("type") == "status" else samples).append(record)
    return statuses, samples


def _depth(path: str) -> int:
    return path.strip("/").count("/")


def stage_spans(statuses: list[dict[str, Any]], glob: str | None = None) -> list[Span]:
    """Each activation (RUNNING until it stops) of the nodes matching `glob`, or of the root's
    children when no glob is given."""
    root_depth = min((_depth(r["path"]) for r in statuses), default=0)

    def wanted(path: str) -> bool:
        if glob is not None:
            return fnmatchcase(path, glob) and "@guard" not in path
        return _depth(path) == root_depth + 1 and "@guard" not in path

    spans, open_at = [], {}
    for record in statuses:
        path = record["path"]
        if not wanted(path):
            continue
        if record["new"] == "RUNNING" and path not in open_at:
            open_at[path] = record["t"]
        elif record["new"] != "RUNNING" and path in open_at:
            spans.append(Span(path, open_at.pop(path), record["t"], record["new"]))
    end = max((r["t"] for r in statuses), default=0.0)
    spans += [Span(p, t, end, "RUNNING") for p, t in open_at.items()]
    return sorted(spans, key=lambda s: s.start)


def plot_trace(trace: str | Path, out: str | Path, seed: int | None = None, stages: str | None = None) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    statuses, samples = read_trace(trace, seed)
    if not samples:
        raise InputError(
            [Diagnostic(str(trace), 0, 0, "no sensor samples for this episode (a trace of a cell with sensors)")]
        )
    t = np.array([s["t"] for s in samples])
    wrench = np.array([s["wrench"] for s in samples])
    depth = np.array([s["depth"] for s in samples]) * 1e3
    spans = stage_spans(statuses, stages)
    names = list(dict.fromkeys(s.path.rsplit("/", 1)[-1] for s in spans))
    colours = {n: plt.cm.tab10(i % 10) for i, n in enumerate(names)}

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    rows = [
        (wrench[:, :3], ["$F_x$", "$F_y$", "$F_z$"], "force (N)"),
        (wrench[:, 3:], ["$T_x$", "$T_y$", "$T_z$"], "torque (N m)"),
        (depth[:, None], ["depth"], "insertion depth (mm)"),
    ]
    for ax, (values, labels, ylabel) in zip(axes, rows, strict=True):
        for span in spans:
            name = span.path.rsplit("/", 1)[-1]
            ax.axvspan(span.start, span.end, color=colours[name], alpha=0.15, lw=0)
        for k, label in enumerate(labels):
            ax.plot(t, values[:, k], lw=0.9, label=label)
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper left", fontsize=8, ncol=3)
        ax.grid(alpha=0.3)
    for span in spans:
        name = span.path.rsplit("/", 1)[-1]
        axes[0].text(
            (span.start + span.end) / 2,
            1.02,
            name,
            transform=axes[0].get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=7,
            rotation=30,
            color=colours[name],
        )
    axes[-1].set_xlabel("simulation time (s)")
    episode = samples[0].get("seed")
    fig.suptitle(f"{Path(trace).name}, episode seed {episode}", y=0.995, fontsize=10)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
