"""The `pegbt` command line as a user runs it: exit codes, outputs, files."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from py_trees.common import Status

from pegbt.skills.base import Skill
from pegbt.trees.cli.main import main
from pegbt.trees.runs.batch import RunRequest, run_batch

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")
PHYSICS = str(ROOT / "trees" / "round_hole_insertion.yaml")
LOCK = str(ROOT / "trees" / "lock_insertion.yaml")


def test_validate_ok_and_broken(capsys) -> None:
    assert main(["validate", LOGIC]) == 0
    assert "ok" in capsys.readouterr().out
    broken = str(ROOT / "tests/trees/broken/many_errors.yaml")
    assert main(["validate", LOGIC, broken]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(":" in line and "many_errors.yaml:" in line for line in err)


@pytest.mark.parametrize(
    "args",
    [[LOGIC], [PHYSICS], [LOGIC, "--cell", "round_hole"], [LOCK]],
    ids=["logic", "physics tree with its own cell", "--cell round_hole", "lock tree, its classifier loaded"],
)
def test_validate_imports_neither_torch_nor_mujoco(args: list[str]) -> None:
    code = (
        f"import sys; from pegbt.trees.cli.main import main; rc = main(['validate', *{args!r}]);"
        "print(rc, 'torch' in sys.modules, 'mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split()[-3:] == ["0", "False", "False"]


def test_a_lock_insertion_episode_classifies_without_importing_torch() -> None:
    """The lock tree's S3-S5 classify with numpy alone: a whole `pegbt run` episode, in a fresh
    process, leaves torch unimported (it took about 2 s before the first classification)."""
    code = (
        "import sys; from pegbt.trees.cli.main import main\n"
        "from pegbt.skills.contact_state import classifier\n"
        "predict, calls = classifier.ContactStateClassifier.predict, []\n"
        "classifier.ContactStateClassifier.predict = lambda self, w: calls.append(1) or predict(self, w)\n"
        f"rc = main(['run', {LOCK!r}, '--episodes', '1', '--quiet'])\n"
        "print(rc, len(calls) > 0, 'torch' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split()[-3:] == ["0", "True", "False"]


def test_a_bad_contact_state_model_is_a_bad_input_at_its_parameter(tmp_path: Path, capsys) -> None:
    """A model file that is not one is refused when the tree loads, one line naming the option,
    the file and where the tree reads it, exit 2: validate and run alike, before anything ticks."""
    import numpy as np

    bad = tmp_path / "bad.npz"
    np.savez(bad, header=np.array('{"format": "pegbt-contact-state", "version": 2}'))
    for command in ("validate", "run"):
        assert main([command, LOCK, "--param", f"model={bad}"]) == 2
        err = capsys.readouterr().err
        (line,) = err.splitlines()
        assert line.startswith(f"--param model={bad}: Align: model: {bad}: version 2 is not 1 (read at ")
        assert re.search(r"lock_insertion\.yaml:\d+:\d+\)$", line)
        assert "Traceback" not in err


def test_help_lists_the_plugin_commands_and_imports_neither_torch_nor_mujoco() -> None:
    code = (
        "import sys\ntry:\n from pegbt.trees.cli.main import main; main(['--help'])\n"
        "except SystemExit: pass\nprint('torch' in sys.modules, 'mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split()[-2:] == ["False", "False"]
    assert "train" in out and "report" in out  # `train` comes from the pegbt.commands entry point


def test_the_contact_state_command_comes_from_its_entry_point(capsys) -> None:
    from pegbt.trees.cli.main import build_parser
    from pegbt.trees.learning.contact_state.command import train_contact_state_command

    args = build_parser().parse_args(["train", "contact-state", "--epochs", "3", "--cell-param", "time_limit=5"])
    assert args.func is train_contact_state_command
    assert (args.epochs, args.cell_param, args.protocol) == (3, ["time_limit=5"], "both")
    with pytest.raises(SystemExit) as exited:
        main(["train", "contact-state", "--epochs", "0"])
    assert exited.value.code == 2 and "expected at least 1" in capsys.readouterr().err


def test_plugin_commands_run_and_a_broken_one_only_warns(tmp_path, monkeypatch, capsys) -> None:
    from importlib.metadata import EntryPoint

    from pegbt.trees.cli import main as cli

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


def test_validate_refuses_a_camera_cell_tree_that_never_locates_the_hole(capsys) -> None:
    """A camera-perception cell has a hole estimate only once LocateHole has run: a tree
    without it is refused at validate, naming the leaf that provides it."""
    assert main(["validate", PHYSICS, "--cell", "large_hole"]) == 2
    first = capsys.readouterr().err.splitlines()[0]
    assert first.startswith(f"{PHYSICS}:12:7: ApproachHole needs")
    assert first.endswith(
        "lacks a hole estimate (perception); LocateHole provides it: put one in the tree before this leaf"
    )
    vision = str(ROOT / "trees" / "vision_adjust_insertion.yaml")
    assert main(["validate", vision, "--cell", "large_hole"]) == 0


def test_skills_lists_one_line_each_and_shows_family_paper_needs_and_keys_by_name(registry, capsys) -> None:
    mine = registry.with_skills(NeedsTheWorld)
    assert main(["skills"], registry=mine) == 0
    short = capsys.readouterr().out.splitlines()
    assert any(line.startswith("skill Wait (builtin): ") for line in short) and "family: builtin" not in short
    assert len(short) <= len(list(mine.items())) + 3  # one line a leaf, and a footer
    assert main(["skills", "Wait", "NeedsTheWorld", "Probe"], registry=mine) == 0
    listing = capsys.readouterr().out
    assert "skill Wait (builtin)" in listing and "family: builtin" in listing
    facts = [
        f"family: {NeedsTheWorld.__module__}",  # a leaf outside pegbt.skills.leaves: its family is its module
        "paper: 004 Fig. 4, S3",
        "needs: a Cartesian arm, a wrist force/torque sensor and a hole estimate (perception)",
        "reads: contact_height",
        "writes: aligned",
    ]
    assert all(fact in listing.splitlines() for fact in facts), listing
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
    assert main(["skills", "Wait"]) == 0
    listing = capsys.readouterr().out
    assert "Wait" in listing and "duration" in listing and "time" in listing


def test_the_schema_accepts_the_shipped_trees_and_rejects_typos(tmp_path) -> None:
    import jsonschema
    import yaml

    from pegbt.trees.engine.schema import tree_schema

    validator = jsonschema.Draft202012Validator(tree_schema())
    for tree in [ROOT / "examples" / "logic.yaml", *sorted((ROOT / "trees").glob("**/*.yaml"))]:
        errors = list(validator.iter_errors(yaml.safe_load(tree.read_text())))
        assert not errors, f"{tree}: {errors[0].message}"
    typo = yaml.safe_load((ROOT / "tests/trees/broken/unknown_param.yaml").read_text())
    assert list(validator.iter_errors(typo))


PEGBT = [sys.executable, "-m", "pegbt.trees.cli.main"]


def _pegbt(*args: str) -> subprocess.CompletedProcess[str]:
    """`pegbt` as a user runs it, its stdout a pipe (not a terminal), as in a CI log."""
    return subprocess.run([*PEGBT, *args], capture_output=True, text=True, timeout=120)


def test_show_paths_lists_every_node_as_results_and_globs_name_it(tree_file, capsys) -> None:
    assert main(["show", LOGIC, "--paths"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "/logic_demo",
        "/logic_demo/Wait",
        "/logic_demo/wait_or_recover",
        "/logic_demo/wait_or_recover/Wait",
        "/logic_demo/wait_or_recover/recover",
        "/logic_demo/wait_or_recover/recover/Wait",
        "/logic_demo/wait_or_recover/recover/SetBlackboard",
        "/logic_demo/CheckBlackboard",
    ]
    guarded = tree_file(
        "sequence:\n  - skill: Wait\n    with: {duration: 1}\n"
        "    guard: {condition: CheckBlackboard, with: {key: go, equals: true}}\n"
        "    skip_if: {condition: CheckBlackboard, with: {key: go, equals: false}}\n"
        "  - skill: Wait\n    with: {duration: 1}",
        header="blackboard: {go: true}\n",
        name="guarded",
    )
    assert main(["show", guarded, "--paths"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "/guarded",
        "/guarded/Wait",
        "/guarded/Wait@guard",
        "/guarded/Wait@skip_if",
        "/guarded/Wait#2",
    ]


def test_the_first_path_component_is_the_root_nodes_name_which_defaults_to_the_tree_name(tree_file, capsys) -> None:
    named = tree_file("sequence:\n  - skill: Succeed\nname: main", name="my_tree")
    assert main(["show", named, "--paths"]) == 0
    assert capsys.readouterr().out.split() == ["/main", "/main/Succeed"]
    results = Path(named).with_suffix(".json")
    assert main(["run", named, "--quiet", "--json", str(results)]) == 0  # results use the same paths
    assert [s["path"] for s in json.loads(results.read_text())["episodes"][0]["stages"]] == ["/main", "/main/Succeed"]
    capsys.readouterr()
    unnamed = tree_file("sequence:\n  - skill: Succeed", name="my_tree")
    assert main(["show", unnamed, "--paths"]) == 0
    assert capsys.readouterr().out.split() == ["/my_tree", "/my_tree/Succeed"]


def test_skills_name_shows_one_leaf_in_full_in_declared_units(capsys) -> None:
    assert main(["skills", "Insert"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("skill Insert (perturbation)\n")
    assert "skill Wait" not in out  # only the leaf asked for
    # the whole docstring, its lines as written
    assert "001 eq. 26: push along the perceived hole axis, compliant sideways and in tilt so that the\n" in out
    assert "paper: 001 sec. IV.C-D, eq. 16-28" in out
    assert "needs: a Cartesian arm, a wrist force/torque sensor and a hole estimate (perception)" in out
    rows = {line.split()[1]: line for line in out.splitlines() if line.startswith("│ ")}
    assert "3 deg" in rows["max_tilt"] and "[0 rad, 0.5 rad]" in rows["max_tilt"]
    assert "required" in rows["depth"] and "[0 mm, 500 mm]" in rows["depth"]
    assert "[500 N/m, 500 N/m, 0 N/m, 2 N m/rad, 2 N m/rad, 2 N m/rad]" in rows["stiffness"]
    assert main(["skills", "Touch"]) == 0
    assert "writes: contact_height" in capsys.readouterr().out


def test_skills_name_not_registered_is_exit_2_with_a_did_you_mean(capsys) -> None:
    assert main(["skills", "Wait", "Wiat"]) == 2
    captured = capsys.readouterr()
    assert captured.err == "pegbt skills Wiat: no skill or condition named 'Wiat' (did you mean 'Wait'?)\n"
    assert captured.out == ""  # nothing shown before the problem is known


def test_the_skills_listing_shows_whole_summaries_and_values_in_declared_units() -> None:
    done = _pegbt("skills")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    heading = next(line for line in lines if line.startswith("condition NoPersistentWrenchError"))
    assert heading.endswith("has held for `persistence` without a break.")  # one line, the whole sentence
    assert "skill Insert (perturbation): 001 eq. 26: push along the perceived hole axis" in done.stdout
    approach = _pegbt("skills", "ApproachHole").stdout.splitlines()
    tolerance = next(line for line in approach if line.startswith("│ tolerance ") and "C1:" in line)
    assert "0.3 mm" in tolerance and "[0.001 mm, 50 mm]" in tolerance and "0.0003" not in tolerance


def test_cell_params_lists_every_path_with_defaults_in_cell_file_units(capsys) -> None:
    assert main(["cell", "params"]) == 0
    rows = {line.split()[0]: line for line in capsys.readouterr().out.splitlines()[2:]}
    assert "8 ms" in rows["control_period"] and "[1 ms, 100 ms]" in rows["control_period"]
    assert "number (length)" in rows["fixture.hole.size"] and "required" in rows["fixture.hole.size"]
    assert "[80 mm, 80 mm]" in rows["fixture.size"]


def test_cell_params_of_one_cell_shows_its_effective_values(capsys) -> None:
    args = ["cell", "params", "round_hole", "--cell-param", "fixture.tilt=20 deg", "--cell-param", "time_limit=5"]
    assert main(args) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("cell round_hole (") and lines[0].endswith(
        "round_hole.yaml): the values its episodes use"
    )
    values = {path: " ".join(line.split()[1:]) for path, line in ((ln.split()[0], ln) for ln in lines[2:])}
    assert values["fixture.hole.size"].startswith("25.3 mm cell file")  # from the file
    assert values["fixture.tilt"].startswith("20 deg --cell-param")
    assert values["time_limit"].startswith("5 s --cell-param")
    assert values["control_period"].startswith("8 ms default")
    assert main(["cell", "params", "clock", "--cell-param", "time_limit=5"]) == 0
    assert "time_limit      5 s    --cell-param" in capsys.readouterr().out
    assert main(["cell", "params", "round_hole", "--cell-param", "time_limit=-5 s"]) == 2
    assert "time_limit: -5 s is out of range [10 ms, 3600 s]" in capsys.readouterr().err


class Tilts(Skill):
    """Test leaf: fails with a measured tilt that differs from episode to episode."""

    def update(self) -> Status:
        return self.fail(f"tilt {50.5 + 10.25 * (self.ctx.seed % 3):.1f} deg beyond 40 deg")


def test_run_tables_group_failures_with_measured_values_elided(registry, tree_file, capsys) -> None:
    path = tree_file("sequence:\n  - skill: Succeed\n  - skill: Tilts\n    name: S3_Align", name="lock")
    assert main(["run", path, "--episodes", "4", "--quiet"], registry=registry.with_skills(Tilts)) == 0
    out = capsys.readouterr().out
    assert "mean sim time [s]" in out and "mean time [s]" in out  # units in the labels and headers
    failures = out[out.index("\nfailures (") :].splitlines()
    rows = [line for line in failures if "/lock/S3_Align" in line]
    assert len(rows) == 1, failures  # 50.5, 60.8, 71.0, 50.5 deg: one group of four
    assert "tilt <x> deg beyond <x> deg" in rows[0] and rows[0].split("│")[-2].strip() == "4"


def test_failure_groups_keep_numbers_where_they_do_not_differ() -> None:
    from pegbt.trees.results.failures import FailureGroup, group_failures

    groups = group_failures(
        [
            "/lock/S3_Align: tilt 63.2 deg beyond 40 deg",
            "/lock/S3_Align: tilt 71.0 deg beyond 40 deg",
            "/lock/S3_Align: timeout after 4 s",
            "/lock/Wait#2: timeout after 4 s",
            "task: not inserted (true depth 21.30 mm of 22 mm, axes 1.2 deg apart)",
            "task: not inserted (true depth 20.10 mm of 22 mm, axes 0.8 deg apart)",
            "time limit 60 s reached",
        ]
    )
    assert groups == [
        FailureGroup("/lock/S3_Align", "tilt <x> deg beyond <x> deg", 2),
        FailureGroup("", "task: not inserted (true depth <x> mm of <x> mm, axes <x> deg apart)", 2),
        FailureGroup("/lock/S3_Align", "timeout after 4 s", 1),  # node names with digits stay whole
        FailureGroup("/lock/Wait#2", "timeout after 4 s", 1),
        FailureGroup("", "time limit 60 s reached", 1),
    ]


def test_run_tables_do_not_wrap_long_paths_or_titles_in_a_log(tmp_path) -> None:
    name = "a_tree_with_a_name_long_enough_to_pass_eighty_columns_on_its_own_in_a_ci_log"
    deep = "sequence:\n  - sequence:\n      - skill: Fail\n        with: {reason: gave up}\n        name: " + "x" * 60
    tree = tmp_path / f"{name}.yaml"
    indented = "\n".join("  " + line for line in deep.splitlines())
    tree.write_text(f"pegbt: 1\nname: {name}\nroot:\n{indented}\n  name: {name}\n")
    done = _pegbt("run", str(tree), "--quiet")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert any(line.startswith(f"{tree} on clock") for line in lines)  # the title, whole
    leaf = f"/{name}/sequence/{'x' * 60}"
    assert any(leaf in line and "FAILURE 1" in line for line in lines)  # the stage's row, whole
    assert any(leaf in line and "gave up" in line for line in lines)  # the failure's row


def test_the_progress_bar_shows_the_time_left() -> None:
    import io

    from rich.console import Console

    from pegbt.trees.cli.console import episode_progress

    screen = Console(file=io.StringIO(), force_terminal=True, width=120)
    with episode_progress(screen) as progress:
        task = progress.add_task("run", total=10, ok=0)
        progress.update(task, advance=4, ok=3)
        progress.refresh()
    drawn = screen.file.getvalue()
    assert "4/10" in drawn and "3 ok" in drawn and "eta" in drawn


def test_a_summary_is_the_whole_first_sentence_past_citations() -> None:

    class Cited(Skill):
        """Turn the peg as 001 sec. IV.C and 004 eq. 9 say, i.e. Fig. 4's way, over
        several lines. A second sentence.

        A second paragraph."""

    assert Cited.summary() == "Turn the peg as 001 sec. IV.C and 004 eq. 9 say, i.e. Fig. 4's way, over several lines."


def test_a_bad_param_override_is_one_line_naming_the_option(capsys) -> None:
    """`push` feeds two leaves: the wrong dimension is reported once, at --param, with both uses."""
    tree = str(ROOT / "trees" / "round_hole_insertion.yaml")
    assert main(["validate", tree, "--param", "push=10 mm"]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("--param push=10 mm: SpiralSearch: push_force: '10 mm' is a length, expected a force")
    assert line.endswith(f"(read at {tree}:19:26, {tree}:22:21)")


def test_a_batch_on_workers_compiles_no_model_in_the_driver(tmp_path: Path) -> None:
    """The plan knows the cell's name and capabilities from its file: only the workers open it."""
    tree, out = ROOT / "trees" / "round_hole_insertion.yaml", tmp_path / "out.json"
    run = [str(tree), "--workers", "2", "--episodes", "2", "--quiet", "--json", str(out), "--trace", str(out) + ".t"]
    code = (
        "import sys; from pegbt.trees.cli.main import main\n"
        f"code = main(['run', *{run!r}, '--cell-param', 'time_limit=0.1 s'])\n"
        "print(code, 'mujoco' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=600)
    assert done.stdout.split()[-2:] == ["0", "False"], done.stderr
    episodes = json.loads(out.read_text())["episodes"]
    assert [e["seed"] for e in episodes] == [0, 1] and all(e["status"] == "FAILURE" for e in episodes)
    header = json.loads((tmp_path / "out.json.t").read_text().splitlines()[0])
    assert header["cell"] == "round_hole"
