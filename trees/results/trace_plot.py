"""`pegbt report TRACE --out FILE.png`: force, torque and insertion depth against time with the
stages of a run shaded (the plots of 004 Fig. 9-11, 001's likewise), and beside them the tip's
path in the x-y plane, where the searches of 003 and 001 show their spirals and sweeps. Works on
any tree's trace: the stages shaded are the root's children unless a glob names other nodes.
The title says which episode it is and how it ended (tree, cell, seed, status, reason)."""

from __future__ import annotations

import json
import sys
import textwrap
from collections import Counter
from dataclasses import dataclass, field
from fnmatch import fnmatchcase
from pathlib import Path
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import write_with
from pegbt.trees.results.results_schema import loads, trace_record_problem
from pegbt.trees.results.trace_file import trace_text

EPISODE_RECORDS = ("status", "sample", "hole", "episode")  # the records that belong to one episode


@dataclass(frozen=True)
class Span:
    path: str
    start: float
    end: float
    status: str
    visit: int = 1  # the how-many-th activation of its node this is (a retry is the 2nd, ...)


@dataclass
class TraceEpisode:
    """What a trace holds of one episode: the run's header (`tree`, `cell`), its status records,
    samples and hole records, and the `episode` record `pegbt run` writes as it ends (status, reason; None in
    a trace without one)."""

    seed: int | None
    header: dict[str, Any] = field(default_factory=dict)
    statuses: list[dict[str, Any]] = field(default_factory=list)
    samples: list[dict[str, Any]] = field(default_factory=list)
    holes: list[dict[str, Any]] = field(default_factory=list)  # where the true and the perceived hole were
    verdict: dict[str, Any] | None = None

    def outcome(self) -> tuple[str, str]:
        """(status, reason): the episode record's, else the root's last status and the last
        reason a node gave (the tree's word; the task's verdict needs the episode record)."""
        if self.verdict is not None:
            return self.verdict["status"], self.verdict["reason"]
        root_depth = min((_depth(r["path"]) for r in self.statuses), default=0)
        ends = [r for r in self.statuses if _depth(r["path"]) == root_depth and r["new"] != "RUNNING"]
        reasons = [r["reason"] for r in self.statuses if r.get("reason")]
        return (f"tree {ends[-1]['new']}" if ends else "unfinished"), (reasons[-1] if reasons else "")


def read_episode(trace: str | Path, seed: int | None = None, point: int | None = None) -> TraceEpisode:
    """One episode of a trace, in either form (pegbt.trees.results.trace_file): the first in the file
    unless `seed`; in a sweep's trace, whose seeds repeat, that of combination `point`, its
    place in the grid. A last line cut off
    mid-write (the run was killed) is dropped with a warning: the complete episodes before it
    still plot."""
    text = trace_text(trace)
    episode = TraceEpisode(seed)
    lines = text.splitlines()
    for number, line in enumerate(lines, 1):
        try:
            record = loads(line)
        except ValueError as exc:
            if number == len(lines) and not text.endswith("\n"):
                print(f"warning: {trace}:{number}: the last line is cut off; left out", file=sys.stderr)
                break
            column = exc.colno if isinstance(exc, json.JSONDecodeError) else 1
            message = exc.msg if isinstance(exc, json.JSONDecodeError) else str(exc)
            raise InputError([Diagnostic(str(trace), number, column, f"not a trace record: {message}")]) from None
        kind = record.get("type") if isinstance(record, dict) else None
        if kind in EPISODE_RECORDS:
            if episode.seed is None:
                episode.seed = record.get("seed")
            if record.get("seed") != episode.seed or (point is not None and record.get("point") != point):
                continue  # another episode's: not used, so not checked (a large trace plots at once)
        problem = trace_record_problem(record)
        if problem:
            raise InputError([Diagnostic(str(trace), number, 1, f"not a trace record: {problem}")])
        if kind == "run":
            episode.header = record
            _check_point(str(trace), record.get("grid"), point)
            continue
        if kind == "episode":
            episode.verdict = record
        elif kind in EPISODE_RECORDS:
            {"status": episode.statuses, "sample": episode.samples, "hole": episode.holes}[kind].append(record)
    return episode


def _check_point(trace: str, grid: dict[str, list[Any]] | None, point: int | None) -> None:
    """A sweep's trace holds each seed once per combination: its episode needs `--point`, one in
    the grid (a trace of one run takes none)."""
    from pegbt.trees.runs.grid import Grid

    if not grid:
        if point is not None:
            raise InputError([Diagnostic(trace, 1, 1, "--point: not a sweep's trace (its header has no grid)")])
        return
    size = len(Grid(grid))
    if point is None or point >= size:
        given = "" if point is None else f" (got {point})"
        message = f"a sweep's trace: --point 0 to {size - 1} names the combination{given}"
        raise InputError([Diagnostic(trace, 1, 1, message)])


def read_trace(trace: str | Path, seed: int | None = None) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Status records and samples of one episode (see `read_episode`)."""
    episode = read_episode(trace, seed)
    return episode.statuses, episode.samples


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
    visits: Counter[str] = Counter()
    for record in statuses:
        path = record["path"]
        if not wanted(path):
            continue
        if record["new"] == "RUNNING" and path not in open_at:
            open_at[path] = record["t"]
            visits[path] += 1
        elif record["new"] != "RUNNING" and path in open_at:
            spans.append(Span(path, open_at.pop(path), record["t"], record["new"], visits[path]))
    end = max((r["t"] for r in statuses), default=0.0)
    spans += [Span(p, t, end, "RUNNING", visits[p]) for p, t in open_at.items()]
    return sorted(spans, key=lambda s: s.start)


def span_labels(spans: list[Span]) -> list[str]:
    """Each span's node name, numbered (`Insert #2`) where its node ran more than once, so that
    a retry reads as one."""
    repeated = {s.path for s in spans if s.visit > 1}
    return [_name(s.path) + (f" #{s.visit}" if s.path in repeated else "") for s in spans]


def _name(path: str) -> str:
    return path.rsplit("/", 1)[-1]


def _check_glob(episode: TraceEpisode, glob: str, trace: str | Path) -> None:
    """A `--stages` glob that names no node of the episode is a mistake (a path from another
    tree, a missing `*/`), not an empty plot: say so, with some of the paths there are."""
    paths = list(dict.fromkeys(r["path"] for r in episode.statuses if "@" not in r["path"]))
    if any(fnmatchcase(path, glob) for path in paths):
        return
    shown = ", ".join(paths[:6]) + (", ..." if len(paths) > 6 else "")
    message = (
        f"--stages '{glob}' matches no node of episode seed {episode.seed}; its nodes: {shown} "
        "(`pegbt show TREE --paths` lists every path)"
    )
    raise InputError([Diagnostic(str(trace), 0, 0, message)])


def _title(episode: TraceEpisode, trace: str | Path) -> str:
    status, reason = episode.outcome()
    tree = episode.header.get("tree") or Path(trace).name
    cell = episode.header.get("cell", "?")
    line = f"{Path(str(tree)).name} on {cell}, seed {episode.seed}: {status}"
    return "\n".join([line, *textwrap.wrap(reason, 110)])


def plot_trace(
    trace: str | Path, out: str | Path, seed: int | None = None, stages: str | None = None, point: int | None = None
) -> Path:
    """Write the report of one episode of `trace` to `out` (its extension gives the format)."""
    import matplotlib.pyplot as plt

    fig = report_figure(trace, seed, stages, point)
    try:
        return write_with(out, lambda temporary: fig.savefig(temporary, dpi=110))
    finally:
        plt.close(fig)


def report_figure(
    trace: str | Path, seed: int | None = None, stages: str | None = None, point: int | None = None
) -> Any:
    """The report's matplotlib figure: three time panels (force, torque, depth), the stages
    shaded, and the tip's x-y path when the samples have tcp positions."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    episode = read_episode(trace, seed, point)
    samples = episode.samples
    if not samples:
        raise InputError(
            [Diagnostic(str(trace), 0, 0, "no sensor samples for this episode (a trace of a cell with sensors)")]
        )
    if stages is not None:
        _check_glob(episode, stages, trace)
    t = np.array([s["t"] for s in samples])
    wrench = np.array([s["wrench"] for s in samples])
    depth = np.array([s["depth"] for s in samples]) * 1e3
    spans = stage_spans(episode.statuses, stages)
    stage_labels = span_labels(spans)
    names = list(dict.fromkeys(_name(s.path) for s in spans))
    colours = {n: plt.cm.tab10(i % 10) for i, n in enumerate(names)}
    # a stage shorter than this is drawn as a line: a span of no width would not show at all
    thin = 2e-3 * max(float(t[-1] - t[0]), 1e-9)
    tcp = np.array([s["tcp"] for s in samples]) * 1e3 if all("tcp" in s for s in samples) else None

    fig = plt.figure(figsize=(13 if tcp is not None else 9, 7.4))
    grid = fig.add_gridspec(3, 2 if tcp is not None else 1, width_ratios=[2.2, 1] if tcp is not None else None)
    axes = [fig.add_subplot(grid[0, 0])]
    axes += [fig.add_subplot(grid[i, 0], sharex=axes[0]) for i in (1, 2)]
    rows = [
        (wrench[:, :3], ["$F_x$", "$F_y$", "$F_z$"], "force (N)"),
        (wrench[:, 3:], ["$T_x$", "$T_y$", "$T_z$"], "torque (N m)"),
        (depth[:, None], ["depth"], "insertion depth (mm)"),
    ]
    for ax, (values, labels, ylabel) in zip(axes, rows, strict=True):
        for span in spans:
            colour = colours[_name(span.path)]
            if span.end - span.start < thin:
                ax.axvline(span.start, color=colour, lw=1.2, alpha=0.8)
            else:  # a retry hatched, so that it stands apart from the visit before it
                hatch = "//" if span.visit > 1 else None
                ax.axvspan(span.start, span.end, facecolor=colour, alpha=0.15, lw=0, hatch=hatch, edgecolor=colour)
            if span.visit > 1:
                ax.axvline(span.start, color=colour, lw=0.8, ls="--")
        for k, label in enumerate(labels):
            ax.plot(t, values[:, k], lw=0.9, label=label)
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper left", fontsize=8, ncol=3)
        ax.grid(alpha=0.3)
    for ax in axes[:2]:
        ax.tick_params(labelbottom=False)
    # few stages: each named above its span; many (a deep glob, retries): the names in a legend
    # and above the spans only a retry's number
    legend = len(spans) > NAMED_SPANS
    if legend:
        from matplotlib.patches import Patch

        handles = [Patch(facecolor=colours[n], alpha=0.4, label=n) for n in names]
        signals = axes[0].get_legend()  # a second legend replaces the first unless kept as an artist
        if signals is not None:
            axes[0].add_artist(signals)
        axes[0].legend(
            handles=handles,
            loc="lower center",
            bbox_to_anchor=(0.5, 1.0 + LABEL_ROW * 1.5),
            ncol=min(len(names), 6),
            fontsize=7,
            frameon=False,
        )
    heights = label_rows([(span.start + span.end) / 2 for span in spans], float(t[-1] - t[0]))
    for span, label, row in zip(spans, stage_labels, heights, strict=True):
        if legend and span.visit == 1:
            continue
        axes[0].text(
            (span.start + span.end) / 2,
            1.02 + LABEL_ROW * row * (not legend),
            f"#{span.visit}" if legend else label,
            transform=axes[0].get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=7,
            rotation=0 if legend else 30,
            color=colours[_name(span.path)],
        )
    axes[-1].set_xlabel("simulation time (s)")
    if tcp is not None:
        _tip_path(fig.add_subplot(grid[:, 1]), t, tcp, spans, colours, episode.holes)
    fig.suptitle(_title(episode, trace), y=0.995, fontsize=10)
    fig.tight_layout()
    return fig


NAMED_SPANS = 12  # stages named above their spans; more go in a legend
LABEL_ROW = 0.09  # axes heights between two rows of stage labels
LABEL_GAP = 0.06  # of the time axis: labels closer than this go on different rows
LABEL_ROWS = 3


def label_rows(centres: list[float], duration: float) -> list[int]:
    """A row for each stage label, so that labels of stages close in time (a node and its
    child starting together, short retries) do not print over each other: the lowest row
    whose last label is far enough to the left, cycling when all are taken."""
    last: list[float | None] = [None] * LABEL_ROWS
    rows = []
    for index, x in enumerate(centres):
        free = [r for r, seen in enumerate(last) if seen is None or x - seen >= LABEL_GAP * duration]
        row = free[0] if free else index % LABEL_ROWS
        last[row] = x
        rows.append(row)
    return rows


RETRY_STYLES = ("-", "--", ":", "-.")  # a node's first activation solid, its retries after it


def _tip_path(
    ax: Any, t: Any, tcp: Any, spans: list[Span], colours: dict[str, Any], holes: list[dict[str, Any]]
) -> None:
    """The tip's x-y path (world, mm), in each stage's colour, a retry's in a line style of its
    own and numbered where it begins: a search's spiral or sweeps, and where it was aimed (the
    perceived hole) against where the hole was (the true one)."""
    import numpy as np

    ax.plot(tcp[:, 0], tcp[:, 1], color="0.75", lw=0.8, zorder=1)
    for span in spans:
        inside = (t >= span.start) & (t <= span.end)
        if inside.any():
            colour = colours[_name(span.path)]
            style = RETRY_STYLES[(span.visit - 1) % len(RETRY_STYLES)]
            ax.plot(tcp[inside, 0], tcp[inside, 1], color=colour, lw=1.1, ls=style, zorder=2)
            if span.visit > 1:
                first = np.flatnonzero(inside)[0]
                ax.annotate(
                    f"#{span.visit}",
                    tcp[first, :2],
                    fontsize=7,
                    color=colour,
                    xytext=(3, 3),
                    textcoords="offset points",
                )
    ax.plot(*tcp[0, :2], "o", color="black", ms=5, label="start", zorder=3)
    ax.plot(*tcp[-1, :2], "x", color="black", ms=7, label="end", zorder=3)
    _holes(ax, holes)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("tip x (mm, world)")
    ax.set_ylabel("tip y (mm, world)")
    ax.set_title("tip path, x-y", fontsize=9)
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)


HOLE_MARKS = {"true": ("true hole", "#1a9850", "P"), "perceived": ("perceived hole", "#d73027", "X")}


def _holes(ax: Any, holes: list[dict[str, Any]]) -> None:
    """The true and the perceived hole (as `pegbt cell render` colours them), where the episode
    ended; a line behind a mark is the way it moved (a compliant plate pushed, a new look)."""
    import numpy as np

    ends: dict[str, Any] = {}
    for key, (label, colour, marker) in HOLE_MARKS.items():
        track = np.array([record[key] for record in holes if key in record]) * 1e3
        if not len(track):
            continue
        if len(track) > 1:
            ax.plot(track[:, 0], track[:, 1], color=colour, lw=0.8, alpha=0.6, zorder=3)
        ends[key] = track[-1]
        ax.plot(*track[-1, :2], marker, color=colour, ms=9, mec="white", mew=0.8, label=label, zorder=4)
    if len(ends) == 2:
        off = float(np.linalg.norm(ends["perceived"][:2] - ends["true"][:2]))
        ax.plot([], [], " ", label=f"perceived {off:.2f} mm off")
