"""Every results file read back is validated whole (issue 26, section 3): the versioned JSON
Schema, then the seeds within the recorded batch and the combinations within its grid; a
tampered file is refused with one line, never half used; --resume checks every file the tree
read, includes too, and takes the partial file's name as well as OUT's."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pegbt.trees.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
LOGIC = ROOT / "examples" / "logic.yaml"


@pytest.fixture
def results(tmp_path: Path) -> Path:
    out = tmp_path / "out.json"
    assert main(["run", str(LOGIC), "--episodes", "3", "--json", str(out), "--quiet"]) == 0
    return out


def _tampered(results: Path, change) -> Path:
    data = json.loads(results.read_text())
    change(data)
    results.write_text(json.dumps(data))
    return results


def _set(key: str, value):
    return lambda data: data["episodes"][0].__setitem__(key, value)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (_set("seed", 999), "episodes/0: seed 999 is outside the batch 0-2"),
        (_set("sim_time_s", "1.0"), "episodes/0/sim_time_s: '1.0' is not of type 'number'"),
        (_set("reason", 7), "episodes/0/reason: 7 is not of type 'string'"),
        (_set("status", "SUCCEEDED"), "episodes/0/status: 'SUCCEEDED' is not one of"),
        (lambda data: data["config"].pop("cell"), "config: 'cell' is a required property"),
        (lambda data: data["config"].__setitem__("seed", -1), "config/seed: -1 is less than the minimum of 0"),
        (_set("grid", {"time_limit": 5}), "episodes/0: a combination in a batch without a grid"),
    ],
)
def test_a_tampered_results_file_is_refused_whole(results, capsys, change, message) -> None:
    _tampered(results, change)
    for command in (
        ["report", str(results), "--out", str(results.with_suffix(".html"))],
        ["run", "--resume", str(results)],
    ):
        capsys.readouterr()
        assert main(command) == 2
        err = capsys.readouterr().err
        assert f"{results}: not a results file pegbt wrote: {message}" in err, err
    assert not results.with_suffix(".html").exists()


def test_infinite_times_are_refused_not_read_as_floats(results, capsys) -> None:
    results.write_text(results.read_text().replace('"sim_time_s": ', '"sim_time_s": Infinity, "was": ', 1))
    assert main(["report", str(results), "--out", str(results.with_suffix(".md"))]) == 2
    assert "Infinity is not a JSON number" in capsys.readouterr().err


def test_resume_refuses_a_batch_whose_include_changed(tmp_path, capsys) -> None:
    part = tmp_path / "part.yaml"
    part.write_text("pegbt: 1\nname: part\nroot:\n  skill: Wait\n  with: {duration: 0.1 s}\n")
    tree = tmp_path / "tree.yaml"
    tree.write_text("pegbt: 1\nname: whole\nroot:\n  include: part.yaml\n")
    out = tmp_path / "out.json"
    assert main(["run", str(tree), "--episodes", "2", "--json", str(out), "--quiet"]) == 0
    assert str(part.resolve()) in json.loads(out.read_text())["config"]["sources"]
    part.write_text(part.read_text().replace("0.1 s", "0.2 s"))
    capsys.readouterr()
    assert main(["run", "--resume", str(out), "--quiet"]) == 2
    assert f"{part.resolve()}: the source file changed since the results were written" in capsys.readouterr().err


def test_resume_takes_the_partial_file_s_name(results) -> None:
    whole = json.loads(results.read_text())
    lines = [json.dumps({"type": "config", "config": whole["config"]})]
    lines += [json.dumps({"type": "episode", "episode": e}) for e in whole["episodes"][:1]]
    partial = Path(f"{results}.partial.jsonl")
    partial.write_text("\n".join(lines) + "\n")
    results.unlink()
    assert main(["run", "--resume", str(partial), "--quiet"]) == 0
    assert [e["seed"] for e in json.loads(results.read_text())["episodes"]] == [0, 1, 2]
    assert not partial.exists()


def test_the_schema_pegbt_prints_accepts_what_pegbt_writes(results, tmp_path) -> None:
    import jsonschema

    schema_file = tmp_path / "schema.json"
    assert main(["schema", "--results", "--out", str(schema_file)]) == 0
    jsonschema.validate(json.loads(results.read_text()), json.loads(schema_file.read_text()))


def test_a_trace_pegbt_writes_passes_its_schema_and_a_tampered_one_does_not(tmp_path, capsys) -> None:
    from pegbt.trees.results.results_schema import TRACE_FORMAT, trace_record_problem

    trace = tmp_path / "t.jsonl"
    assert main(["run", str(LOGIC), "--episodes", "2", "--trace", str(trace), "--quiet"]) == 0
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    assert records[0]["type"] == "run" and records[0]["format"] == TRACE_FORMAT
    assert all(trace_record_problem(r) == "" for r in records)
    status = next(r for r in records if r["type"] == "status")
    assert trace_record_problem(status | {"seed": -3}) == "status record seed: -3 is less than the minimum of 0"
    assert "is not one of" in trace_record_problem(status | {"new": "DONE"})
    assert trace_record_problem({**records[0], "format": 9}) == f"run record format: {TRACE_FORMAT} was expected"
    trace.write_text(json.dumps(status).replace('"t": ', '"t": NaN, "was": ', 1) + "\n")
    assert main(["report", str(trace), "--out", str(tmp_path / "x.png")]) == 2
    assert "NaN is not a JSON number" in capsys.readouterr().err


def test_a_batch_that_broke_off_before_its_first_episode_resumes(results) -> None:
    whole = json.loads(results.read_text())
    partial = Path(f"{results}.partial.jsonl")
    partial.write_text(json.dumps({"type": "config", "config": whole["config"]}) + "\n")
    results.unlink()
    assert main(["run", "--resume", str(results), "--quiet"]) == 0
    assert [e["seed"] for e in json.loads(results.read_text())["episodes"]] == [0, 1, 2]


def test_whole_floats_are_not_integers_in_a_results_file(results, capsys) -> None:
    _tampered(results, lambda data: data["config"].update(seed=0.0, episodes=3.0))
    assert main(["run", "--replay", str(results), "--quiet"]) == 2
    assert "config/episodes: 3.0 is not of type 'integer'" in capsys.readouterr().err


def test_a_fifo_among_the_recorded_sources_is_refused_not_read(results, tmp_path, capsys) -> None:
    import os

    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    _tampered(results, lambda data: data["config"]["sources"].update({str(fifo): "0" * 64}))
    assert main(["run", "--replay", str(results), "--quiet"]) == 2
    assert f"{fifo}: the source file of the results: not a regular file (a FIFO)" in capsys.readouterr().err


def test_a_batch_whose_root_was_skipped_resumes(tmp_path) -> None:
    skip = "skip_if: {condition: CheckBlackboard, with: {key: f, equals: 1}}"
    tree = tmp_path / "skipped.yaml"
    tree.write_text(f"pegbt: 1\nname: skipped\nblackboard: {{f: 1}}\nroot:\n  skill: Fail\n  {skip}\n")
    out = tmp_path / "out.json"
    assert main(["run", str(tree), "--cell", "clock", "--episodes", "2", "--json", str(out), "--quiet"]) == 0
    assert {e["status"] for e in json.loads(out.read_text())["episodes"]} == {"SKIPPED"}
    # the episode status the runner writes is one the schema reads back
    assert main(["run", "--resume", str(out), "--quiet"]) == 0
