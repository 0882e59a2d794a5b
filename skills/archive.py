"""The .npz files pegbt writes for what it records or learns (a demonstration, 003; the
contact-state model, 004): a JSON text `header` that names the file's `format` and `version`,
and named arrays of numbers.

They are read with `allow_pickle=False`, so a file can hold only arrays and never runs code as
a pickle (a torch file among them) can, and loading one needs numpy alone. A file that cannot be
used is an `ArchiveError` whose message names it, for the caller to report as a bad input."""

from __future__ import annotations

import json
import zipfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np


class ArchiveError(ValueError):
    """A file that cannot be used; the message names the file (`path: problem`)."""

    def __init__(self, path: Path, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path, self.problem = path, problem


def write_archive(path: str | Path, header: Mapping[str, Any], arrays: Mapping[str, np.ndarray]) -> None:
    """`header` as JSON text beside `arrays`, compressed (np.savez_compressed: a path without
    the .npz suffix gets it)."""
    np.savez_compressed(path, header=np.array(json.dumps(header)), **arrays)


def read_archive(
    path: Path, kind: str, version: int, names: Iterable[str], what: str
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The header of `path` and its arrays `names`, each of numbers. Raises ArchiveError, with
    `what` ("demonstration") in the message, for a missing file, one that is no .npz, whose
    header is not JSON of format `kind` and `version`, or that lacks an array or holds one of
    other values."""
    if not path.exists():
        raise ArchiveError(path, f"no such {what} file")
    if not path.is_file():
        raise ArchiveError(path, "not a regular file")
    if not zipfile.is_zipfile(path):  # a pickle, a lone .npy array, text: nothing to say of it
        raise ArchiveError(path, "not an .npz archive")
    names = tuple(names)
    try:
        with np.load(path, allow_pickle=False) as archive:
            if "header" not in archive.files:  # an .npz of someone else's: its arrays are not ours to list
                raise ArchiveError(path, f"not a pegbt {what}: no header array")
            header = _header(path, str(archive["header"]), kind, version)
            missing = sorted(set(names) - set(archive.files))
            if missing:
                raise ArchiveError(path, f"not a pegbt {what}: no {' and no '.join(missing)} array")
            arrays = {name: archive[name] for name in names}
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        if isinstance(exc, ArchiveError):
            raise
        raise ArchiveError(path, f"not an .npz archive ({exc})") from None
    for name, array in arrays.items():
        if array.dtype.kind not in "fiu":
            raise ArchiveError(path, f"array {name!r} holds {array.dtype} values, not numbers")
    return header, arrays


def _header(path: Path, text: str, kind: str, version: int) -> dict[str, Any]:
    try:
        header = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ArchiveError(path, f"header is not JSON ({exc})") from None
    if not isinstance(header, dict) or header.get("format") != kind:
        raise ArchiveError(path, f"header format is not {kind!r}")
    if header.get("version") != version:
        raise ArchiveError(path, f"version {header.get('version')!r} is not {version}")
    return header
