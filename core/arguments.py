"""argparse value types shared by the `pegbt` command line and the commands plug-ins add to it
(the `pegbt.commands` entry points, see `pegbt.trees.cli`). In core so that a plug-in in any
layer (a skill family's training command) parses its options as the CLI does without importing
`pegbt.trees`."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

from pegbt.core.fields import parse_assignment


def _whole(text: str, minimum: int, name: str) -> int:
    """A whole number of at least `minimum`; `name` says what it is in the refusal."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < minimum:
        raise argparse.ArgumentTypeError(f"{name} at least {minimum}, got {value}")
    return value


def positive_int(text: str) -> int:
    """A whole number of at least 1 (`--episodes`, `--workers`, `--epochs`)."""
    return _whole(text, 1, "expected")


def seed(text: str) -> int:
    """An episode seed, a whole number of at least 0 (`--seed`): numpy's generators take no
    negative seeds, so one is refused here rather than failing every episode."""
    return _whole(text, 0, "a seed is")


def rate(text: str) -> float:
    """A rate in [0, 1], written `0.95` or `95%` (`--require`)."""
    try:
        value = float(text.rstrip("%")) / (100.0 if text.endswith("%") else 1.0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a rate like 0.95 or 95%, got {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"a rate lies in [0, 1], got {text!r}")
    return value


def assignments(values: Sequence[str] | None, option: str) -> dict[str, Any]:
    """The `NAME=VALUE` texts of a repeated option (`--param`, `--cell-param`) as a mapping;
    raises `InputError` naming `option` for a text without `=`."""
    return dict(parse_assignment(text, option) for text in values or ())


def add_cell_params(parser: argparse.ArgumentParser) -> None:
    """The repeated `--cell-param PATH=VALUE` option; read it with `assignments(args.cell_param, "--cell-param")`."""
    parser.add_argument("--cell-param", action="append", metavar="PATH=VALUE", help="override a cell parameter")
