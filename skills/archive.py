"""The .npz files pegbt writes for what it records or learns (a demonstration, 003; the
contact-state model, 004): a JSON text `header` that names the file's `format` and `version`,
and named arrays of numbers.

They are read with `allow_pickle=False`, so a file can hold only arrays and never runs code as
a pickle (a torch file among them) can, and loading one needs numpy alone. A file that cannot be
used is an `ArchiveError` whose message names it, for the caller to report as a bad input."""

from __future__ import annotations

import json
import math
import zipfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pegbt.core.files import write_with


class ArchiveError(ValueError):
    """A file that cannot be used; the message names the file (`path: problem`)."""

    def __init__(self, path: Path, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path, self.problem = path, problem


MAX_ARRAY_BYTES = 256 * 2**20
"""The most one array of an archive may hold once loaded (the shipped ones hold under 1 MB):
checked from the array's own header and the archive's directory before anything is allocated,
so a small file that claims 4e8 x 20 floats is refused, not given 60 GiB."""


def write_archive(path: str | Path, header: Mapping[str, Any], arrays: Mapping[str, np.ndarray]) -> Path:
    """`header` as JSON text beside `arrays`, compressed, at `path` exactly (numpy would add
    `.npz` to a bare name) and through a temporary file: a failed write keeps an earlier file."""

    def savez(temporary: Path) -> None:
        with open(temporary, "wb") as file:
            contents: dict[str, Any] = {"header": np.array(json.dumps(header)), **arrays}
            np.savez_compressed(file, **contents)

    return write_with(path, savez)


def _member_size(path: Path, archive: zipfile.ZipFile, name: str) -> None:
    """Refuse array `name` before loading it when its header declares more than MAX_ARRAY_BYTES,
    or other than what the archive's directory says the member holds (a forged header)."""
    info = archive.getinfo(f"{name}.npy")
    if info.file_size > MAX_ARRAY_BYTES + 2**16:
        raise ArchiveError(
            path, f"array {name!r} is {info.file_size:,} bytes, more than the limit of {MAX_ARRAY_BYTES:,}"
        )
    with archive.open(info) as member:
        version = np.lib.format.read_magic(member)
        if version not in ((1, 0), (2, 0)):
            raise ArchiveError(path, f"array {name!r} is in .npy format {version}, which pegbt does not write")
        read_header = np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
        shape, _, dtype = read_header(member)  # the header alone, no data
        offset = member.tell()
    if dtype.hasobject:
        raise ArchiveError(path, f"array {name!r} holds Python objects, not numbers")
    declared = math.prod(shape) * dtype.itemsize
    if declared > MAX_ARRAY_BYTES or declared != info.file_size - offset:
        message = f"array {name!r} declares {shape} {dtype} ({declared:,} bytes) but holds {info.file_size - offset:,}"
        raise ArchiveError(path, message)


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
            _member_size(path, archive.zip, "header")
            header = _header(path, str(archive["header"]), kind, version)
            missing = sorted(set(names) - set(archive.files))
            if missing:
                raise ArchiveError(path, f"not a pegbt {what}: no {' and no '.join(missing)} array")
            for name in names:
                _member_size(path, archive.zip, name)
            arrays = {name: archive[name] for name in names}
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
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
