"""The trees and scripts in examples/ (docs/tutorials/examples.md): each validates and runs, and
does what its comments say: the mechanisms on the clock cell with the robot's leaves stood in,
one short episode on the real cell for the physics, the plug-in package installed for real."""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pegbt.trees.cli.main import main
from pegbt.trees.testing import StandIn, assert_fallback_entered, assert_never_reached, assert_status, assert_visited

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
PEGBT = Path(sys.executable).with_name("pegbt")
# the trees of the core package (the zigzag package's tree needs its leaf installed: below)
TREES = sorted(path for path in EXAMPLES.glob("*.yaml"))
PHYSICS_TREES = ["first_insertion", "retry_fallback", "guard_timeout", "include_remap"]


def test_there_are_8_to_10_progressive_examples() -> None:
    examples = [*TREES, EXAMPLES / "zigzag_search", EXAMPLES / "test_logic_tree.py", EXAMPLES / "sweep.sh"]
    examples.append(EXAMPLES / "residual_rl.py")
    assert all(path.exists() for path in examples) and 8 <= len(examples) <= 10


@pytest.mark.parametrize("tree", TREES, ids=lambda path: path.stem)
def test_every_example_tree_validates(tree: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(tree)]) == 0, capsys.readouterr().err
    assert capsys.readouterr().out.startswith("ok  ")


@pytest.mark.parametrize("name", PHYSICS_TREES)
def test_each_insertion_example_runs_an_episode_on_its_cell(name: str, pegbt_run) -> None:
    # one short episode on the real cell: it reaches the plate and ends on the task's verdict or
    # a stage's own failure, never on an error; whether seed 0 inserts is the engine's business
    result = pegbt_run(EXAMPLES / f"{name}.yaml", seed=0, cell_params={"time_limit": "20 s"})
    assert not result.reason.startswith("error"), result.reason
    assert_visited(result, ["*/ApproachHole"])
    assert result.peak_force_n > 1.0  # it pressed on something


def test_the_retry_gives_touch_a_second_try(pegbt_run) -> None:
    result = pegbt_run(
        EXAMPLES / "retry_fallback.yaml",
        cell="clock",
        substitute={"*/Touch": StandIn(ticks=2, result="FAILURE")},
        stand_in_unserved=StandIn.succeed(),
    )
    assert_status(result, "FAILURE")
    # two attempts of 2 ticks each (8 ms a tick on the clock cell). The retry wraps the leaf under
    # the leaf's own path, so its attempts are one stage: counts= sees a retry of a composite only
    (touch,) = result.stages_of("*/Touch")
    assert touch.end_s - touch.start_s == pytest.approx(4 * 0.008)
    assert_never_reached(result, "*/search*")


def test_the_stochastic_search_runs_when_the_spiral_gives_up(pegbt_run) -> None:
    result = pegbt_run(
        EXAMPLES / "retry_fallback.yaml",
        cell="clock",
        substitute={"*/SpiralSearch": StandIn.running()},  # until its 4 s timeout
        stand_in_unserved=StandIn.succeed(),
    )
    assert_status(result, "SUCCESS")
    assert_fallback_entered(result, "*/stochastic_search")
    assert_visited(result, ["*/SpiralSearch", "*/StochasticSearch", "*/Insert"])


def test_the_guard_stops_the_episode_when_the_force_is_too_high(pegbt_run) -> None:
    result = pegbt_run(
        EXAMPLES / "guard_timeout.yaml",
        cell="clock",
        substitute={"/insertion@guard": StandIn(ticks=3, result="FAILURE", reason="force 80 N")},
        stand_in_unserved=StandIn.running(),
    )
    assert_status(result, "FAILURE")
    assert result.reason == "/insertion: guard 'ForceBelow' turned false"
    assert_never_reached(result, "*/Touch")


def test_the_include_hands_the_surface_it_found_to_the_search(pegbt_run) -> None:
    # the included ForceApproach writes its own tree's contact_height; remap makes it `surface`
    # here, and the composite's remap gives `surface` to StochasticSearch as its contact_height
    from pegbt.trees.testing import FinalBlackboard

    board = FinalBlackboard()
    result = pegbt_run(
        EXAMPLES / "include_remap.yaml",
        cell="clock",
        substitute={"*/ForceApproach": StandIn.succeed(writes={"contact_height": 0.0123})},
        stand_in_unserved=StandIn.succeed(),
        observers=[board],
    )
    assert_status(result, "SUCCESS")
    assert board.values["surface"] == 0.0123


def test_the_tree_level_test_file_passes() -> None:
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(EXAMPLES / "test_logic_tree.py")],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "3 passed" in run.stdout


def _pegbt(*args: str, path: Path | None = None) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MUJOCO_GL": "egl"}
    env.pop("PYTHONPATH", None)
    if path is not None:
        env["PYTHONPATH"] = str(path)
    return subprocess.run([str(PEGBT), *args], capture_output=True, text=True, timeout=300, env=env, cwd=ROOT)


def test_the_zigzag_package_adds_its_skill_through_the_entry_point(tmp_path: Path) -> None:
    # installed for real (a wheel built from its pyproject, with its entry_points.txt), beside
    # pegbt; pegbt finds the leaf through importlib.metadata's `pegbt.skills` group
    tree = str(EXAMPLES / "zigzag_search" / "zigzag.yaml")
    before = _pegbt("validate", tree)
    assert before.returncode == 2 and "unknown skill 'ZigZagSearch'" in before.stderr
    site, source = tmp_path / "site", tmp_path / "zigzag_search"
    shutil.copytree(EXAMPLES / "zigzag_search", source)  # the build's own files land beside the copy
    install = [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation", "--target", str(site)]
    built = subprocess.run([*install, str(source)], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert built.returncode == 0, built.stderr
    (entry_points,) = site.glob("pegbt_zigzag_search-*.dist-info/entry_points.txt")
    assert "[pegbt.skills]" in entry_points.read_text()
    listed = _pegbt("skills", "ZigZagSearch", path=site)
    assert listed.returncode == 0 and "skill ZigZagSearch (zigzag_search)" in listed.stdout
    assert _pegbt("validate", tree, path=site).returncode == 0
    out = tmp_path / "zigzag.json"
    ran = _pegbt("run", tree, "--seed", "0", "--json", str(out), "--cell-param", "time_limit=20 s", path=site)
    assert ran.returncode == 0, ran.stderr
    (episode,) = json.loads(out.read_text())["episodes"]
    assert any(stage["path"].endswith("/ZigZagSearch") for stage in episode["stages"])
    assert not episode["reason"].startswith("error"), episode["reason"]


def test_the_sweep_script_writes_one_results_file_over_its_grid_and_a_report(tmp_path: Path) -> None:
    out = tmp_path / "sweep.json"
    env = {**os.environ, "PEGBT": str(PEGBT), "EPISODES": "1", "WORKERS": "1", "OUT": str(out), "MUJOCO_GL": "egl"}
    run = subprocess.run(["bash", str(EXAMPLES / "sweep.sh")], capture_output=True, text=True, timeout=600, env=env)
    assert run.returncode == 0, run.stderr
    episodes = json.loads(out.read_text())["episodes"]
    assert [e["grid"]["sensors.perception.error_max"] for e in episodes] == ["1 mm", "3 mm", "6 mm"]
    assert (tmp_path / "sweep.html").stat().st_size > 10_000


def test_the_residual_rl_script_trains_a_few_steps(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("gymnasium")
    spec = importlib.util.spec_from_file_location("residual_rl", EXAMPLES / "residual_rl.py")
    assert spec is not None and spec.loader is not None
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert script.main(["--iterations", "2", "--directions", "1", "--max-steps", "40"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(":")[0] for line in lines] == ["iteration 0", "iteration 1"]
