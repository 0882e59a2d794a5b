"""The files a run reads (the tree, its includes, the cell file) and the sha256 of their content:
what a results file records for `--replay`/`--resume`, and what every worker checks its own
copies against before it ticks an episode (a Ray node whose synced folder lags the driver's)."""

from __future__ import annotations

import hashlib
from pathlib import Path

from pegbt.core.files import read_bytes

Digests = tuple[tuple[str, str], ...]
"""(absolute path, sha256) per file, sorted by path: plain data, so it crosses processes."""


MAX_SOURCE_BYTES = 256 * 2**20  # a tree, a cell file, a model or a demonstration is far smaller


def sha256(path: str | Path) -> str:
    """The digest of a regular file's content: a FIFO or a device named in a results file's
    sources is refused (InputError), never read blocking or without bound."""
    return hashlib.sha256(read_bytes(path, MAX_SOURCE_BYTES)).hexdigest()


def cell_file(ref: str | None) -> Path | None:
    """The cell file a cell reference names; None for the clock cell (it has none)."""
    if ref is None or ref == "clock":
        return None
    from pegbt.sim.cellfile import resolve  # the schema only: no mujoco

    return resolve(ref)


def run_digests(tree_files: dict[str, str], cell_ref: str | None) -> Digests:
    """The digests of a tree's files, as its loader read them, and of its cell's file."""
    files = dict(tree_files)
    cell = cell_file(cell_ref)
    if cell is not None:
        files[str(cell.resolve())] = sha256(cell)
    return tuple(sorted(files.items()))


def first_difference(expected: Digests, found: Digests) -> str | None:
    """Why `found` (a worker's copies) is not `expected` (the driver's), in words; None if equal."""
    theirs, ours = dict(expected), dict(found)
    for path, digest in expected:
        if path not in ours:
            return f"{path} is not among the files this worker read"
        if ours[path] != digest:
            return f"{path} differs from the driver's copy (sha256 {ours[path][:12]} here, {digest[:12]} there)"
    extra = sorted(set(ours) - set(theirs))
    return f"{extra[0]} was read here but not by the driver" if extra else None
