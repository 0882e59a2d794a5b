"""One case of the Groot2 golden files: a tree's `pegbt export` (tree.xml) and case.json, what
groot_golden feeds BT.CPP's FileLogger2 and Groot2Publisher: the models of the export's leaves,
the BT.CPP transitions of one pegbt episode on the clock cell (by BT.CPP node path, so BT.CPP
finds the nodes itself), the blackboard the episode left and the requests to send.

    python make_case.py TREE CASE_DIR      (the Makefile's `make golden` runs it)
"""

from __future__ import annotations

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from pegbt.skills.registry import SkillRegistry
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.interop.btcpp_export import write_btcpp
from pegbt.trees.interop.btcpp_tree import BtTree, instantiate
from pegbt.trees.interop.btlog import BtlogRecorder
from pegbt.trees.interop.groot_protocol import GrootState
from pegbt.trees.runs.cell_choice import open_cell


def header(kind: str, request_id: int) -> dict[str, str]:
    return {"hex": bytes([2, ord(kind)]).hex() + request_id.to_bytes(4, "little").hex()}


def requests(tree: BtTree) -> dict[str, list[dict[str, Any]]]:
    """What the harness asks the publisher, and the tests ask pegbt's server, in this order."""
    names = [s.shown_name for s in tree.subtrees]
    hook = {"uid": 1, "position": 0}
    unlock = {**hook, "desired_status": "SUCCESS", "remove_when_done": True}
    after = [
        ("full_tree", [header("T", 1)]),
        ("status", [header("S", 2)]),
        ("blackboard_all", [header("B", 3), {"text": ";".join(names)}]),
        ("blackboard_last", [header("B", 4), {"text": names[-1]}]),
        ("blackboard_unknown", [header("B", 5), {"text": "no_such_tree"}]),
        ("blackboard_one_part", [header("B", 6)]),
        ("hooks_dump", [header("D", 7)]),
        ("hook_remove", [header("R", 8), {"text": json.dumps(hook)}]),
        ("breakpoint_unlock", [header("U", 9), {"text": json.dumps(unlock)}]),
        ("hooks_remove_all", [header("A", 10)]),
        ("hooks_disable", [header("X", 11)]),
        ("get_transitions", [header("t", 12)]),
        ("recording_stop", [header("r", 13), {"text": "stop"}]),
        ("wrong_header", [{"text": "abc"}]),
        ("unknown_type", [header("Z", 14)]),
    ]
    return {
        "before": [{"label": "recording_start", "parts": [header("r", 100), {"text": "start"}]}],
        "after": [{"label": label, "parts": parts} for label, parts in after],
    }


class _Board(Observer[Any]):
    def __init__(self) -> None:
        self.board: dict[str, Any] = {}

    def episode_ended(self, run: Run[Any], result: Any) -> None:
        self.board = dict(run.ctx.blackboard)


def models(document: ET.Element) -> list[dict[str, Any]]:
    out = []
    for entry in document.iter("TreeNodesModel"):
        for model in entry:
            ports = [
                {
                    "name": p.get("name"),
                    "direction": p.tag,
                    "type": p.get("type"),
                    "default": p.get("default"),
                    "description": p.text or "",
                }
                for p in model
            ]
            out.append({"id": model.get("ID"), "kind": model.tag, "ports": ports})
    return out


def main(tree_file: str, case_dir: str) -> None:
    registry = SkillRegistry.default()
    tree = load_tree(tree_file, registry=registry)
    out = Path(case_dir)
    out.mkdir(parents=True, exist_ok=True)
    xml_path, project = write_btcpp(tree, out / "tree.xml", registry.items())
    project.unlink()
    document = ET.parse(xml_path).getroot()
    bt = instantiate(document)
    recorder, board = BtlogRecorder(bt), _Board()
    run_episode(tree, open_cell("clock"), 0, observers=[recorder, board])
    paths = {node.uid: node.path for node in bt.nodes()}
    previous = {node.uid: 0 for node in bt.nodes()}
    transitions = []
    for t_us, uid, status in recorder.transitions:
        transitions.append({"t_us": t_us, "path": paths[uid], "prev": previous[uid], "new": status})
        previous[uid] = status
    state = GrootState(bt)
    state.snapshot(0.0, board.board)
    written = {
        s.shown_name: {k: v for k, v in (state.dump(s, board.board) or {}).items() if v is not None}
        for s in bt.subtrees
    }
    case = {
        "tree": tree_file,
        "main_tree": bt.main_id,
        "models": models(document),
        "transitions": transitions,
        "blackboard": {name: entries for name, entries in written.items() if entries},
        "requests": requests(bt),
    }
    (out / "case.json").write_text(json.dumps(case, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {out / 'case.json'}: {len(transitions)} transitions")


if __name__ == "__main__":
    main(*sys.argv[1:])
