"""The `pegbt` command line as a user runs it: exit codes, outputs, files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pegbt.trees.batch import RunRequest, run_batch
from pegbt.trees.cli import main

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")


def test_validate_ok_and_broken(capsys) -> None:
    assert main(["validate", LOGIC]) == 0
    assert "ok" in capsys.readouterr().out
    broken = str(ROOT / "tests/trees/broken/many_errors.yaml")
    assert main(["validate", LOGIC, broken]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(":" in line and "many_errors.yaml:" in line for line in err)


def test_validate_imports_neither_torch_nor_mujoco() -> None:
    code = (
        f"import sys; from trees.cli import main; rc = main(['validate', {LOGIC!r}]);"
        "print(rc, 'torch' in sys.modules, 'mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split()[-3:] == ["0", "False", "False"]


def test_help_does_not_import_torch() -> None:
    code = (
        "import sys\ntry:\n from trees.cli import main; main(['--help'])\n"
        "except SystemExit: pass\nprint('torch' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().endswith("False")


def test_bad_options_and_missing_files_exit_2(capsys) -> None:
    assert main(["validate", "no/such/tree.yaml"]) == 2
    assert "no/such/tree.yaml:1:1: file not found" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exited:
        main(["run", LOGIC, "--episodes", "zero"])
    assert exited.value.code == 2
    assert main(["run", LOGIC, "--param", "paus=1"]) == 2
    assert "--param paus: tree 'logic_demo' has no param 'paus' (did you mean 'pause'?)" in capsys.readouterr().err
    assert main(["run", LOGIC, "--cell-param", "time_limt=3"]) == 2
    assert "did you mean 'time_limit'?" in capsys.readouterr().err


def test_run_writes_json_and_trace(tmp_path, capsys) -> None:
    out, trace = tmp_path / "r.json", tmp_path / "t.jsonl"
    rc = main(["run", LOGIC, "--episodes", "3", "--seed", "5", "--json", str(out), "--trace", str(trace), "--quiet"])
    assert rc == 0
    report = json.loads(out.read_text())
    assert [e["seed"] for e in report["episodes"]] == [5, 6, 7]
    assert report["success_rate"] == 1.0
    episode = report["episodes"][0]
    assert set(episode) == {
        "seed",
        "status",
        "reason",
        "sim_time_s",
        "wall_time_s",
        "stages",
        "fallbacks_entered",
        "peak_force_n",
    }
    assert episode["fallbacks_entered"] == ["/logic_demo/wait_or_recover/recover"]
    assert set(episode["stages"][0]) == {"path", "status", "start_s", "end_s"}
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    assert records[0]["type"] == "run"
    changes = [r for r in records if r["type"] == "status" and r["seed"] == 5]
    timeout = next(r for r in changes if r["path"].endswith("wait_or_recover/Wait") and r["new"] == "FAILURE")
    assert timeout == {
        "seed": 5,
        "type": "status",
        "t": pytest.approx(1.504),
        "path": "/logic_demo/wait_or_recover/Wait",
        "old": "RUNNING",
        "new": "FAILURE",
        "reason": "timeout after 1 s",
    }
    assert "success rate" in capsys.readouterr().out


def test_require_sets_exit_code_1(tree_file) -> None:
    failing = tree_file("skill: Fail")
    assert main(["run", failing, "--require", "50%", "--quiet"]) == 1
    assert main(["run", failing, "--require", "0", "--quiet"]) == 0


def test_workers_give_the_results_of_a_serial_run() -> None:
    request = RunRequest(LOGIC)
    serial = run_batch(request, range(4))
    parallel = run_batch(request, range(4), workers=2)
    strip = [{k: v for k, v in e.to_json().items() if k != "wall_time_s"} for e in serial.episodes]
    assert strip == [{k: v for k, v in e.to_json().items() if k != "wall_time_s"} for e in parallel.episodes]


def test_an_interrupted_batch_keeps_the_episodes_it_finished(tree_file, terminated) -> None:
    path = tree_file("skill: Wait\nwith: {duration: 0.1}")
    finished: list[int] = []

    def ctrl_c_during_the_third(result) -> None:
        finished.append(result.seed)
        if len(finished) == 2:
            raise KeyboardInterrupt

    batch = run_batch(RunRequest(path), range(10, 15), on_result=ctrl_c_during_the_third)
    assert batch.interrupted
    assert [e.seed for e in batch.episodes] == [10, 11]
    # Ctrl-C inside an episode: its running leaves terminate, the batch ends, nothing is lost
    inside = tree_file(
        "parallel:\n  - skill: Probe\n    name: a\n  - skill: Probe\n    with: {interrupt_at: 3}", name="i"
    )
    batch = run_batch(RunRequest(inside), range(3))
    assert batch.interrupted and batch.episodes == []
    assert ("/i/a", "INVALID") in terminated


def test_show_prints_parameters_and_writes_dot(tmp_path, capsys) -> None:
    dot = tmp_path / "t.dot"
    assert main(["show", LOGIC, "--dot", str(dot)]) == 0
    out = capsys.readouterr().out
    assert "wait_or_recover  fallback" in out
    assert "duration=2 s  [timeout 1 s]" in out
    assert "<- " in out and "recover.yaml" in out
    assert dot.read_text().startswith('digraph "logic_demo"')


def test_schema_and_skills(tmp_path, capsys) -> None:
    out = tmp_path / "schema.json"
    assert main(["schema", "--out", str(out)]) == 0
    schema = json.loads(out.read_text())
    names = [
        v["properties"].get("skill", v["properties"].get("condition", {})).get("const")
        for v in schema["$defs"]["node"]["oneOf"]
    ]
    assert {"Wait", "Succeed", "Fail", "SetBlackboard", "CheckBlackboard"} <= set(names)
    assert main(["skills"]) == 0
    listing = capsys.readouterr().out
    assert "Wait" in listing and "duration" in listing and "time" in listing


def test_the_schema_accepts_the_shipped_trees_and_rejects_typos(tmp_path) -> None:
    import jsonschema
    import yaml

    from pegbt.trees.schema import tree_schema

    validator = jsonschema.Draft202012Validator(tree_schema())
    for tree in [ROOT / "examples" / "logic.yaml", *sorted((ROOT / "trees").glob("**/*.yaml"))]:
        errors = list(validator.iter_errors(yaml.safe_load(tree.read_text())))
        assert not errors, f"{tree}: {errors[0].message}"
    typo = yaml.safe_load((ROOT / "tests/trees/broken/unknown_param.yaml").read_text())
    assert list(validator.iter_errors(typo))
