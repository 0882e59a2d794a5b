"""BehaviorTree.CPP's FileLogger2 format (`.btlog`), which Groot2's log viewer replays: `pegbt run
--btlog OUT.btlog` records an episode, `pegbt report TRACE --out OUT.btlog` converts one from a
`--trace` (docs/guide/groot.md).

The layout, as BT.CPP 4.10's bt_file_logger_v2.cpp writes it (its header comment is older): the
18 bytes `BTCPP4-FileLogger2`, the protocol byte 1, the XML's length (int32, little-endian), the
XML of `WriteTreeToXML(tree, true, true)`, the first timestamp (int64 microseconds), then 9
bytes per transition: the microseconds since the first timestamp (the low 6 bytes of a uint64),
the node's UID (uint16) and its new status (uint8), transitions to IDLE included. Times here are
simulated: the first timestamp is 0 and a transition's is the episode's sim time.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from py_trees.common import Status

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import write_atomically
from pegbt.trees.engine.cell_contract import Episode
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.interop.btcpp_tree import BtTree, StatusMirror

MAGIC = b"BTCPP4-FileLogger2"
PROTOCOL = 1
SUFFIX = ".btlog"  # FileLogger2 refuses any other, and Groot2 opens only these
_MAX_USEC = 2**48  # what 6 bytes hold: 8.9 years of simulated time

Transition = tuple[int, int, int]  # (microseconds, uid, status)


def usec(seconds: float) -> int:
    return round(seconds * 1e6)


def encode(tree: BtTree, transitions: Iterable[Transition], first_timestamp_us: int = 0) -> bytes:
    """The whole .btlog file."""
    xml = tree.xml().encode("utf-8")
    parts = [MAGIC, bytes([PROTOCOL]), struct.pack("<i", len(xml)), xml, struct.pack("<q", first_timestamp_us)]
    for t_us, uid, status in transitions:
        if not 0 <= t_us < _MAX_USEC:
            raise ValueError(f"a transition at {t_us} us does not fit FileLogger2's 6 bytes")
        parts.append(struct.pack("<Q", t_us)[:6] + struct.pack("<HB", uid, status))
    return b"".join(parts)


def check_suffix(out: str | Path, option: str) -> None:
    if Path(out).suffix != SUFFIX:
        raise InputError(
            [Diagnostic(option, 0, 0, f"'{out}': a FileLogger2 file ends in {SUFFIX} (Groot2 opens only those)")]
        )


class BtlogRecorder(Observer[Episode]):
    """The BT.CPP transitions of one episode, for `write`."""

    def __init__(self, tree: BtTree) -> None:
        self.tree = tree
        self.mirror = StatusMirror(tree)
        self.transitions: list[Transition] = []

    def episode_started(self, run: Run[Episode]) -> None:
        self.mirror.reset()
        self.transitions.clear()

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        self.record(now, path, new.name)

    def record(self, now: float, path: str, new: str) -> None:
        t_us = usec(now)
        self.transitions.extend((t_us, uid, status) for uid, _, status in self.mirror.change(path, new))

    def write(self, out: str | Path) -> Path:
        return write_atomically(out, encode(self.tree, self.transitions))


def convert_trace(
    trace: str | Path, out: str | Path, seed: int | None = None, registry: Any = None, point: int | None = None
) -> Path:
    """`pegbt report TRACE --out OUT.btlog`: one episode of a `--trace` (the first, or `seed`'s)
    as a .btlog of the tree the trace names, loaded with its defaults (a run with `--param`
    that changed the tree's nodes has status records this tree lacks: refused); in a sweep's
    trace, of the combination `point`."""
    from pegbt.skills.registry import SkillRegistry
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.interop.btcpp_tree import bt_tree
    from pegbt.trees.results.trace_plot import read_episode

    episode = read_episode(trace, seed, point)
    tree_file = episode.header.get("tree")
    if not isinstance(tree_file, str) or not episode.statuses:
        what = "no run record naming its tree" if not isinstance(tree_file, str) else "no status records"
        raise InputError([Diagnostic(str(trace), 0, 0, f"cannot make a .btlog: {what}")])
    names = (registry or SkillRegistry.default()).items()
    recorder = BtlogRecorder(bt_tree(load_tree(tree_file, registry=registry), names))
    for record in episode.statuses:
        if not recorder.mirror.knows(record["path"]):
            message = f"node {record['path']} is not in {tree_file} as it loads now (was the run given --param?)"
            raise InputError([Diagnostic(str(trace), 0, 0, message)])
        recorder.record(record["t"], record["path"], record["new"])
    return recorder.write(out)
