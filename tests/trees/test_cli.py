"""The `pegbt` command line as a user runs it: exit codes, outputs, files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from py_trees.common import Status

from pegbt.skills.base import Skill
from pegbt.trees.batch import RunRequest, run_batch
from pegbt.trees.cli import main

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")
PHYSICS = str(ROOT / "trees" / "round_hole_insertion.yaml")


def test_validate_ok_and_broken(capsys) -> None:
    assert main(["validate", LOGIC]) == 0
    assert "ok" in capsys.readouterr().out
    broken = str(ROOT / "tests/trees/broken/many_errors.yaml")
    assert main(["validate", LOGIC, broken]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(":" in line and "many_errors.yaml:" in line for line in err)


@pytest.mark.parametrize(
    "args",
    [[LOGIC], [PHYSICS], [LOGIC, "--cell", "round_hole"]],
    ids=["logic", "physics tree with its own cell", "--cell round_hole"],
)
def test_validate_imports_neither_torch_nor_mujoco(args: list[str]) -> None:
    code = (
        f"import sys; from pegbt.trees.cli import main; rc = main(['validate', *{args!r}]);"
        "print(rc, 'torch' in sys.modules, 'mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split()[-3:] == ["0", "False", "False"]


def test_help_lists_the_plugin_commands_and_imports_neither_torch_nor_mujoco() -> None:
    code = (
        "import sys\ntry:\n from pegbt.trees.cli import main; main(['--help'])\n"
        "except SystemExit: pass\nprint('torch' in sys.modules, 'mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split()[-2:] == ["False", "False"]
    assert "train" in out and "report" in out  # `train` comes from the pegbt.commands entry point


def test_the_contact_state_command_comes_from_its_entry_point(capsys) -> None:
    from pegbt.trees.cli import build_parser
    from pegbt.trees.learning.contact_state.command import train_contact_state_command

    args = build_parser().parse_args(["train", "contact-state", "--epochs", "3", "--cell-param", "time_limit=5"])
    assert args.func is train_contact_state_command
    assert (args.epochs, args.cell_param, args.protocol) == (3, ["time_limit=5"], "both")
    with pytest.raises(SystemExit) as exited:
        main(["train", "contact-state", "--epochs", "0"])
    assert exited.value.code == 2 and "expected at least 1" in capsys.readouterr().err


def test_plugin_commands_run_and_a_broken_one_only_warns(tmp_path, monkeypatch, capsys) -> None:
    from importlib.metadata import EntryPoint

    from pegbt.trees import cli

    (tmp_path / "pegbt_test_command.py").write_text(
        "def add(subparsers):\n"
        "    hello = subparsers.add_parser('hello', help='say hello')\n"
        "    hello.add_argument('--name', default='world')\n"
        "    hello.set_defaults(func=lambda args: print(f'hello {args.name}') or 0)\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    plugins = [
        EntryPoint("broken", "pegbt_no_such_module:add", cli.COMMANDS_GROUP),
        EntryPoint("hello", "pegbt_test_command:add", cli.COMMANDS_GROUP),
    ]
    monkeypatch.setattr(cli, "entry_points", lambda group: plugins if group == cli.COMMANDS_GROUP else [])
    with pytest.warns(UserWarning, match="cannot add the commands of broken"):
        assert main(["hello", "--name", "pegbt"]) == 0
    assert capsys.readouterr().out == "hello pegbt\n"
    with pytest.warns(UserWarning):
        assert main(["validate", LOGIC]) == 0  # the built-in commands are all there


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
        "tree_status",
    }
    assert episode["tree_status"] == "SUCCESS"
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


def test_an_interrupted_batch_keeps_the_episodes_it_finished(registry, tree_file, terminated) -> None:
    path = tree_file("skill: Wait\nwith: {duration: 0.1}")
    finished: list[int] = []

    def ctrl_c_during_the_third(result) -> None:
        finished.append(result.seed)
        if len(finished) == 2:
            raise KeyboardInterrupt

    batch = run_batch(RunRequest(path), range(10, 15), on_result=ctrl_c_during_the_third, registry=registry)
    assert batch.interrupted
    assert [e.seed for e in batch.episodes] == [10, 11]
    # Ctrl-C inside an episode: its running leaves terminate, the batch ends, nothing is lost
    inside = tree_file(
        "parallel:\n  - skill: Probe\n    name: a\n  - skill: Probe\n    with: {interrupt_at: 3}", name="i"
    )
    batch = run_batch(RunRequest(inside), range(3), registry=registry)
    assert batch.interrupted and batch.episodes == []
    assert ("/i/a", "INVALID") in terminated


class NeedsTheWorld(Skill):
    """Test leaf: needs an arm, a wrist sensor and perception."""

    needs = frozenset({"arm", "wrist", "perception"})
    paper = "004 Fig. 4, S3"
    reads = ("contact_height",)
    writes = ("aligned",)
    defaults = {"contact_height": 0.0}

    def update(self) -> Status:
        return Status.SUCCESS


def test_validate_checks_the_needs_of_each_tree_against_the_cell(registry, tree_file, capsys) -> None:
    mine = registry.with_skills(NeedsTheWorld)
    path = tree_file("sequence:\n  - skill: Probe\n  - skill: NeedsTheWorld")
    assert main(["validate", path], registry=mine) == 0  # no cell named: nothing to check against
    assert main(["validate", path, "--cell", "round_hole"], registry=mine) == 0
    assert f"ok  {path}  (3 nodes, cell round_hole)" in capsys.readouterr().out
    assert main(["validate", path, "--cell", "clock"], registry=mine) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"{path}:6:7: NeedsTheWorld needs a Cartesian arm, a wrist force/torque sensor and "
        "a hole estimate (perception), but cell 'clock' has none of them"
    ]
    own = tree_file("skill: NeedsTheWorld", header="cell: clock\n", name="own")  # the tree's own cell
    assert main(["validate", own], registry=mine) == 2
    assert "but cell 'clock' has none of them" in capsys.readouterr().err
    assert main(["validate", path, "--cell", "round_hol"], registry=mine) == 2
    assert "no cell named 'round_hol' (did you mean 'round_hole'?)" in capsys.readouterr().err


def test_run_refuses_a_tree_the_cell_cannot_serve_before_any_episode(registry, tree_file, capsys) -> None:
    mine = registry.with_skills(NeedsTheWorld)
    path = tree_file("skill: NeedsTheWorld")
    assert main(["run", path, "--quiet", "--workers", "2", "--episodes", "2"], registry=mine) == 2
    assert "NeedsTheWorld needs a Cartesian arm" in capsys.readouterr().err


def test_skills_shows_family_paper_needs_and_keys(registry, capsys) -> None:
    assert main(["skills"], registry=registry.with_skills(NeedsTheWorld)) == 0
    listing = capsys.readouterr().out
    assert "skill Wait (builtin)" in listing and "family: builtin" in listing
    assert (
        f"family: {NeedsTheWorld.__module__}; paper: 004 Fig. 4, S3; needs: a Cartesian arm, a wrist force/torque "
        "sensor and a hole estimate (perception); reads: contact_height; writes: aligned"
    ) in " ".join(listing.split())  # a leaf outside pegbt.skills.leaves: its family is its module
    assert "skill Probe (" in listing  # the test registry's own leaf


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
