"""`pegbt run --live`: the tree in the terminal as it ticks (rich's live display), each node
coloured by its status and the running path highlighted, with sim time, the wrist wrench and the
insertion depth beside it, paced to `speed` times real time. The CLI attaches it only when its
console is a terminal: in a pipe or a CI log nothing extra is printed, and nothing is paid.

A tree too tall for the terminal shows the children of the root and of the running nodes only,
the rest folded (`(+N)` nodes below), so the running path is always on screen."""

from __future__ import annotations

import math
import time

from py_trees.common import Status
from rich.console import Console, Group, RenderableType
from rich.live import Live
from rich.table import Table
from rich.text import Text
from rich.tree import Tree

from pegbt.trees.engine.cell_contract import Episode
from pegbt.trees.engine.observers import Run
from pegbt.trees.engine.spec import NodeSpec
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.watching.watch import Watch, guards

REFRESH_HZ = 15.0  # redraws per wall second: a terminal cannot show more, and drawing costs
SPARK = "▁▂▃▄▅▆▇█"
SPARK_WIDTH = 32  # samples in a sparkline
# glyph and style per status; a node not ticked yet has no status
LOOK = {
    "RUNNING": ("▶", "bold black on yellow"),
    "SUCCESS": ("✔", "green"),
    "FAILURE": ("✘", "bold red"),
    "INVALID": ("·", "dim"),
    None: (" ", "dim"),
}


def sparkline(values: list[float], width: int = SPARK_WIDTH) -> str:
    """The last `width` values as block characters, scaled to their own range (NaN: blank)."""
    values = values[-width:]
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return ""
    low, high = min(finite), max(finite)
    span = high - low or 1.0
    return "".join(SPARK[round((v - low) / span * (len(SPARK) - 1))] if math.isfinite(v) else " " for v in values)


class LiveView(Watch):
    """Draws the Watch on `console` as the episode ticks, at most REFRESH_HZ times a wall
    second, and holds each tick until `speed` times real time has caught up with it (`inf`: as
    fast as the episode runs). The last picture stays on the terminal when the episode ends. Use
    it as a context manager, so that the display is closed on Ctrl-C as well."""

    def __init__(self, console: Console, speed: float = 1.0) -> None:
        super().__init__()
        self.console, self.speed = console, speed
        self.title = ""
        self._live: Live | None = None
        self._wall_start = self._drawn = 0.0

    def __enter__(self) -> LiveView:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self._live is not None:
            self._live.update(self.picture(), refresh=True)
            self._live.stop()
            self._live = None

    def episode_started(self, run: Run[Episode]) -> None:
        super().episode_started(run)
        self.title = f"{run.tree.name} on {run.cell.name}, seed {run.seed}"
        self._live = Live(self.picture(), console=self.console, auto_refresh=False, vertical_overflow="crop")
        self._live.start(refresh=True)
        self._wall_start = self._drawn = time.perf_counter()

    def tick_ended(self, now: float) -> None:
        if self._live is None:
            return
        if math.isfinite(self.speed):  # hold the tick until its time has come on the wall clock
            ahead = self._wall_start + now / self.speed - time.perf_counter()
            if ahead > 0:
                time.sleep(ahead)
        wall = time.perf_counter()
        if wall - self._drawn >= 1.0 / REFRESH_HZ:
            self._drawn = wall
            self._live.update(self.picture(), refresh=True)

    def episode_ended(self, run: Run[Episode], result: EpisodeResult) -> None:
        super().episode_ended(run, result)
        self.close()

    # -- the picture ----------------------------------------------------------------------------

    def picture(self) -> RenderableType:
        """The tree beside the signals, under a title line."""
        layout = Table.grid(padding=(0, 3))
        layout.add_row(self.tree(), self.signals())
        header = Text(self.title or "pegbt", style="bold")
        if self.outcome:
            header.append(f"   {self.outcome}", style="green" if self.outcome.startswith("SUCCESS") else "red")
        return Group(header, layout)

    def tree(self) -> RenderableType:
        if self.root is None:
            return Text("")
        fits = sum(1 for _ in self.root.walk()) + 4 <= self.console.height
        view = Tree(self._label(self.root, fits))
        self._grow(view, self.root, fits)
        return view

    def _grow(self, view: Tree, node: NodeSpec, expand_all: bool) -> None:
        for child in [*guards(node), *node.children]:
            status = self.statuses.get(child.path)
            open_ = expand_all or status is Status.RUNNING
            branch = view.add(self._label(child, open_))
            if open_:
                self._grow(branch, child, expand_all)

    def _label(self, node: NodeSpec, open_: bool) -> Text:
        status = self.statuses.get(node.path)
        glyph, style = LOOK[status.name if status is not None else None]
        _, at, kind = node.path.rpartition("/")[2].partition("@")  # a guard or precondition: `x@guard`
        name = f"@{kind} {node.name}" if at else node.name
        label = Text(f"{glyph} {name}", style=style)
        if node.leaf is None:
            label.append(f"  {node.kind}", style="dim")
        hidden = sum(1 for _ in node.walk()) - 1
        if not open_ and hidden:
            label.append(f"  (+{hidden})", style="dim")
        return label

    def signals(self) -> RenderableType:
        rows = Table.grid(padding=(0, 1))
        rows.add_column(style="bold")
        rows.add_column()
        rows.add_row("sim time", f"{self.time:7.3f} s of {self.time_limit:g} s")
        rows.add_row("pace", "as fast as it runs" if not math.isfinite(self.speed) else f"{self.speed:g} x real time")
        rows.add_row("running", self.running_path().rsplit("/", 1)[-1] or "-")
        if self.wrench is not None:
            fx, fy, fz, tx, ty, tz = self.wrench
            rows.add_row("force", f"|F| {math.hypot(fx, fy, fz):6.2f} N  ({fx:+6.2f}, {fy:+6.2f}, {fz:+6.2f})")
            rows.add_row("torque", f"|T| {math.hypot(tx, ty, tz):6.3f} Nm ({tx:+6.3f}, {ty:+6.3f}, {tz:+6.3f})")
            rows.add_row("", Text(sparkline([h[1] for h in self.history]), style="cyan"))
        if self.depth is not None:
            rows.add_row("depth", f"{self.depth * 1e3:7.2f} mm")
            rows.add_row("", Text(sparkline([h[2] for h in self.history]), style="magenta"))
        return rows


def live_view(wanted: bool, speed: float, console: Console) -> LiveView | None:
    """The live view `--live` asks for, on `console`, where that is a terminal; else None, so
    that a pipe or a CI log gets nothing extra and the episode no observer."""
    return LiveView(console, speed) if wanted and console.is_terminal and not console.is_dumb_terminal else None
