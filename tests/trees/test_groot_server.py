"""`pegbt run --groot` and `--btlog`: the server under hostile requests over a real loopback
socket, the status mirror's mechanism, the command line, and episodes unchanged by watching."""

from __future__ import annotations

import json
import re
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from pegbt.trees.cli.main import main
from pegbt.trees.interop.btcpp_tree import FAILURE, IDLE, RUNNING, SUCCESS, StatusMirror, bt_tree
from pegbt.trees.interop.btlog import MAGIC, BtlogRecorder
from pegbt.trees.interop.groot_protocol import MAX_REQUEST_BYTES, GrootState, msgpack
from pegbt.trees.runs.batch import RunRequest, open_request, run_batch

zmq = pytest.importorskip("zmq")

from pegbt.trees.interop.groot_server import MAX_FRAME_BYTES, GrootServer, beyond_loopback  # noqa: E402
from tests.trees.conftest import free_port_pair  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")
WIDE = str(ROOT / "tools" / "btcpp" / "groot" / "trees" / "wide.yaml")
PHYSICS = str(ROOT / "trees" / "round_hole_insertion.yaml")
HEADER_S = bytes([2, ord("S")]) + struct.pack("<I", 77)


def logic_tree() -> Any:
    tree, _ = open_request(RunRequest(LOGIC, cell="clock"))
    return bt_tree(tree)


class Client:
    """A REQ socket that gives up after a few seconds instead of hanging the test."""

    def __init__(self, port: int, host: str = "127.0.0.1") -> None:
        self.socket = zmq.Context.instance().socket(zmq.REQ)
        self.socket.setsockopt(zmq.LINGER, 0)
        self.socket.setsockopt(zmq.IPV6, int(":" in host))
        self.socket.connect(f"tcp://{host}:{port}")

    def ask(self, *frames: bytes) -> list[bytes]:
        self.socket.send_multipart(list(frames))
        assert self.socket.poll(5000), "the server did not answer"
        return list(self.socket.recv_multipart())

    def close(self) -> None:
        self.socket.close()


@pytest.fixture
def served() -> Any:
    port = free_port_pair()
    with GrootServer(logic_tree(), port) as server:
        client = Client(port)
        yield server, client, port
        client.close()


def test_hostile_requests_get_error_replies_and_the_server_keeps_serving(served: Any) -> None:
    server, client, port = served
    node_count = sum(len(s.nodes) for s in server.state.tree.subtrees)
    hostile: list[tuple[tuple[bytes, ...], bytes]] = [
        ((b"",), b"wrong request header"),
        ((b"\x02S",), b"wrong request header"),
        ((b"\x02S\x00\x00\x00\x00\x00",), b"wrong request header"),
        ((bytes([2, ord("Z"), 0, 0, 0, 0]),), b"Request not recognized"),
        ((bytes([2, 0xFF, 0, 0, 0, 0]),), b"Request not recognized"),
        ((bytes([2, ord("I"), 0, 0, 0, 0]), b'{"uid": 1}'), b"Request not recognized"),  # no hooks in pegbt
        ((bytes([2, ord("B"), 0, 0, 0, 0]),), b"must be 2 parts message"),
        ((bytes([2, ord("B"), 0, 0, 0, 0]), b"a", b"b"), b"must be 2 parts message"),
        ((bytes([2, ord("R"), 0, 0, 0, 0]), b"{not json"), b"malformed hook"),
        ((bytes([2, ord("U"), 0, 0, 0, 0]), b'{"uid": "x", "position": 0}'), b"malformed hook"),
        ((bytes([2, ord("R"), 0, 0, 0, 0]), b'{"uid": 1, "position": 0}'), b"Node ID not found"),
        ((HEADER_S, b"x" * (MAX_REQUEST_BYTES + 1)), b"request frames are at most"),
        ((HEADER_S, *[b"x"] * 10), b"a request has at most"),
    ]
    for frames, message in hostile:
        reply = client.ask(*frames)
        assert reply[0] == b"error" and reply[1].startswith(message), (frames[:2], reply)
    # blackboard names that are no UTF-8, or name nothing, are no blackboards
    assert client.ask(bytes([2, ord("B"), 1, 0, 0, 0]), b"\xff\xfe;;")[1] == msgpack(None)
    # a frame over ZeroMQ's limit drops that peer unread; a raw TCP peer sending garbage too
    big = Client(port)
    big.socket.send_multipart([HEADER_S, b"x" * (MAX_FRAME_BYTES + 1)])
    assert not big.socket.poll(500)
    big.close()
    with socket.create_connection(("127.0.0.1", port)) as raw:
        raw.sendall(b"\xff" * 64 + b"GET / HTTP/1.0\r\n\r\n")
    reply = client.ask(HEADER_S)
    assert reply[0][:6] == HEADER_S and len(reply[1]) == 3 * node_count
    for kind in range(256):  # every type byte, with and without a second frame
        for frames in ((bytes([2, kind, 0, 0, 0, 0]),), (bytes([2, kind, 0, 0, 0, 0]), b"[]")):
            assert client.ask(*frames)
    assert server._thread.is_alive()


def test_the_status_reply_follows_the_episode_and_idle_says_what_came_before(served: Any) -> None:
    server, client, _ = served
    tree = server.state.tree
    order = [node.uid for subtree in tree.subtrees for node in subtree.nodes]
    assert sorted(order) == list(range(1, len(order) + 1)) and order != sorted(order)  # subtrees after their tree

    def statuses() -> dict[int, int]:
        data = client.ask(HEADER_S)[1]
        return {struct.unpack_from("<H", data, i)[0]: data[i + 2] for i in range(0, len(data), 3)}

    assert set(statuses().values()) == {IDLE}
    wait = next(n for n in tree.nodes() if n.pegbt_path == "/logic_demo/Wait")
    server.state.change(0.0, "/logic_demo/Wait", "RUNNING")
    assert statuses()[wait.uid] == RUNNING
    server.state.change(0.5, "/logic_demo/Wait", "SUCCESS")
    assert statuses()[wait.uid] == SUCCESS
    server.state.change(0.5, "/logic_demo", "SUCCESS")  # the root finishing resets every node
    after = statuses()
    assert after[wait.uid] == 10 + SUCCESS and after[tree.root.uid] == 10 + SUCCESS


def test_the_mirror_resets_as_bt_cpp_and_wrappers_show_the_node_they_wrap() -> None:
    tree = logic_tree()
    mirror = StatusMirror(tree)
    by_name = {node.path: node for node in tree.nodes()}
    timeout = next(n for n in tree.nodes() if n.tag == "Timeout")
    waited = timeout.children[0]
    assert timeout.pegbt_path == waited.pegbt_path == "/logic_demo/wait_or_recover/Wait"
    subtree = next(n for n in tree.nodes() if n.tag == "SubTree")
    assert subtree.pegbt_path == subtree.children[0].pegbt_path == "/logic_demo/wait_or_recover/recover"
    assert mirror.change("/logic_demo/wait_or_recover/Wait", "RUNNING") == [
        (timeout.uid, IDLE, RUNNING),
        (waited.uid, IDLE, RUNNING),
    ]  # a parent runs before its child
    assert mirror.change("/logic_demo/wait_or_recover/Wait", "FAILURE") == [
        (waited.uid, RUNNING, FAILURE),
        (waited.uid, FAILURE, IDLE),
        (timeout.uid, RUNNING, FAILURE),
    ]  # a child finishes first, and a decorator resets it as it finishes
    inner_wait = by_name["recover/Wait::8"]  # BT.CPP's path: "::uid" where a name is its ID
    sequence = subtree.children[0]
    for path in ("/logic_demo/wait_or_recover/recover/Wait", "/logic_demo/wait_or_recover/recover"):
        mirror.change(path, "RUNNING")
    fallback = by_name["wait_or_recover"]
    mirror.change("/logic_demo/wait_or_recover", "RUNNING")
    # halted: the running descendants go IDLE deepest first, then the node; finished ones too
    assert mirror.change("/logic_demo/wait_or_recover", "INVALID") == [
        (timeout.uid, FAILURE, IDLE),
        (inner_wait.uid, RUNNING, IDLE),
        (sequence.uid, RUNNING, IDLE),
        (subtree.uid, RUNNING, IDLE),
        (fallback.uid, RUNNING, IDLE),
    ]
    assert set(mirror.status.values()) == {IDLE}
    assert mirror.change("/no/such/node", "RUNNING") == []


def test_the_blackboard_reply_holds_the_episode_s_values_as_bt_cpp_types() -> None:
    state = GrootState(logic_tree())
    state.snapshot(0.0, {"done": True, "speed": 0.25, "count": 3, "pose": [1, 2.5], "name": "x", "obj": object()})
    main_name = state.tree.subtrees[0].shown_name
    dump = state.blackboards(main_name)
    entries = {"count": 3, "done": 1, "name": "x", "obj": None, "pose": [1.0, 2.5], "speed": 0.25}
    assert dump == msgpack({main_name: entries})
    assert msgpack(0.1) == b"\xcb" + struct.pack(">d", 0.1) and msgpack(0.25) == b"\xca" + struct.pack(">f", 0.25)
    assert msgpack(-33) == b"\xd0\xdf" and msgpack(200) == b"\xcc\xc8" and msgpack("a" * 40)[:2] == b"\xd9\x28"


def test_beyond_loopback() -> None:
    assert not beyond_loopback("127.0.0.1") and not beyond_loopback("::1") and not beyond_loopback("localhost")
    assert beyond_loopback("0.0.0.0") and beyond_loopback("*") and beyond_loopback("192.168.1.5")


def _results(path: Path) -> list[dict[str, Any]]:
    episodes = json.loads(path.read_text())["episodes"]
    return [{k: v for k, v in e.items() if k != "wall_time_s"} for e in episodes]


@pytest.mark.parametrize(
    ("tree", "cell", "episodes"),
    [(LOGIC, "clock", 3), (WIDE, "clock", 3), pytest.param(PHYSICS, None, 1, marks=pytest.mark.slow)],
    ids=["logic", "wide", "round_hole physics"],
)
def test_watching_changes_no_result(tree: str, cell: str | None, episodes: int) -> None:
    """Same seeds, bit-identical episodes (stages, times, reasons, peak force) with and without
    both watching."""
    request = RunRequest(tree, cell=cell)
    plain = run_batch(request, range(episodes))
    served = bt_tree(open_request(request)[0])
    with GrootServer(served, free_port_pair()) as server:
        recorder = BtlogRecorder(served)
        watched = run_batch(request, range(episodes), observers=[server, recorder])
    strip = [{k: v for k, v in e.to_json().items() if k != "wall_time_s"} for e in plain.episodes]
    assert strip == [{k: v for k, v in e.to_json().items() if k != "wall_time_s"} for e in watched.episodes]
    assert recorder.transitions and server.state.mirror.status == recorder.mirror.status
    with pytest.raises(ValueError, match="one worker"):
        run_batch(request, range(2), workers=2, observers=[recorder])


def test_run_btlog_and_the_trace_conversion_write_the_same_file(tmp_path: Path, capsys: Any) -> None:
    btlog, trace, converted = tmp_path / "run.btlog", tmp_path / "t.jsonl", tmp_path / "conv.btlog"
    port = str(free_port_pair())
    args = [LOGIC, "--cell", "clock", "--quiet", "--seed", "3"]
    assert main(["run", *args, "--json", str(tmp_path / "a.json")]) == 0
    assert main(["run", *args, "--json", str(tmp_path / "b.json"), "--btlog", str(btlog), "--groot", port]) == 0
    assert _results(tmp_path / "a.json") == _results(tmp_path / "b.json")
    assert main(["run", *args, "--trace", str(trace)]) == 0
    assert main(["report", str(trace), "--out", str(converted)]) == 0
    data = btlog.read_bytes()
    assert data == converted.read_bytes() and data.startswith(MAGIC + b"\x01")
    (size,) = struct.unpack_from("<i", data, len(MAGIC) + 1)
    xml = data[len(MAGIC) + 5 : len(MAGIC) + 5 + size]
    assert xml == logic_tree().xml().encode()  # the tree Groot2 would get from --groot
    body = data[len(MAGIC) + 5 + size + 8 :]
    times = [int.from_bytes(body[i : i + 6], "little") for i in range(0, len(body), 9)]
    assert times == sorted(times) and times[-1] == 1_704_000  # sim time: the episode's 1.704 s
    err = capsys.readouterr().err
    assert f"tcp://127.0.0.1:{port}" in err and "warning" not in err


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--btlog", "out.log"], "ends in .btlog"),
        (["--btlog", "x.btlog", "--episodes", "2"], "records one episode"),
        (["--groot", "--workers", "2"], "one worker"),
        (["--groot-bind", "0.0.0.0"], "only with --groot"),
        (["--groot", "--groot-bind", "no such address"], "cannot listen on"),
    ],
)
def test_bad_groot_options_exit_2(extra: list[str], message: str, tmp_path: Path, capsys: Any) -> None:
    args = ["run", LOGIC, "--cell", "clock", "--quiet", *extra]
    if "--groot" in extra and "--workers" not in extra:
        args[args.index("--groot") + 1 : args.index("--groot") + 1] = [str(free_port_pair())]
    assert main(args) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "x.btlog").exists()


def test_a_port_in_use_exits_2_and_beyond_loopback_warns(capsys: Any) -> None:
    port = free_port_pair()
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", port))
        taken.listen()
        assert main(["run", LOGIC, "--cell", "clock", "--quiet", "--groot", str(port)]) == 2
        assert "cannot listen on" in capsys.readouterr().err
    start = time.monotonic()
    assert main(["run", LOGIC, "--cell", "clock", "--quiet", "--groot", str(port), "--groot-bind", "0.0.0.0"]) == 0
    assert time.monotonic() - start < 30
    err = capsys.readouterr().err
    assert err.count("warning: --groot-bind 0.0.0.0") == 1


def test_the_groot2_basic_table_counts_the_nodes_bt_cpp_builds() -> None:
    """docs/guide/groot.md's table of shipped trees against the exports' node counts."""
    from pegbt.skills.registry import SkillRegistry
    from pegbt.trees.engine.loader import load_tree

    registry = SkillRegistry.default()
    rows = re.findall(r"^\| `([^`]+)` \| (\d+) \| (yes|no) \|$", (ROOT / "docs/guide/groot.md").read_text(), re.M)
    assert len(rows) >= 10
    for tree_file, count, fits in rows:
        tree = bt_tree(load_tree(str(ROOT / tree_file), registry=registry), registry.items())
        nodes = sum(len(subtree.nodes) for subtree in tree.subtrees)
        assert (nodes, fits) == (int(count), "yes" if nodes <= 20 else "no"), tree_file


def test_off_imports_nothing_of_it_and_on_without_pyzmq_is_a_clear_exit_2(monkeypatch: Any, capsys: Any) -> None:
    code = (
        "import sys; from pegbt.trees.cli.main import main\n"
        f"rc = main(['run', {LOGIC!r}, '--cell', 'clock', '--quiet'])\n"
        "heavy = ('zmq', 'pegbt.trees.interop.groot_server', 'pegbt.trees.interop.btcpp_tree')\n"
        "print(rc, [m for m in heavy if m in sys.modules])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines()[-1] == "0 []"
    monkeypatch.setitem(sys.modules, "zmq", None)  # as if pyzmq were not installed
    assert main(["run", LOGIC, "--cell", "clock", "--quiet", "--groot", str(free_port_pair())]) == 2
    assert "pip install 'pegbt[groot]'" in capsys.readouterr().err


def test_a_trace_whose_nodes_the_tree_lacks_is_refused(tmp_path: Path, capsys: Any) -> None:
    trace = tmp_path / "t.jsonl"
    records = [
        {"type": "run", "format": 1, "tree": LOGIC, "cell": "clock"},
        {
            "seed": 0,
            "type": "status",
            "t": 0.0,
            "path": "/logic_demo/Gone",
            "old": "INVALID",
            "new": "RUNNING",
            "reason": "",
        },
    ]
    trace.write_text("".join(json.dumps(r) + "\n" for r in records))
    out = tmp_path / "x.btlog"
    assert main(["report", str(trace), "--out", str(out)]) == 2
    assert "node /logic_demo/Gone is not in" in capsys.readouterr().err and not out.exists()


def test_an_ipv6_address_is_bracketed_and_served() -> None:
    port = free_port_pair()
    with GrootServer(logic_tree(), port, "::1") as server:
        assert server.addresses == (f"tcp://[::1]:{port}", f"tcp://[::1]:{port + 1}")
        client = Client(port, "[::1]")
        try:
            assert b"Request not recognized" in b"".join(client.ask(bytes([2, ord("Z"), 0, 0, 0, 0])))
        finally:
            client.close()
