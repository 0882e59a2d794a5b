"""Groot2's monitoring protocol as BehaviorTree.CPP 4.10's Groot2Publisher answers it
(groot2_protocol.h, groot2_publisher.cpp), without the sockets (trees/interop/groot_server.py has them):
a request's frames in, the reply's frames out.

A request's first frame is its 6-byte header: protocol (uint8, 2), type (one ASCII letter),
request id (uint32 little-endian). A reply starts with the same header, protocol 2, and the
tree's 16-byte id (a random UUID, new per server); an error reply is the two frames `error` and
the message, without header. Answered as BT.CPP does: `T` the tree's XML (btcpp_tree), `S` the
status buffer (per node of each subtree in BT.CPP's order, its UID as uint16 and a status byte,
10 + the previous status for IDLE), `B` the blackboards a second frame names (`;`-separated)
as MessagePack of their JSON, `r` start/stop recording, `t` the transitions recorded since (9
bytes each, as in a .btlog, microseconds since recording started), `D` the hooks (`[]`), `A`/`X`
remove/disable all hooks (none to remove). pegbt takes no hooks: `I` (insert a hook or
breakpoint) gets the reply BT.CPP gives a request it does not know, `Request not recognized`;
`R` and `U` (remove a hook, unlock a breakpoint) get BT.CPP's reply for a hook that is not
there, `Node ID not found`.
"""

from __future__ import annotations

import json
import math
import struct
import threading
import time
import uuid
from collections.abc import Mapping, Sequence
from typing import Any

from pegbt.trees.interop.btcpp_tree import IDLE, BtSubtree, BtTree, StatusMirror

PROTOCOL_ID = 2
HEADER_SIZE = 6
ROOT_BLACKBOARD = "ROOT"  # the name BT.CPP gives the root blackboard of a subtree's dump
MAX_REQUEST_BYTES = 64 * 1024  # the largest frame a request needs (blackboard names, a hook's JSON)
RECORDED_AT_MOST = 1000  # the transitions the publisher keeps while recording (oldest dropped)
_FLOAT32_MAX = 3.4028234663852886e38
_EXTERNAL_ROOT = "an external root blackboard export"  # BT.CPP's words
Frames = list[bytes]


def msgpack(value: Any) -> bytes:
    """`nlohmann::json::to_msgpack` of a JSON value: the smallest encoding of each integer, a
    float as float32 when that is exact, object keys sorted (nlohmann's std::map)."""
    if value is None or isinstance(value, bool):
        return {None: b"\xc0", False: b"\xc2", True: b"\xc3"}[value]
    if isinstance(value, int):
        return _msgpack_int(value)
    if isinstance(value, float):
        if math.isfinite(value) and abs(value) <= _FLOAT32_MAX and _as_float32(value) == value:
            return b"\xca" + struct.pack(">f", value)
        return b"\xcb" + struct.pack(">d", value)
    if isinstance(value, str):
        data = value.encode("utf-8")
        return _sized(len(data), 0xA0, 32, (0xD9, 0xDA, 0xDB)) + data
    if isinstance(value, list):
        return _sized(len(value), 0x90, 16, (None, 0xDC, 0xDD)) + b"".join(msgpack(v) for v in value)
    if isinstance(value, dict):
        items = b"".join(msgpack(k) + msgpack(value[k]) for k in sorted(value))
        return _sized(len(value), 0x80, 16, (None, 0xDE, 0xDF)) + items
    raise TypeError(f"not a JSON value: {type(value).__name__}")


def _as_float32(value: float) -> float:
    return float(struct.unpack("<f", struct.pack("<f", value))[0])


def _sized(n: int, fix: int, fix_limit: int, codes: tuple[int | None, int, int]) -> bytes:
    """The head of a string, array or map of `n`: the fix form, else 8-, 16- or 32-bit length."""
    if n < fix_limit:
        return bytes([fix | n])
    for code, fmt, limit in zip(codes, (">B", ">H", ">I"), (2**8, 2**16, 2**32), strict=True):
        if code is not None and n < limit:
            return bytes([code]) + struct.pack(fmt, n)
    raise ValueError(f"{n} elements do not fit MessagePack")


_UNSIGNED = ((2**8, 0xCC, ">B"), (2**16, 0xCD, ">H"), (2**32, 0xCE, ">I"), (2**64, 0xCF, ">Q"))
_SIGNED = ((-(2**7), 0xD0, ">b"), (-(2**15), 0xD1, ">h"), (-(2**31), 0xD2, ">i"), (-(2**63), 0xD3, ">q"))


def _msgpack_int(value: int) -> bytes:
    if 0 <= value < 128 or -32 <= value < 0:  # positive and negative fixint
        return struct.pack(">b" if value < 0 else ">B", value)
    if value > 0:
        for limit, code, fmt in _UNSIGNED:
            if value < limit:
                return bytes([code]) + struct.pack(fmt, value)
    else:
        for low, code, fmt in _SIGNED:
            if value >= low:
                return bytes([code]) + struct.pack(fmt, value)
    raise ValueError(f"{value} does not fit MessagePack")


def json_value(value: Any) -> Any:
    """A blackboard value as BT.CPP's JsonExporter writes the C++ value pegbt's would be: a
    string, a number, a bool as the integer BT::Any keeps it as (1, 0), a list of numbers
    (std::vector<double>); anything else, like an entry BT.CPP holds no exporter for, is null."""
    if hasattr(value, "tolist"):  # a numpy scalar or array
        value = value.tolist()
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, str | int | float) or value is None:
        return value
    if isinstance(value, list | tuple) and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
        return [float(v) for v in value]
    return None


def header(frame: bytes) -> tuple[int, int]:
    """(type, request id) of a request's first frame (its protocol byte, as BT.CPP, unread)."""
    return frame[1], struct.unpack("<I", frame[2:6])[0]


def error(message: str) -> Frames:
    return [b"error", message.encode("utf-8")]


class GrootState:
    """What a Groot2Publisher answers from: the tree, its id, the status buffer the episode
    updates and the blackboard the episode last left. Updated from the episode's thread and read
    from the server's, under one lock."""

    def __init__(self, tree: BtTree) -> None:
        self.tree = tree
        self.tree_id = uuid.uuid4().bytes  # CreateRandomUUID: version 4, variant 10
        self.xml = tree.xml().encode("utf-8")
        self.mirror = StatusMirror(tree)
        self.lock = threading.Lock()
        self._offsets: dict[int, int] = {}
        buffer = bytearray()
        for node in tree.nodes():
            buffer += struct.pack("<H", node.uid)
            self._offsets[node.uid] = len(buffer)
            buffer.append(IDLE)
        self.buffer = buffer
        self.board: Mapping[str, Any] = {}
        self.subtrees = {subtree.shown_name: subtree for subtree in tree.subtrees}
        self.recording = False
        self.recorded: list[tuple[int, int, int]] = []
        self._record_from = 0.0
        self.now = 0.0

    # -- the episode's side ---------------------------------------------------------------

    def restart(self) -> None:
        with self.lock:
            self.mirror.reset()
            for offset in self._offsets.values():
                self.buffer[offset] = IDLE
            self.board = {}

    def change(self, now: float, path: str, new: str) -> None:
        """The pegbt node at `path` took status `new`."""
        self.apply(now, self.mirror.change(path, new))

    def apply(self, now: float, transitions: Sequence[tuple[int, int, int]]) -> None:
        """BT.CPP transitions (uid, previous, new) at sim time `now`: Groot2Publisher::callback."""
        with self.lock:
            self.now = now
            for uid, previous, status in transitions:
                self.buffer[self._offsets[uid]] = 10 + previous if status == IDLE else status
                if self.recording:
                    self.recorded.append((round((now - self._record_from) * 1e6), uid, status))
            del self.recorded[:-RECORDED_AT_MOST]

    def snapshot(self, now: float, board: Mapping[str, Any]) -> None:
        copy = dict(board)
        with self.lock:
            self.now, self.board = now, copy

    # -- the server's side ----------------------------------------------------------------

    def answer(self, frames: Sequence[bytes]) -> Frames:
        """The reply to a request, as BT.CPP's serverLoop gives it."""
        if len(frames[0]) != HEADER_SIZE:
            return error("wrong request header")
        kind, request_id = header(frames[0])
        reply = [struct.pack("<BBI", PROTOCOL_ID, kind, request_id) + self.tree_id]
        letter = chr(kind)
        if letter == "T":
            return [*reply, self.xml]
        if letter == "S":
            with self.lock:
                return [*reply, bytes(self.buffer)]
        if letter in "D":
            return [*reply, b"[]"]
        if letter in "AX":
            return reply
        if letter == "t":
            with self.lock:
                recorded, self.recorded = self.recorded, []
            return [*reply, b"".join(struct.pack("<Q", t)[:6] + struct.pack("<HB", u, s) for t, u, s in recorded)]
        if letter not in "BRUr":
            return error("Request not recognized")
        if len(frames) != 2:
            return error("must be 2 parts message")
        if letter == "B":
            dump = self.blackboards(frames[1].decode("utf-8", "replace"))
            return [*reply, dump] if isinstance(dump, bytes) else error(dump)
        if letter == "r":
            return [*reply, *self.toggle_recording(frames[1])]
        return self.no_hook(frames[1]) or error("Node ID not found")

    def toggle_recording(self, command: bytes) -> Frames:
        with self.lock:
            if command == b"start":
                self.recording, self.recorded, self._record_from = True, [], self.now
                return [str(time.time_ns() // 1000).encode()]
            if command == b"stop":
                self.recording = False
        return []

    @staticmethod
    def no_hook(body: bytes) -> Frames | None:
        """BT.CPP parses the hook's JSON before it looks the hook up: a malformed one is an
        error of its own."""
        try:
            hook = json.loads(body)
            int(hook["uid"])
            int(hook["position"])
        except (ValueError, KeyError, TypeError):
            return error("malformed hook: a JSON object with 'uid' and 'position' expected")
        return None

    def blackboards(self, names: str) -> bytes | str:
        """generateBlackboardsDump: MessagePack of {name: {key: value}} for each subtree named,
        plus ROOT (the main tree's blackboard) once for the subtrees under it; or the error."""
        out: dict[str, Any] = {}
        root_exported = False
        with self.lock:
            board = self.board
        for name in names.split(";"):
            subtree = self.subtrees.get(name)
            if subtree is None:
                continue
            needs_root = subtree.parent is not None
            if name == ROOT_BLACKBOARD and (needs_root or root_exported):
                return f"blackboard dump request uses reserved name [ROOT] together with {_EXTERNAL_ROOT}"
            out[name] = self.dump(subtree, board)
            if needs_root and not root_exported:
                if ROOT_BLACKBOARD in out:
                    return f"blackboard dump request would overwrite subtree [ROOT] with {_EXTERNAL_ROOT}"
                out[ROOT_BLACKBOARD] = self.dump(self.tree.subtrees[0], board)
                root_exported = True
        return msgpack(out or None)  # nlohmann's json starts as null, not as an object

    def dump(self, subtree: BtSubtree, board: Mapping[str, Any]) -> dict[str, Any] | None:
        """ExportBlackboardToJSON of one subtree's own blackboard: the entries BT.CPP creates at
        load (null until written) and those pegbt's leaves wrote in its scope; null if none."""
        scope = subtree.pegbt_scope
        inner = [s.pegbt_scope for s in self.tree.subtrees if s is not subtree and s.pegbt_scope.startswith(scope)]
        out = dict.fromkeys(subtree.entries)
        for key, value in board.items():
            if key.startswith(scope) and not any(key.startswith(other) for other in inner):
                out[key[len(scope) :]] = json_value(value)
        return out or None
