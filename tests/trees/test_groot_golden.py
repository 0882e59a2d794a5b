"""pegbt's Groot2 bytes against BehaviorTree.CPP's own (tools/btcpp/groot, `make golden`): for
each case, the export BT.CPP loaded (cases/<case>/tree.xml) and the transitions it was fed
(case.json), the .btlog its FileLogger2 wrote and the replies its Groot2Publisher gave
(golden/<case>/). The timestamps (wall clock in BT.CPP) and the random tree id are left aside;
so is the order of each element's port attributes and of each model's ports, which BT.CPP takes
from unordered maps. The replies are asked of pegbt's server over a real loopback socket."""

from __future__ import annotations

import json
import struct
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest

from pegbt.trees.interop.btcpp_tree import BtTree, builtin_models, instantiate
from pegbt.trees.interop.btlog import MAGIC, encode

zmq = pytest.importorskip("zmq")

from pegbt.trees.interop.groot_server import GrootServer  # noqa: E402 - needs pyzmq
from tests.trees.conftest import free_port_pair  # noqa: E402

HARNESS = Path(__file__).resolve().parents[2] / "tools" / "btcpp" / "groot"
CASES = sorted(p.name for p in (HARNESS / "cases").iterdir())


def canonical(xml: bytes | str) -> Any:
    """An element tree as nested tuples, attributes as a dict and each model's ports sorted
    (their layout then differs only in which port is last: the lengths compare that)."""

    def walk(element: ET.Element, tail: bool = True) -> Any:
        return (
            element.tag,
            dict(element.attrib),
            element.text,
            element.tail if tail else None,
            [walk(c) for c in element],
        )

    def model(entry: ET.Element) -> Any:
        ports = sorted((walk(port, tail=False) for port in entry), key=lambda port: port[1].get("name", ""))
        return (entry.tag, dict(entry.attrib), entry.text, entry.tail, ports)

    def top(element: ET.Element) -> Any:
        if element.tag != "TreeNodesModel":
            return walk(element)
        return (element.tag, element.text, element.tail, [model(entry) for entry in element])

    root = ET.fromstring(xml)
    return (root.tag, dict(root.attrib), root.text, [top(child) for child in root])


def frames(path: Path) -> list[bytes]:
    """A reply as groot_golden stores it: u32 count, then u32 length and bytes per frame."""
    data = path.read_bytes()
    (count,), offset, out = struct.unpack_from("<I", data), 4, []
    for _ in range(count):
        (length,) = struct.unpack_from("<I", data, offset)
        out.append(data[offset + 4 : offset + 4 + length])
        offset += 4 + length
    assert offset == len(data)
    return out


def transitions_of(data: bytes) -> list[tuple[int, int]]:
    """(uid, status) of each 9-byte transition, the timestamps left aside."""
    assert len(data) % 9 == 0
    return [struct.unpack_from("<HB", data, i + 6) for i in range(0, len(data), 9)]


def load_case(name: str) -> tuple[BtTree, dict[str, Any]]:
    tree = instantiate(ET.parse(HARNESS / "cases" / name / "tree.xml").getroot())
    return tree, json.loads((HARNESS / "cases" / name / "case.json").read_text(encoding="utf-8"))


def uid_transitions(tree: BtTree, case: dict[str, Any]) -> list[tuple[int, int, int, int]]:
    """The case's transitions as (microseconds, uid, previous, new), by pegbt's UIDs."""
    uids = {node.path: node.uid for node in tree.nodes()}
    return [(t["t_us"], uids[t["path"]], t["prev"], t["new"]) for t in case["transitions"]]


def test_the_golden_files_name_their_bt_cpp_commit() -> None:
    commit = (HARNESS / "golden" / "BTCPP_COMMIT").read_text().strip()
    assert len(commit) == 40 and commit.startswith("879522c75cce")  # BehaviorTree.CPP 4.10.0
    assert set(CASES) == {p.name for p in (HARNESS / "golden").iterdir() if p.is_dir()}


def test_the_builtin_models_are_a_bare_bt_cpp_factory() -> None:
    models = builtin_models()
    assert {"Sequence", "Timeout", "SubTree", "Script", "SetBlackboard"} <= set(models)
    assert models["Timeout"].kind == "Decorator" and "msec" in models["Timeout"].ports


@pytest.mark.parametrize("name", CASES)
def test_the_full_tree_xml_is_bt_cpp_s(name: str) -> None:
    tree, _ = load_case(name)
    golden = frames(HARNESS / "golden" / name / "replies" / "full_tree.bin")[1]
    mine = tree.xml().encode()
    assert len(mine) == len(golden)
    assert canonical(mine) == canonical(golden)


@pytest.mark.parametrize("name", CASES)
def test_the_btlog_is_bt_cpp_s_file_logger2(name: str) -> None:
    tree, case = load_case(name)
    steps = uid_transitions(tree, case)
    mine = encode(tree, [(t, uid, new) for t, uid, _, new in steps])
    golden = (HARNESS / "golden" / name / "episode.btlog").read_bytes()
    head = len(MAGIC) + 1
    assert mine[:head] == golden[:head] == MAGIC + b"\x01"
    (size,) = struct.unpack_from("<i", golden, head)
    assert struct.unpack_from("<i", mine, head) == (size,)
    xml_end = head + 4 + size
    assert canonical(mine[head + 4 : xml_end]) == canonical(golden[head + 4 : xml_end])
    assert struct.unpack_from("<q", mine, xml_end) == (0,)  # simulated time starts at 0
    body, golden_body = mine[xml_end + 8 :], golden[xml_end + 8 :]
    assert len(body) == len(golden_body) == 9 * len(steps)
    assert transitions_of(body) == transitions_of(golden_body) == [(uid, new) for _, uid, _, new in steps]
    assert [int.from_bytes(body[i : i + 6], "little") for i in range(0, len(body), 9)] == [t for t, *_ in steps]


def _ask(client: Any, parts: list[dict[str, str]]) -> list[bytes]:
    client.send_multipart([bytes.fromhex(p["hex"]) if "hex" in p else p["text"].encode() for p in parts])
    assert client.poll(5000), "no reply"
    return list(client.recv_multipart())


@pytest.mark.parametrize("name", CASES)
def test_the_replies_are_bt_cpp_s_groot2_publisher(name: str) -> None:
    tree, case = load_case(name)
    port = free_port_pair()
    board = {
        s.pegbt_scope + key: value
        for s in tree.subtrees
        for key, value in case["blackboard"].get(s.shown_name, {}).items()
    }
    replies = HARNESS / "golden" / name / "replies"
    with GrootServer(tree, port) as server:
        context = zmq.Context.instance()
        client = context.socket(zmq.REQ)
        client.setsockopt(zmq.LINGER, 0)
        client.connect(f"tcp://127.0.0.1:{port}")
        try:
            for request in case["requests"]["before"]:
                reply = _ask(client, request["parts"])
                assert reply[0] == frames(replies / f"{request['label']}.bin")[0][:6] + server.state.tree_id
            for t_us, uid, previous, new in uid_transitions(tree, case):
                server.state.apply(t_us / 1e6, [(uid, previous, new)])
            server.state.snapshot(0.0, board)
            for request in case["requests"]["after"]:
                label, reply = request["label"], _ask(client, request["parts"])
                golden = frames(replies / f"{label}.bin")
                assert len(reply) == len(golden), label
                if golden[0] == b"error":
                    assert reply == golden, label
                    continue
                tree_id = reply[0][6:]
                assert reply[0][:6] == golden[0][:6] and len(tree_id) == 16, label
                assert tree_id[6] >> 4 == 4 and tree_id[8] >> 6 == 2  # a version 4 UUID, as CreateRandomUUID
                if label == "full_tree":
                    assert canonical(reply[1]) == canonical(golden[1])
                elif label == "get_transitions":
                    assert transitions_of(reply[1]) == transitions_of(golden[1]), label
                else:
                    assert reply[1:] == golden[1:], label
        finally:
            client.close()
