"""The documentation (issue 32): the README is a front page, the site builds strictly, its
reference pages are generated from the code and its results pages from benchmarks/results/*.json
(tools/docs_pages.py), and the old result tables live in benchmarks/results/history/."""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def _docs_pages() -> Any:
    spec = importlib.util.spec_from_file_location("docs_pages", ROOT / "tools" / "docs_pages.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def docs_pages() -> Any:
    return _docs_pages()


@pytest.fixture(scope="module")
def pages(docs_pages: Any) -> dict[str, str]:
    return docs_pages.pages()


def test_the_readme_is_a_front_page_whose_links_resolve() -> None:
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 300
    assert text.index("make demo") < text.index("## A tree")  # the two commands first
    for target in re.findall(r"\]\(([^)#\s]+)", text):
        if "://" not in target:
            assert (ROOT / target).exists(), target


def test_every_skill_and_condition_is_in_the_reference_with_its_parameters(pages: dict[str, str]) -> None:
    from pegbt.skills.registry import SkillRegistry

    page = pages["reference/skills.md"]
    for name, cls in SkillRegistry.default().items():
        section = page.split(f"\n## {name}\n", 1)[1].split("\n## ", 1)[0]
        assert f"family `{cls.__module__.removeprefix('pegbt.skills.leaves.')}`" in section
        for param, field in cls.params.items():
            assert f"| `{param}` | {field.describe_type().replace('|', chr(92) + '|')} |" in section, (name, param)
        if cls.paper:
            assert f"**paper**: {cls.paper}" in section


def test_every_cell_parameter_and_every_command_is_in_the_reference(pages: dict[str, str]) -> None:
    from pegbt.core.fields import flatten
    from pegbt.sim.cellfile import SCHEMA
    from pegbt.trees.cli.main import build_parser

    for path, _field in flatten(SCHEMA):
        assert f"| `{path}` |" in pages["reference/cell-params.md"], path
    commands = next(a for a in build_parser()._actions if a.dest == "command").choices
    for command in commands:
        assert f"## `pegbt {command}`" in pages["reference/cli.md"], command
    assert "## `pegbt cell render`" in pages["reference/cli.md"]
    assert '"title": "pegbt results file, format 1"' in pages["reference/schemas.md"]
    assert "### `sample`" in pages["reference/schemas.md"]
    assert "| `retry` |" in pages["reference/tree-format.md"]


def test_a_results_page_shows_what_its_json_holds_now(docs_pages: Any, tmp_path: Path, monkeypatch) -> None:
    # the same page, from a copy of the results whose seeds and versions were changed: generated, not pasted
    data = json.loads((docs_pages.RESULTS / "perturbation_insertion.json").read_text())
    data["seeds"], data["machine"]["versions"]["mujoco"] = "7000-7099", "9.9.9"
    data["table_i"]["1"]["successes"] = 36
    (tmp_path / "perturbation_insertion.json").write_text(json.dumps(data))
    monkeypatch.setattr(docs_pages, "RESULTS", tmp_path)
    page = docs_pages.result_page(*next(p for p in docs_pages.RESULT_PAGES if p[0] == "perturbation_insertion"))
    assert "- **seeds**: 7000-7099" in page and "mujoco 9.9.9" in page
    assert "`python -m benchmarks.perturbation_insertion --episodes 100 --seed 7000`" in page
    assert "| 1 | all four | 36 |" in page


def test_every_results_file_a_page_names_exists_and_each_nav_page_is_there(pages: dict[str, str]) -> None:
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text().replace("!!python", "#"))

    def leaves(node: Any) -> list[str]:
        if isinstance(node, str):
            return [node]
        if isinstance(node, list):
            return [page for item in node for page in leaves(item)]
        return [page for value in node.values() for page in leaves(value)]

    for page in leaves(config["nav"]):
        assert (ROOT / "docs" / page).is_file() or page in pages, page


def test_old_tables_are_in_the_history_with_an_index_and_none_left_in_docs() -> None:
    history = ROOT / "benchmarks" / "results" / "history"
    index = (history / "index.md").read_text()
    for table in history.glob("*.md"):
        if table.name != "index.md":
            assert f"]({table.name})" in index, table.name
    for page in (ROOT / "docs").glob("*.md"):
        assert "<!-- written by benchmarks/" not in page.read_text(), page


@pytest.mark.skipif(shutil.which("mkdocs", path=str(Path(sys.executable).parent)) is None, reason="needs pegbt[docs]")
def test_the_site_builds_strictly(tmp_path: Path) -> None:
    mkdocs = Path(sys.executable).with_name("mkdocs")
    run = subprocess.run(
        [str(mkdocs), "build", "--strict", "--quiet", "--site-dir", str(tmp_path / "site")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        env={"NO_MKDOCS_2_WARNING": "1", "PATH": "/usr/bin:/bin", "MUJOCO_GL": "egl"},
    )
    assert run.returncode == 0, run.stderr
    skills = (tmp_path / "site" / "reference" / "skills" / "index.html").read_text()
    assert "SpiralSearch" in skills and "search_pitch" in skills
