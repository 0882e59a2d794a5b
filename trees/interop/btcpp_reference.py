"""pegbt held to the real BehaviorTree.CPP (docs/guide/btcpp.md): what a tree's run on the clock
cell comes to, in the shape the reference runner (tools/btcpp/runner.cpp) writes for the same
tree's export ticked in BT.CPP 4.10, and the comparison of the two.

The golden file (tests/btcpp_corpus/golden.json) holds BT.CPP's outcomes with the BT.CPP commit
that made them and the sha256 of each export they were made from; `make test` compares pegbt's
runs and exports with it without building BT.CPP, and `make btcpp-golden BTCPP_SRC=...` makes it
again (tools/btcpp/reference.py)."""

from __future__ import annotations

import hashlib
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from pegbt.skills.registry import SkillRegistry
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.standins import StandIn
from pegbt.trees.interop.btcpp_export import export_btcpp

GOLDEN_FORMAT = 1
PERIOD_MS = 8  # the clock cell's default control period, which the runner is given
_TIME = 1e-6  # results round times to a microsecond
CORPUS = Path("tests") / "btcpp_corpus"
GOLDEN = "golden.json"
DIFFERENCES = "differences.yaml"


def corpus_trees(root: Path) -> list[Path]:
    """The corpus of a checkout at `root`: tests/btcpp_corpus/*.yaml (its parts/ are included by
    them; differences.yaml lists the deliberate differences) and examples/logic.yaml."""
    corpus = root / CORPUS
    return [*sorted(p for p in corpus.glob("*.yaml") if p.name != DIFFERENCES), root / "examples" / "logic.yaml"]


def shipped_trees(root: Path) -> list[Path]:
    """Every file under trees/ of a checkout at `root` that loads as a tree of its own (parts
    that only load when included with params are left out): the trees BT.CPP must load."""
    from pegbt.core.diagnostics import InputError

    found = []
    for file in sorted((root / "trees").rglob("*.yaml")):
        try:
            exported(file)
        except InputError:
            continue
        found.append(file)
    return found


def exported(tree_file: str | Path) -> str:
    """The export of `tree_file` as the text the runner loads."""
    registry = SkillRegistry.default()
    document = export_btcpp(load_tree(tree_file, registry=registry), registry.items())
    return ET.tostring(document.getroot(), encoding="unicode", xml_declaration=True) + "\n"


def digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def models(xml_text: str) -> str:
    """The leaves of the export's <TreeNodesModel> as the runner reads them: `node KIND ID`, then
    `port in|out|inout NAME TYPE` for each of its ports, as the model declares them."""
    lines = []
    model = ET.fromstring(xml_text).find("TreeNodesModel")
    for node in model if model is not None else ():
        lines.append(f"node {node.tag} {node.get('ID')}")
        for port in node:
            direction = port.tag.removesuffix("_port")
            lines.append(f"port {direction} {port.get('name')} {port.get('type', 'BT::AnyTypeAllowed')}")
    return "".join(line + "\n" for line in lines)


def pegbt_outcome(tree_file: str | Path) -> dict[str, Any]:
    """One episode of `tree_file` on the clock cell, every leaf the cell cannot serve stood in by
    StandIn.succeed() (as the runner's leaves are): the root's status, the end time, the stages."""
    from pegbt.trees.testing import run_tree  # the pytest plugin's runner: imported by the tests only

    result = run_tree(str(tree_file), "clock", stand_in_unserved=StandIn.succeed())
    return {
        "tree_status": result.tree_status,
        "sim_time_s": round(result.sim_time_s, 6),
        "stages": [{"path": s.path, "status": s.status, "start_s": s.start_s, "end_s": s.end_s} for s in result.stages],
    }


def differences(pegbt: dict[str, Any], btcpp: dict[str, Any]) -> list[str]:
    """Where pegbt's outcome and BT.CPP's differ: the root's status, the end time, and the stages of
    the nodes BT.CPP's tree has (a precondition exported as a script attribute has no node)."""
    if btcpp.get("load") != "ok":
        return [f"BT.CPP does not load the export: {btcpp.get('load')}"]
    found = []
    if btcpp.get("error"):
        found.append(f"BT.CPP's tick threw: {btcpp['error']}")
    if pegbt["tree_status"] != btcpp["tree_status"]:
        found.append(f"root status: pegbt {pegbt['tree_status']}, BT.CPP {btcpp['tree_status']}")
    if abs(pegbt["sim_time_s"] - btcpp["sim_time_s"]) > _TIME:
        found.append(f"end time: pegbt {pegbt['sim_time_s']} s, BT.CPP {btcpp['sim_time_s']} s")
    known = set(btcpp["paths"])
    ours = [_stage(s) for s in pegbt["stages"] if s["path"] in known]
    theirs = [_stage(s) for s in btcpp["stages"]]
    if ours != theirs:
        only_ours = [s for s in ours if s not in theirs]
        only_theirs = [s for s in theirs if s not in ours]
        found.append(f"stages: pegbt only {only_ours or 'none'}; BT.CPP only {only_theirs or 'none'}")
    return found


def _stage(stage: dict[str, Any]) -> str:
    end = "-" if stage["end_s"] is None else f"{stage['end_s']:.6f}"
    return f"{stage['path']} {stage['status']} {stage['start_s']:.6f}-{end}"
