"""`pegbt report RESULTS.json --out report.html` (or `.md`): a batch's results file as one page
that opens offline: the configuration, success with its Wilson interval, time and peak-force
histograms, the tree with each node's outcomes and mean time (`trees/results/tree_svg.py`), time per
stage and the fallback branches entered (`trees/results/summary.py`), failures grouped by node and reason
(`trees/results/failures.py`), each linked to its node in the tree, for a sweep the success rate over the
swept parameters, and links to plots of single episodes (`trees/results/trace_plot.py`) where the run's trace
holds them.

Figures are PNGs embedded as base64 data and the tree is inline SVG, so the page is one file
that loads nothing else; the episode plots are files
beside it (`report_episodes/`), at most EPISODE_PLOTS of them, failures first. The page is built
as a list of blocks rendered to HTML or Markdown, so both say the same."""

from __future__ import annotations

import base64
import functools
import html
import io
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import MAX_RESULTS_BYTES, unreadable, write_atomically, write_with
from pegbt.trees.results.failures import group_failures
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.results.results_file import load_results, partial_path, results_path
from pegbt.trees.results.summary import PointRow, StageRow, fallback_rows, point_rows, stage_rows, wilson
from pegbt.trees.results.tree_svg import TreeNode, from_paths, from_spec, node_id, render_svg
from pegbt.trees.runs.grid import Grid, point_key

EPISODE_PLOTS = 12  # each costs a pass over the trace and a figure
STAGE_BARS = 15  # nodes in the per-stage figure, the most time first; the table has them all


@dataclass(frozen=True)
class Heading:
    text: str
    anchor: str


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Link:
    text: str
    href: str  # "#anchor" on the page; Markdown, which has no tree to link to, keeps the text


Cell = str | Link


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: Sequence[tuple[Cell, ...]]
    row_ids: tuple[str, ...] = ()  # anchors of the rows, for links to them


@dataclass(frozen=True)
class Figure:
    caption: str
    png: bytes


@dataclass(frozen=True)
class Svg:
    caption: str
    svg: str


@dataclass(frozen=True)
class Links:
    links: list[tuple[str, str]]  # (text, relative path)


Block = Heading | Paragraph | Table | Figure | Svg | Links


def is_results_file(path: str | Path) -> bool:
    """Whether `path` holds a results file of `pegbt run --json` (whole, or its partial file)
    rather than a trace: a trace's first line is a record of its own, never the config."""
    if unreadable(path, MAX_RESULTS_BYTES) is not None:  # a FIFO or a device is never opened
        return False
    try:
        with open(path, encoding="utf-8") as file:
            first = file.readline(4096).strip()
    except (OSError, UnicodeDecodeError):
        return False
    if first == "{":  # OUT is indented JSON
        return True
    try:
        record = json.loads(first)
    except ValueError:
        return False
    return isinstance(record, dict) and record.get("type") == "config"


def write_report(results: str | Path, out: str | Path, trace: str | Path | None = None) -> Path:
    """Write the report of results file `results` to `out` (.html or .md); `trace` is the trace
    to plot episodes from, by default the one the run recorded in its config."""
    source = results_path(results)  # OUT, also when its partial file is named
    config, episodes = load_results(source)
    out = Path(out)
    blocks = _blocks(config, episodes, source, out, trace or config.get("trace"))
    title = f"pegbt report: {Path(config['tree']['path']).name} on {Path(config['cell']['ref']).stem}"
    text = _html(title, blocks) if out.suffix.lower() == ".html" else _markdown(title, blocks)
    return write_atomically(out, text)


def _save_png(fig: Any, path: Path) -> None:
    fig.savefig(path, dpi=90)


def _blocks(
    config: dict[str, Any], episodes: list[EpisodeResult], source: Path, out: Path, trace: str | Path | None
) -> list[Block]:
    grid = config.get("grid") or {}
    expected = config["episodes"] * max(1, len(Grid(grid)))
    n, successes = len(episodes), sum(e.success for e in episodes)
    low, high = wilson(successes, n)
    blocks: list[Block] = [Heading("Configuration", "configuration"), _configuration(config, source)]
    if n < expected:
        where = "its partial file: the batch broke off" if partial_path(source).exists() else "an interrupted batch"
        blocks.append(Paragraph(f"{n} of {expected} episodes finished ({where}); `pegbt run --resume` goes on."))
    blocks += [
        Heading("Success", "success"),
        Table(
            ("episodes", "successes", "success rate", "95 % Wilson interval", "mean sim time [s]"),
            [(str(n), str(successes), _rate(successes, n), f"{low:.1%} - {high:.1%}", _mean(episodes))],
        ),
    ]
    points = point_rows(episodes)
    if points:
        blocks += [Heading("Sweep", "sweep"), *_sweep(points, grid)]
    if n:
        blocks += [Heading("Time and force", "histograms"), *_histograms(episodes)]
    stages = stage_rows(episodes)
    groups = group_failures(e.reason for e in episodes if not e.success)
    failure_ids = [f"failure-{k}" for k in range(len(groups))]
    tree, whence = _tree(config, stages)
    drawn = {node.path for node, _ in tree.walk()} if tree is not None else set()
    if tree is not None:
        first_failure: dict[str, str] = {}
        for group, anchor in zip(groups, failure_ids, strict=True):
            first_failure.setdefault(group.node, anchor)
        caption = (
            f"the tree ({whence}); each node's box coloured by the outcome most of its activations had (green "
            "success, red failure, amber halted, blue still running at the end, grey never started), the bar "
            "their shares, then the counts, the mean time per episode that started it and in how many it started"
        )
        blocks += [Heading("Tree", "tree"), Svg(caption, render_svg(tree, {r.path: r for r in stages}, first_failure))]
    if stages:
        blocks += [Heading("Time per stage", "stages"), *_stages(stages)]
    fallbacks = fallback_rows(episodes)
    if fallbacks:
        blocks += [
            Heading("Fallback branches entered", "fallbacks"),
            Table(("branch", "episodes"), [(_node_link(path, drawn), str(count)) for path, count in fallbacks]),
        ]
    blocks.append(Heading("Failures", "failures"))
    blocks.append(
        Table(
            ("node", "reason", "episodes"),
            [(_node_link(g.node, drawn) if g.node else "-", g.reason, str(g.episodes)) for g in groups],
            tuple(failure_ids),
        )
        if groups
        else Paragraph("No episode failed.")
    )
    blocks += [Heading("Episodes", "episodes"), *_episode_plots(episodes, grid, trace, out)]
    return blocks


def _node_link(path: str, drawn: set[str]) -> Cell:
    return Link(path, "#" + node_id(path)) if path in drawn else path


def _tree(config: dict[str, Any], stages: list[StageRow]) -> tuple[TreeNode | None, str]:
    """The tree to draw and where it came from: loaded from its file while that is the one the
    batch ran (so nodes that never started show too), else made of the node paths the results
    hold."""
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.engine.sources import sha256

    path, request = config["tree"]["path"], config["request"]
    try:
        if sha256(path) == config["tree"].get("sha256"):
            spec = load_tree(path, request.get("params"), include_path=request.get("include_path") or ())
            return from_spec(spec.root), f"from {Path(path).name}"
    except InputError:  # moved, or its includes or leaves are gone: the paths will do
        pass
    whence = (
        "from the node paths in the results: the tree file is not the one the batch ran, "
        "so nodes that never started are missing"
    )
    return from_paths([row.path for row in stages]), whence


def _rate(successes: int, n: int) -> str:
    return f"{successes / n:.1%}" if n else "-"


def _mean(episodes: Sequence[EpisodeResult]) -> str:
    return f"{sum(e.sim_time_s for e in episodes) / len(episodes):.3f}" if episodes else "-"


def _configuration(config: dict[str, Any], source: Path) -> Table:
    request, seed, count = config["request"], config["seed"], config["episodes"]
    rows: list[tuple[str, ...]] = [
        ("results", str(source)),
        ("tree", f"{config['tree']['path']} (sha256 {str(config['tree'].get('sha256'))[:12]})"),
        ("cell", config["cell"]["ref"] + (f" ({config['cell']['path']})" if config["cell"].get("path") else "")),
        ("params", _values(request.get("params"))),
        ("cell params", _values(request.get("cell_params"))),
        ("seeds", f"{seed} to {seed + count - 1}" + (" for each combination" if config.get("grid") else "")),
    ]
    if config.get("grid"):
        rows += [(f"grid: {path}", ", ".join(map(str, values))) for path, values in config["grid"].items()]
    backend = config.get("backend") or {"name": "local"}
    rows += [
        ("backend", " ".join(str(v) for v in backend.values()) + f", {config.get('workers', 1)} worker(s)"),
        ("versions", _values(config.get("versions"))),
        ("command", " ".join(map(str, config.get("argv", [])))),
    ]
    return Table(("", ""), rows)


def _values(mapping: Any) -> str:
    return ", ".join(f"{k}={v}" for k, v in mapping.items()) if isinstance(mapping, dict) and mapping else "-"


def _png(fig: Any) -> bytes:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    plt.close(fig)
    return buffer.getvalue()


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")  # no display: the page is made headless
    import matplotlib.pyplot as plt

    return plt


def _sweep(points: list[PointRow], grid: dict[str, list[Any]]) -> list[Block]:
    """The table of combinations and a figure: the success rate with its interval against the
    one swept parameter, a heat map over two, bars over the combinations for more."""
    plt = _pyplot()
    paths = list(points[0].point)
    rows = []
    for row in points:
        low, high = wilson(row.successes, row.episodes)
        rate = _rate(row.successes, row.episodes)
        values = tuple(str(v) for v in row.point.values())
        rows.append((*values, str(row.episodes), rate, f"{low:.1%} - {high:.1%}", f"{row.mean_sim_time_s:.3f}"))
    table = Table((*paths, "episodes", "success rate", "95 % Wilson interval", "mean sim time [s]"), rows)
    found = {point_key(row.point): row for row in points}
    if len(paths) == 2:
        first, second = (grid.get(path) or [] for path in paths)
        rates = [[found.get(point_key({paths[0]: a, paths[1]: b})) for b in second] for a in first]
        fig, ax = plt.subplots(figsize=(1.6 + 1.3 * len(second), 1.4 + 0.8 * len(first)))
        image = ax.imshow(
            [[r.rate if r else float("nan") for r in line] for line in rates], vmin=0, vmax=1, cmap="viridis"
        )
        for i, line in enumerate(rates):
            for j, r in enumerate(line):
                label = f"{r.rate:.0%}\n{r.successes}/{r.episodes}" if r else "-"
                ax.text(
                    j, i, label, ha="center", va="center", fontsize=8, color="white" if r and r.rate < 0.6 else "black"
                )
        ax.set_xticks(range(len(second)), [str(v) for v in second])
        ax.set_yticks(range(len(first)), [str(v) for v in first])
        ax.set_xlabel(paths[1])
        ax.set_ylabel(paths[0])
        fig.colorbar(image, ax=ax, label="success rate")
        caption = f"success rate over {paths[0]} and {paths[1]}"
    else:
        labels = [", ".join(str(v) for v in row.point.values()) for row in points]
        intervals = [wilson(row.successes, row.episodes) for row in points]
        errors = [[row.rate - lo for row, (lo, _) in zip(points, intervals, strict=True)]]
        errors.append([hi - row.rate for row, (_, hi) in zip(points, intervals, strict=True)])
        fig, ax = plt.subplots(figsize=(max(5.0, 0.6 * len(points) + 2), 3.6))
        ax.errorbar(range(len(points)), [row.rate for row in points], yerr=errors, fmt="o-", capsize=4)
        ax.set_xticks(
            range(len(points)), labels, rotation=30 if len(paths) > 1 else 0, ha="right" if len(paths) > 1 else "center"
        )
        ax.set_xlabel(", ".join(paths))
        ax.set_ylim(-0.02, 1.02)
        ax.set_ylabel("success rate (95 % Wilson interval)")
        ax.grid(alpha=0.3)
        caption = f"success rate over {', '.join(paths)}"
    fig.tight_layout()
    return [table, Figure(caption, _png(fig))]


def _histograms(episodes: list[EpisodeResult]) -> list[Block]:
    return [Figure("time per episode and peak wrist force", _png(histogram_figure(episodes)))]


def histogram_figure(episodes: list[EpisodeResult]) -> Any:
    """Episodes over simulation time (successes and failures stacked) and over peak force."""
    plt = _pyplot()
    from matplotlib.ticker import MaxNLocator

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.4))
    ok = [e.sim_time_s for e in episodes if e.success]
    bad = [e.sim_time_s for e in episodes if not e.success]
    axes[0].hist([ok, bad], bins=20, stacked=True, label=["success", "failure"], color=["tab:green", "tab:red"])
    axes[0].set_xlabel("simulation time (s)")
    axes[0].set_ylabel("episodes")
    axes[0].legend(fontsize=8)
    forces = [e.peak_force_n for e in episodes if e.peak_force_n is not None]
    if forces:
        axes[1].hist(forces, bins=20, color="tab:blue")
        axes[1].set_xlabel("peak wrist force (N)")
        axes[1].set_ylabel("episodes")
    else:
        axes[1].text(0.5, 0.5, "no wrist force recorded\n(a cell without a wrist sensor)", ha="center", va="center")
        axes[1].set_axis_off()
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # episodes are counted, never 0.25
    fig.tight_layout()
    return fig


def _stages(stages: list[Any]) -> list[Block]:
    plt = _pyplot()
    table = Table(
        ("node", "episodes", "mean time [s]", "outcomes"),
        [(row.path, str(row.episodes), f"{row.mean_s:.3f}", row.outcome_text()) for row in stages],
    )
    shown = sorted(stages, key=lambda row: row.mean_s * row.episodes, reverse=True)[:STAGE_BARS][::-1]
    fig, ax = plt.subplots(figsize=(9, 0.9 + 0.32 * len(shown)))
    labels = short_names([row.path for row in stages])
    ax.barh([labels[row.path] for row in shown], [row.mean_s for row in shown], color="tab:purple")
    ax.set_xlabel("mean time per episode that started the node (s, simulation)")
    ax.tick_params(axis="y", labelsize=8)
    ax.grid(alpha=0.3, axis="x")
    fig.tight_layout()
    return [Figure(f"time per stage (the {len(shown)} nodes with the most time)", _png(fig)), table]


def short_names(paths: Sequence[str]) -> dict[str, str]:
    """Each node path by its shortest tail that no other path ends with (`S3_Align`, or
    `align/S3_Align` beside `/other/S3_Align`): the names a figure's axis has room for."""

    def tail(path: str, parts: int) -> str:
        return "/".join(path.split("/")[-parts:])

    names = {}
    for path in paths:
        parts = 1
        while parts < path.count("/") and any(o != path and tail(o, parts) == tail(path, parts) for o in paths):
            parts += 1
        names[path] = tail(path, parts)
    return names


def _episode_plots(
    episodes: list[EpisodeResult], grid: dict[str, list[Any]], trace: str | Path | None, out: Path
) -> list[Block]:
    """Plots of single episodes from the trace, as files beside the page, linked from it."""
    from pegbt.trees.results.trace_plot import report_figure

    if not trace:
        return [Paragraph("No trace: `pegbt run --trace FILE` records one, for plots of single episodes.")]
    if not Path(trace).is_file():
        return [Paragraph(f"The trace {trace} is not there: no plots of single episodes.")]
    points = Grid(grid)
    chosen = sorted(episodes, key=lambda e: e.success)[:EPISODE_PLOTS]  # failures first: stable, so in seed order
    folder = out.with_name(f"{out.stem}_episodes")
    links, missing = [], 0
    for episode in chosen:
        point = points.place(episode.grid) if episode.grid else None
        try:
            fig = report_figure(trace, episode.seed, point=point)
        except InputError:  # not in the trace, or no samples there (the clock cell has no sensors)
            missing += 1
            continue
        if folder.exists() and not folder.is_dir():
            _pyplot().close(fig)
            message = f"the plots go in {folder}, which is a file: --out elsewhere, or move it"
            raise InputError([Diagnostic(str(out), 0, 0, message)])
        name = f"seed-{episode.seed}" + (f"-point-{point}" if point is not None else "") + ".png"
        try:
            write_with(folder / name, functools.partial(_save_png, fig))
        finally:
            _pyplot().close(fig)
        where = f" ({', '.join(f'{k}={v}' for k, v in episode.grid.items())})" if episode.grid else ""
        links.append(
            (f"seed {episode.seed}{where}: {episode.status} {episode.reason}".strip(), f"{folder.name}/{name}")
        )
    blocks: list[Block] = [Paragraph(f"From the trace {trace}; at most {EPISODE_PLOTS}, failures first.")]
    if links:
        blocks.append(Links(links))
    if missing:
        blocks.append(Paragraph(f"{missing} episode(s) have no sensor samples in the trace and no plot."))
    return blocks


def _data_uri(png: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


STYLE = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;
font-size:0.9em;vertical-align:top}th{background:#f3f3f3}figure{margin:1em 0}img{max-width:100%}
figcaption{font-size:0.85em;color:#555}nav a{margin-right:1em}
figure.tree{overflow-x:auto}svg.tree text{font:12px ui-monospace,Menlo,Consolas,monospace;fill:#222}
svg.tree text.stats{fill:#444}svg.tree a text{fill:#b2182b;text-decoration:underline}
svg.tree g:target rect.box{stroke:#000;stroke-width:3}tr:target{background:#fff3c4}"""


def _html(title: str, blocks: list[Block]) -> str:
    e = html.escape
    nav = " ".join(f'<a href="#{b.anchor}">{e(b.text)}</a>' for b in blocks if isinstance(b, Heading))
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{e(title)}</title><style>{STYLE}</style></head><body>",
        f"<h1>{e(title)}</h1><nav>{nav}</nav>",
    ]
    for block in blocks:
        if isinstance(block, Heading):
            parts.append(f'<h2 id="{block.anchor}">{e(block.text)}</h2>')
        elif isinstance(block, Paragraph):
            parts.append(f"<p>{e(block.text)}</p>")
        elif isinstance(block, Table):
            head = "".join(f"<th>{e(h)}</th>" for h in block.header) if any(block.header) else ""
            ids = block.row_ids or ("",) * len(block.rows)
            rows = "".join(
                (f'<tr id="{e(anchor)}">' if anchor else "<tr>")
                + "".join(f"<td>{_html_cell(c)}</td>" for c in row)
                + "</tr>"
                for row, anchor in zip(block.rows, ids, strict=True)
            )
            parts.append(f"<table>{f'<tr>{head}</tr>' if head else ''}{rows}</table>")
        elif isinstance(block, Svg):
            parts.append(f'<figure class="tree">{block.svg}<figcaption>{e(block.caption)}</figcaption></figure>')
        elif isinstance(block, Figure):
            parts.append(
                f'<figure><img src="{_data_uri(block.png)}" alt="{e(block.caption)}">'
                f"<figcaption>{e(block.caption)}</figcaption></figure>"
            )
        else:
            items = "".join(f'<li><a href="{e(href)}">{e(text)}</a></li>' for text, href in block.links)
            parts.append(f"<ul>{items}</ul>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def _html_cell(cell: Cell) -> str:
    if isinstance(cell, Link):
        return f'<a href="{html.escape(cell.href)}">{html.escape(cell.text)}</a>'
    return html.escape(cell)


def _cell(cell: Cell) -> str:
    text = cell.text if isinstance(cell, Link) else cell
    return text.replace("|", "\\|").replace("\n", " ")


def _markdown(title: str, blocks: list[Block]) -> str:
    parts = [f"# {title}"]
    for block in blocks:
        if isinstance(block, Heading):
            parts.append(f"## {block.text}")
        elif isinstance(block, Paragraph):
            parts.append(block.text)
        elif isinstance(block, Table):
            header = [_cell(h) or " " for h in block.header]
            lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
            lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in block.rows]
            parts.append("\n".join(lines))
        elif isinstance(block, Figure):
            parts.append(f"![{block.caption}]({_data_uri(block.png)})\n\n*{block.caption}*")
        elif isinstance(block, Svg):  # a picture: Markdown viewers do not all show inline SVG
            uri = "data:image/svg+xml;base64," + base64.b64encode(block.svg.encode("utf-8")).decode("ascii")
            parts.append(f"![{block.caption}]({uri})\n\n*{block.caption}*")
        else:
            parts.append("\n".join(f"- [{_cell(text)}]({href})" for text, href in block.links))
    return "\n\n".join(parts) + "\n"
