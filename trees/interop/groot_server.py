"""`pegbt run --groot [PORT]`: the episode served as a BehaviorTree.CPP 4.10 Groot2Publisher
serves its tree, so Groot2 attaches to a running pegbt episode as to a BT.CPP process
(docs/guide/groot.md): the request/reply socket on PORT (groot_options.DEFAULT_PORT), the
publish socket on PORT+1 (bound as BT.CPP binds it; pegbt has no breakpoints to announce on
it). The answers are trees/interop/groot_protocol.py's; this module holds the ZeroMQ sockets (pyzmq, the
`pegbt[groot]` extra, imported here alone) and the thread that answers while the episode runs.

The sockets bind to 127.0.0.1 unless `--groot-bind` names another address (BT.CPP binds every
interface; an IPv6 address is bracketed, as ZeroMQ needs it). ZeroMQ takes in a whole multipart
message before the socket gives any of it: MAX_FRAME_BYTES (ZMQ_MAXMSGSIZE, beyond which ZeroMQ
drops the peer) bounds each frame, not how many frames a peer sends, so a request's memory is
bounded per frame only. Of a request, MAX_PARTS frames are kept; one larger than a request
needs, malformed or of a type pegbt does not serve gets an error reply. Watching changes nothing
in the episode: the observer only reads (the status changes, and after each tick a copy of the
blackboard's top level for the server's thread).
"""

from __future__ import annotations

import ipaddress
import sys
import threading
from typing import Any

from py_trees.common import Status

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.trees.engine.cell_contract import Episode
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.interop.btcpp_tree import BtTree
from pegbt.trees.interop.groot_protocol import MAX_REQUEST_BYTES, GrootState, error

LOOPBACK = "127.0.0.1"
MAX_FRAME_BYTES = 1024 * 1024  # ZMQ_MAXMSGSIZE: beyond this ZeroMQ drops the connection unread
MAX_PARTS = 4  # frames of a request kept (a request has at most 2)
_POLL_MS = 100  # how often the server thread looks whether it should stop (BT.CPP's recv timeout)
_SEND_TIMEOUT_MS = 1000  # as BT.CPP's


def beyond_loopback(address: str) -> bool:
    """Whether listening on `address` lets other machines connect."""
    if address == "localhost":
        return False
    try:
        return not ipaddress.ip_address(address).is_loopback
    except ValueError:  # "*", an interface name, a host name
        return True


def _is_ipv6(address: str) -> bool:
    try:
        return ipaddress.ip_address(address).version == 6
    except ValueError:
        return False


class GrootServer(Observer[Episode]):
    """Serves Groot2 the tree and the status of the episode running; `close()` (or `with`)
    stops the thread and the sockets. One server watches every episode of a run in turn."""

    def __init__(self, tree: BtTree, port: int, bind: str = LOOPBACK) -> None:
        try:
            import zmq
        except ImportError:
            message = "needs pyzmq: pip install 'pegbt[groot]'"
            raise InputError([Diagnostic("--groot", 0, 0, message)]) from None
        self._zmq = zmq
        self.state = GrootState(tree)
        ipv6 = _is_ipv6(bind)
        host = f"[{bind}]" if ipv6 else bind  # tcp://::1:1667 would not parse
        self.addresses = (f"tcp://{host}:{port}", f"tcp://{host}:{port + 1}")
        self._context = zmq.Context()
        self._server = self._context.socket(zmq.REP)
        self._publisher = self._context.socket(zmq.PUB)
        for sock in (self._server, self._publisher):
            sock.setsockopt(zmq.IPV6, int(ipv6))  # ZeroMQ sockets are IPv4 only unless told
            sock.setsockopt(zmq.LINGER, 0)
            sock.setsockopt(zmq.SNDTIMEO, _SEND_TIMEOUT_MS)
        self._server.setsockopt(zmq.MAXMSGSIZE, MAX_FRAME_BYTES)
        try:
            for sock, address in zip((self._server, self._publisher), self.addresses, strict=True):
                sock.bind(address)
        except zmq.ZMQError as exc:
            self._close_sockets()
            raise InputError([Diagnostic("--groot", 0, 0, f"cannot listen on {address}: {exc}")]) from None
        self._board: Any = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, name="pegbt-groot2", daemon=True)
        self._thread.start()

    # -- the episode's side: read only --------------------------------------------------------

    def episode_started(self, run: Run[Episode]) -> None:
        self._board = run.ctx.blackboard
        self.state.restart()
        self.state.snapshot(run.ctx.clock.time, self._board)

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        self.state.change(now, path, new.name)

    def tick_ended(self, now: float) -> None:
        self.state.snapshot(now, self._board)

    # -- the server's side --------------------------------------------------------------------

    def _serve(self) -> None:
        zmq, sock = self._zmq, self._server
        while not self._stop.is_set():
            try:
                if not sock.poll(_POLL_MS):
                    continue
                frames, oversized = self._receive()
                reply = (
                    error(f"request frames are at most {MAX_REQUEST_BYTES} bytes")
                    if oversized
                    else error(f"a request has at most {MAX_PARTS} parts")
                    if len(frames) > MAX_PARTS
                    else self._answer(frames)
                )
                sock.send_multipart(reply)
            except zmq.ZMQError:
                if self._stop.is_set():
                    return
                # a peer gone between request and reply: the REP socket drops that reply itself

    def _receive(self) -> tuple[list[bytes], bool]:
        """One request's frames, each read as it comes: the first MAX_PARTS + 1 kept (one more
        tells a request with too many), a frame over MAX_REQUEST_BYTES only noted."""
        zmq, sock = self._zmq, self._server
        frames: list[bytes] = []
        oversized = False
        while True:
            frame = sock.recv()
            if len(frame) > MAX_REQUEST_BYTES:
                oversized = True
            elif len(frames) <= MAX_PARTS:
                frames.append(frame)
            if not sock.getsockopt(zmq.RCVMORE):
                return frames, oversized

    def _answer(self, frames: list[bytes]) -> list[bytes]:
        try:
            return self.state.answer(frames)
        except Exception as exc:  # noqa: BLE001 - as BT.CPP's serverLoop: any failure is an error reply
            return error(f"{type(exc).__name__}: {exc}")

    def close(self) -> None:
        self._stop.set()
        self._thread.join()
        self._close_sockets()

    def _close_sockets(self) -> None:
        self._server.close(0)
        self._publisher.close(0)
        self._context.term()

    def __enter__(self) -> GrootServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_groot(tree: BtTree, port: int, bind: str | None) -> GrootServer:
    """The server of `pegbt run --groot`, with the lines that say where it listens."""
    server = GrootServer(tree, port, bind or LOOPBACK)
    print(f"groot2: serving {tree.main_id} on {server.addresses[0]} (publisher {server.addresses[1]})", file=sys.stderr)
    if beyond_loopback(bind or LOOPBACK):
        print(f"warning: --groot-bind {bind}: other machines can read this run's tree and blackboard", file=sys.stderr)
    return server
