"""The files a run reads travel with every job as digests: a worker that read other copies (a
Ray node whose synced folder lags, a file edited while the batch runs) fails its episodes with
the reason instead of ticking a tree the driver never validated."""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.sources import first_difference, run_digests, sha256
from pegbt.trees.runs.batch import RunRequest, plan_run, run_plan

ROOT = Path(__file__).resolve().parents[2]


def _examples(tmp_path: Path) -> Path:
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    return tmp_path / "examples"


def test_a_tree_records_every_file_it_read_with_its_digest(tmp_path) -> None:
    folder = _examples(tmp_path)
    tree = load_tree(folder / "logic.yaml")
    part = folder / "parts" / "recover.yaml"
    assert tree.sources == {
        str((folder / "logic.yaml").resolve()): sha256(folder / "logic.yaml"),
        str(part.resolve()): sha256(part),
    }
    cell = run_digests(tree.sources, "round_hole")
    assert len(cell) == 3 and any(path.endswith("round_hole.yaml") for path, _ in cell)


def test_a_worker_whose_include_differs_from_the_drivers_fails_every_episode_with_the_reason(tmp_path) -> None:
    folder = _examples(tmp_path)
    request = RunRequest(str(folder / "logic.yaml"))
    plan = plan_run(request, range(3))  # the driver reads and validates the files
    part = folder / "parts" / "recover.yaml"
    part.write_text(part.read_text() + "\n# edited after the driver read it\n")
    batch = run_plan(plan, workers=2)  # spawned workers read the files anew
    assert [e.status for e in batch.episodes] == ["FAILURE"] * 3
    assert all("recover.yaml differs from the driver's copy" in e.reason for e in batch.episodes)
    serial = run_plan(replace(plan, seeds=range(2)))  # the driver's own process ticks what it validated
    assert all(e.success for e in serial.episodes)


def test_first_difference_names_a_missing_changed_or_extra_file() -> None:
    driver = (("/a.yaml", "1" * 64), ("/b.yaml", "2" * 64))
    assert first_difference(driver, driver) is None
    assert "/b.yaml is not among" in first_difference(driver, driver[:1])
    assert "/a.yaml differs" in first_difference(driver, (("/a.yaml", "3" * 64), driver[1]))
    assert "/c.yaml was read here" in first_difference(driver, (*driver, ("/c.yaml", "4" * 64)))
