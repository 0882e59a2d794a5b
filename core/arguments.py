"""argparse value types shared by the `pegbt` command line and the commands plug-ins add to it
(the `pegbt.commands` entry points, see `pegbt.trees.cli.main`). In core so that a plug-in in any
layer (a skill family's training command) parses its options as the CLI does without importing
`pegbt.trees`."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

from pegbt.core.fields import parse_assignment

MAX_SPEED = 1000.0  # times real time: beyond it a 30 s episode is one video frame
MIN_SIDE, MAX_SIDE = 32, 1920  # video frame sides in pixels: a legible overlay, and bounded memory


def _whole(text: str, minimum: int, name: str) -> int:
    """A whole number of at least `minimum`; `name` says what it is in the refusal."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < minimum:
        raise argparse.ArgumentTypeError(f"{name} at least {minimum}, got {value}")
    return value


def number(text: str, expected: str) -> float:
    """A decimal number; `expected` says, in the refusal, what was asked for ("a distance in m")."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}") from None


def positive_int(text: str) -> int:
    """A whole number of at least 1 (`--episodes`, `--workers`, `--epochs`)."""
    return _whole(text, 1, "expected")


def seed(text: str) -> int:
    """An episode seed, a whole number of at least 0 (`--seed`): numpy's generators take no
    negative seeds, so one is refused here rather than failing every episode."""
    return _whole(text, 0, "a seed is")


def grid_index(text: str) -> int:
    """A combination's place in a sweep's grid, a whole number of at least 0 (`--point`)."""
    return _whole(text, 0, "a place in the grid is")


def rate(text: str) -> float:
    """A rate in [0, 1], written `0.95` or `95%` (`--require`)."""
    try:
        value = float(text.rstrip("%")) / (100.0 if text.endswith("%") else 1.0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a rate like 0.95 or 95%, got {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"a rate lies in [0, 1], got {text!r}")
    return value


def speed(text: str) -> float:
    """A playback speed, times real time, above 0 and at most MAX_SPEED, or `inf` (as fast as
    it runs; `--live-speed`, `pegbt render --speed`)."""
    value = number(text, "a speed like 1, 0.5 or 10 (times real)")
    if not (0.0 < value <= MAX_SPEED or value == float("inf")):
        raise argparse.ArgumentTypeError(f"a speed above 0 and at most {MAX_SPEED:g} (or inf), got {text!r}")
    return value


def frame_size(text: str) -> tuple[int, int]:
    """A video frame size `WxH` in pixels (`pegbt render --size`): each side even (H.264's
    4:2:0 colour needs it) and from MIN_SIDE to MAX_SIDE."""
    width, x, height = text.lower().partition("x")
    if not (x and width.isdigit() and height.isdigit()):
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels like 320x240, got {text!r}")
    sides = int(width), int(height)
    if not all(MIN_SIDE <= side <= MAX_SIDE and side % 2 == 0 for side in sides):
        raise argparse.ArgumentTypeError(f"each side even, {MIN_SIDE} to {MAX_SIDE} pixels, got {text!r}")
    return sides


def fps(text: str) -> float:
    """Video frames per second, above 0 (each format has its own top, see pegbt.trees.watching.video)."""
    value = number(text, "frames per second like 25")
    if not 0.0 < value < float("inf"):
        raise argparse.ArgumentTypeError(f"frames per second above 0, got {text!r}")
    return value


def assignments(values: Sequence[str] | None, option: str) -> dict[str, Any]:
    """The `NAME=VALUE` texts of a repeated option (`--param`, `--cell-param`) as a mapping;
    raises `InputError` naming `option` for a text without `=`."""
    return dict(parse_assignment(text, option) for text in values or ())


def add_cell_params(parser: argparse.ArgumentParser) -> None:
    """The repeated `--cell-param PATH=VALUE` option; read it with `assignments(args.cell_param, "--cell-param")`."""
    parser.add_argument("--cell-param", action="append", metavar="PATH=VALUE", help="override a cell parameter")
