"""The bytes of a trace: JSON Lines, or the compact form, the same lines gzip-compressed, chosen
by a `.gz` suffix (`--trace OUT.jsonl.gz`). Each appended block (the header, then one episode
at a time) is its own gzip member: a gzip file may hold several one after another and every
reader (Python's gzip, `zcat`) reads them as one stream, so a trace is still streamed episode by
episode and a batch that breaks off keeps the episodes written so far. Readers tell the form by
the gzip magic number, not by the name."""

from __future__ import annotations

import gzip
import json
import zlib
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import MAX_TRACE_BYTES, read_bytes

__all__ = ["COMPRESSED_SUFFIX", "compressed", "encode", "trace_text"]

COMPRESSED_SUFFIX = ".gz"
_MAGIC = b"\x1f\x8b"
COMPRESSION = 6  # gzip level: 9 saves a few per cent more at twice the time of each episode


def compressed(path: str | Path) -> bool:
    """Whether a trace written at `path` takes the compact form."""
    return Path(path).suffix.lower() == COMPRESSED_SUFFIX


def encode(path: str | Path, records: Iterable[dict[str, Any]]) -> bytes:
    """`records` as the lines a trace at `path` appends: JSON Lines, compressed for a `.gz`."""
    text = "".join(json.dumps(record) + "\n" for record in records).encode()
    return gzip.compress(text, COMPRESSION, mtime=0) if compressed(path) else text


def trace_text(trace: str | Path) -> str:
    """The JSON Lines of a trace in either form. A compressed trace may hold at most as much text
    as a plain one (MAX_TRACE_BYTES), so a small file cannot expand without bound; a member cut
    off mid-write (the run was killed) leaves the lines before it."""
    data = read_bytes(trace, MAX_TRACE_BYTES)
    if data.startswith(_MAGIC):
        data = _decompressed(trace, data)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        message = f"not a trace (JSON Lines): binary content at byte {exc.start}"
        raise InputError([Diagnostic(str(trace), 0, 0, message)]) from None


def _decompressed(trace: str | Path, data: bytes) -> bytes:
    parts: list[bytes] = []
    size = 0
    while data:
        member = zlib.decompressobj(wbits=31)  # 31: a gzip header and trailer
        try:
            part = member.decompress(data, MAX_TRACE_BYTES - size + 1)
        except zlib.error as exc:
            raise InputError([Diagnostic(str(trace), 0, 0, f"not a gzip trace: {exc}")]) from None
        size += len(part)
        if size > MAX_TRACE_BYTES:
            message = f"decompresses to more than the limit of {MAX_TRACE_BYTES:,} bytes"
            raise InputError([Diagnostic(str(trace), 0, 0, message)])
        parts.append(part)
        if not member.eof:  # cut off: what came out of it so far ends in a partial line, dropped by the reader
            break
        data = member.unused_data
    return b"".join(parts)
