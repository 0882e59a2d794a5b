"""pegbt held to the real BehaviorTree.CPP 4.10 without building it: the golden outcomes the
reference runner (tools/btcpp) recorded for the corpus (tests/btcpp_corpus) and the shipped
trees' exports, against pegbt's runs on the clock cell and its exports now. A failure here means
pegbt's semantics or its export moved; `make btcpp-golden BTCPP_SRC=...` records BT.CPP again
(docs/guide/btcpp.md)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
import yaml

from pegbt.trees.interop.btcpp_reference import (
    CORPUS,
    DIFFERENCES,
    GOLDEN,
    PERIOD_MS,
    corpus_trees,
    differences,
    digest,
    exported,
    pegbt_outcome,
    shipped_trees,
)

ROOT = Path(__file__).resolve().parents[2]
RECORDED: dict[str, Any] = json.loads((ROOT / CORPUS / GOLDEN).read_text())
DIFFERENT: dict[str, dict[str, Any]] = yaml.safe_load((ROOT / CORPUS / DIFFERENCES).read_text())
REGENERATE = "the export changed since the goldens were made: `make btcpp-golden BTCPP_SRC=...`"


def test_the_goldens_name_the_btcpp_that_made_them() -> None:
    assert RECORDED["btcpp"]["version"] == "4.10.0"
    assert re.fullmatch(r"879522c75cce[0-9a-f]{28}", RECORDED["btcpp"]["commit"])
    assert RECORDED["period_ms"] == PERIOD_MS


def test_the_corpus_is_the_one_the_goldens_were_made_from() -> None:
    trees = {str(p.relative_to(ROOT)) for p in corpus_trees(ROOT)}
    assert trees == set(RECORDED["corpus"])
    assert len(trees) >= 60
    assert {f"tests/btcpp_corpus/{name}.yaml" for name in DIFFERENT} <= set(RECORDED["corpus"])


@pytest.mark.parametrize("name", sorted(RECORDED["corpus"]))
def test_pegbt_runs_as_btcpp_does(name: str) -> None:
    golden = RECORDED["corpus"][name]
    assert digest(exported(ROOT / name)) == golden["export_sha256"], REGENERATE
    found = differences(pegbt_outcome(ROOT / name), golden)
    if Path(name).stem in DIFFERENT:
        assert found, f"{name} now runs as BT.CPP does: take it out of differences.yaml and the guide"
        assert found == DIFFERENT[Path(name).stem]["found"], f"{name} differs from BT.CPP otherwise than recorded"
    else:
        assert not found, f"{name}: " + "; ".join(found)


def test_the_shipped_trees_are_the_ones_the_goldens_were_made_from() -> None:
    assert {str(p.relative_to(ROOT)) for p in shipped_trees(ROOT)} == set(RECORDED["shipped"])


@pytest.mark.parametrize("name", sorted(RECORDED["shipped"]))
def test_btcpp_loads_every_shipped_tree(name: str) -> None:
    golden = RECORDED["shipped"][name]
    assert golden["load"] == "ok"
    assert digest(exported(ROOT / name)) == golden["export_sha256"], REGENERATE
