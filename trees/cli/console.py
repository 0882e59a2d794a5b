"""The rich consoles the CLI prints through. On a terminal they wrap to its width; anywhere else
(a pipe, a file, a CI log) they never wrap or cut, so that a node path, a title or a failure
reason stays one line that grep and a diff can find (rich would fold it at 80 columns)."""

from __future__ import annotations

from collections.abc import Sequence

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from pegbt.trees.results.result import EpisodeResult

UNWRAPPED = 10_000  # columns: no line the CLI prints comes near it


def console(stderr: bool = False) -> Console:
    """A console on stdout (or stderr) that wraps only on a terminal."""
    terminal = Console(stderr=stderr)
    return terminal if terminal.is_terminal else Console(stderr=stderr, width=UNWRAPPED)


def episode_progress(console: Console, disable: bool = False) -> Progress:
    """The bar `pegbt run` shows on stderr while episodes run: done of total, successes so far,
    time taken and the time left at the rate so far (a task with the field `ok`)."""
    return Progress(
        TextColumn("[bold]episodes"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[ok]} ok"),
        TimeElapsedColumn(),
        TextColumn("eta"),
        TimeRemainingColumn(),
        console=console,
        transient=True,
        disable=disable,
    )


class EpisodeBar:
    """The progress bar as a batch's sink: one step and the successes so far per episode."""

    def __init__(self, progress: Progress, total: int, previous: Sequence[EpisodeResult]) -> None:
        self.progress, self.successes = progress, sum(e.success for e in previous)
        self.task = progress.add_task("run", total=total, completed=len(previous), ok=self.successes)

    def add(self, episode: EpisodeResult) -> None:
        self.successes += episode.success
        self.progress.update(self.task, advance=1, ok=self.successes)
