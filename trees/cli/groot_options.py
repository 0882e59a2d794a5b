"""The Groot2 options of `pegbt run` (docs/guide/groot.md): `--groot [PORT]` and `--groot-bind
ADDR` serve the episodes live (trees/interop/groot_server.py), `--btlog OUT.btlog` records one for
Groot2's log viewer (trees/interop/btlog.py). Both watch the episodes in this process, so they need the
local backend with one worker; neither changes a result."""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from pegbt.core.diagnostics import Diagnostic, InputError

DEFAULT_PORT = 1667  # Groot2Publisher's default, and Groot2's

if TYPE_CHECKING:  # the CLI imports this module at start: nothing heavy at run time
    from pegbt.skills.registry import SkillRegistry
    from pegbt.trees.engine.observers import Observer
    from pegbt.trees.engine.spec import TreeSpec


def _port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        port = 0
    if not 1 <= port <= 65534:
        raise argparse.ArgumentTypeError(f"'{text}' is not a port from 1 to 65534 (PORT+1 is the publisher's)")
    return port


def add_options(run: argparse.ArgumentParser) -> None:
    run.add_argument(
        "--groot",
        type=_port,
        nargs="?",
        const=DEFAULT_PORT,
        metavar="PORT",
        help=f"serve Groot2's monitoring protocol on PORT and PORT+1 (default {DEFAULT_PORT}; needs pegbt[groot])",
    )
    run.add_argument("--groot-bind", metavar="ADDR", help="the address --groot listens on (default 127.0.0.1)")
    run.add_argument("--btlog", metavar="OUT.btlog", help="record the episode for Groot2's log viewer (FileLogger2)")


def check(args: argparse.Namespace, episodes: int) -> None:
    """Refuse, before any work, what the options cannot do."""
    groot, btlog = getattr(args, "groot", None), getattr(args, "btlog", None)
    if getattr(args, "groot_bind", None) and groot is None:
        raise InputError([Diagnostic("--groot-bind", 0, 0, "only with --groot")])
    if groot is None and btlog is None:
        return
    option = "--groot" if groot is not None else "--btlog"
    if args.backend != "local" or (args.workers or 1) > 1:
        raise InputError(
            [Diagnostic(option, 0, 0, "watches the episodes in this process: the local backend, one worker")]
        )
    if btlog is not None:
        from pegbt.trees.interop.btlog import check_suffix

        check_suffix(btlog, "--btlog")
        if episodes != 1:
            convert = "pegbt report TRACE --seed S --out OUT.btlog"
            message = f"records one episode, this run has {episodes} (a --trace converts any: {convert})"
            raise InputError([Diagnostic("--btlog", 0, 0, message)])


@contextlib.contextmanager
def observers(
    args: argparse.Namespace, tree: TreeSpec, registry: SkillRegistry | None
) -> Iterator[list[Observer[Any]]]:
    """The observers the options ask for, while the batch runs; then the server closes and the
    .btlog is written (if its episode ran)."""
    groot, btlog = getattr(args, "groot", None), getattr(args, "btlog", None)
    if groot is None and btlog is None:
        yield []
        return
    from pegbt.skills.registry import SkillRegistry
    from pegbt.trees.interop.btcpp_tree import bt_tree

    bt = bt_tree(tree, (registry or SkillRegistry.default()).items())
    with contextlib.ExitStack() as stack:
        watching: list[Observer[Any]] = []
        if groot is not None:
            from pegbt.trees.interop.groot_server import open_groot

            watching.append(stack.enter_context(open_groot(bt, groot, args.groot_bind)))
        recorder = None
        if btlog is not None:
            from pegbt.trees.interop.btlog import BtlogRecorder

            recorder = BtlogRecorder(bt)
            watching.append(recorder)
        yield watching
        if recorder is not None and btlog is not None and recorder.transitions:
            print(f"wrote {recorder.write(btlog)}")
