"""The .npz archives pegbt reads (demonstrations, the contact-state model) are checked from the
arrays' own headers and the archive's directory before anything is allocated (issue 26, 2)."""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from pegbt.skills.archive import MAX_ARRAY_BYTES, ArchiveError, read_archive, write_archive


def _npy(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, array)
    return buffer.getvalue()


def _forged(path: Path, shape: tuple[int, ...]) -> Path:
    """A small archive whose `samples` header claims `shape` of float64 but holds 80 bytes."""
    header = np.lib.format.header_data_from_array_1_0(np.zeros(1))
    header["shape"] = shape
    fake = io.BytesIO()
    np.lib.format.write_array_header_1_0(fake, header)
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("header.npy", _npy(np.array(json.dumps({"format": "x", "version": 1}))))
        archive.writestr("samples.npy", fake.getvalue() + bytes(80))
    return path


def test_a_small_file_claiming_60_gib_is_refused_before_it_is_allocated(tmp_path) -> None:
    path = _forged(tmp_path / "bomb.npz", (400_000_000, 20))
    assert path.stat().st_size < 2000
    with pytest.raises(ArchiveError, match=r"array 'samples' declares \(400000000, 20\) float64"):
        read_archive(path, "x", 1, ["samples"], "demonstration")


def test_a_header_that_disagrees_with_the_data_is_refused(tmp_path) -> None:
    with pytest.raises(ArchiveError, match=r"declares \(11,\) float64 \(88 bytes\) but holds 80"):
        read_archive(_forged(tmp_path / "short.npz", (11,)), "x", 1, ["samples"], "demonstration")


def test_an_archive_member_past_the_limit_is_refused_by_its_size(tmp_path) -> None:
    path = tmp_path / "big.npz"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:  # zeros compress to nothing
        archive.writestr("header.npy", _npy(np.array(json.dumps({"format": "x", "version": 1}))))
        archive.writestr("samples.npy", _npy(np.zeros(MAX_ARRAY_BYTES // 8 + 2**14)))
    assert path.stat().st_size < 2**20
    with pytest.raises(ArchiveError, match="more than the limit"):
        read_archive(path, "x", 1, ["samples"], "demonstration")


def test_what_pegbt_writes_reads_back_at_its_exact_path(tmp_path) -> None:
    bare = tmp_path / "model"  # numpy's savez would have written model.npz
    assert write_archive(bare, {"format": "x", "version": 1}, {"samples": np.arange(6.0).reshape(2, 3)}) == bare
    header, arrays = read_archive(bare, "x", 1, ["samples"], "model")
    assert header["version"] == 1 and arrays["samples"].shape == (2, 3)
    assert [p.name for p in tmp_path.iterdir()] == ["model"]
