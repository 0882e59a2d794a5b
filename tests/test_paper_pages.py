"""docs/papers/<paper>.md is generated from the two protocols' results (benchmarks/_papers.py):
each row takes pegbt's figure from the JSON's headline by key, a protocol not run says so, and
the page names the command, seeds and versions of what it quotes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from benchmarks import _papers
from benchmarks._papers import Comparison, Row, markdown, result_path


def _comparison() -> Comparison:
    return Comparison(
        paper="999",
        title="A paper",
        benchmark="bench",
        rows=(Row("alone", "93.75 %", "alone"), Row("tree", "-", "tree")),
        differences=(("clearance", "0.3 mm", "0.3 mm", "0.3 mm"),),
        unreproducible=("silicone: no adhesion model",),
        headline=lambda data: data["figures"],
    )


def _result(headline: dict[str, str], command: str) -> dict[str, object]:
    versions = {"mujoco": "4.2.0", "numpy": "2.4.6", "pegbt": "0.2.0"}
    machine = {"cores": 2, "load_average": [9.5, 8.0, 7.0], "versions": versions}
    run = {"command": command, "seeds": "1221100-1221179", "wall_s": 12.0, "machine": machine}
    return {"protocol": "p", "figures": headline, **run}


def test_the_page_sets_each_protocols_figure_beside_the_papers(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_papers, "RESULTS", tmp_path)
    (tmp_path / "bench_paper.json").write_text(json.dumps(_result({"alone": "90.0 % (72/80)"}, "python -m x --p")))
    page = markdown(_comparison())
    assert "| alone | 93.75 % | 90.0 % (72/80) | not measured |" in page
    assert "| tree | - | - | not measured |" in page  # a key the protocol's result lacks
    assert "`python -m x --p`; seeds 1221100-1221179; mujoco 4.2.0, numpy 2.4.6" in page
    assert "- pegbt, pegbt protocol: not measured." in page
    assert "| clearance | 0.3 mm | 0.3 mm | 0.3 mm |" in page and "- silicone: no adhesion model" in page
    (tmp_path / "bench.json").write_text(json.dumps(_result({"alone": "95.0 % (19/20)"}, "python -m x")))
    assert "| alone | 93.75 % | 90.0 % (72/80) | 95.0 % (19/20) |" in markdown(_comparison())


def test_a_result_without_a_protocol_counts_as_not_measured(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_papers, "RESULTS", tmp_path)
    (tmp_path / "bench.json").write_text(json.dumps({"groups": []}))  # written before issue 28
    assert "| alone | 93.75 % | not measured | not measured |" in markdown(_comparison())


def test_the_paper_protocol_writes_its_own_result_file() -> None:
    assert result_path("lfd", "pegbt", None) is None  # the benchmark's default, results/lfd.json
    assert result_path("lfd", "paper", None) == str(_papers.RESULTS / "lfd_paper.json")
    assert result_path("lfd", "paper", "/tmp/x.json") == "/tmp/x.json"
