"""`pegbt sweep`: every combination of a grid of cell parameters into one results file, the
combination recorded per episode, bad grids refused before anything runs, resume counting each
(combination, seed) once; and the batch loop that every backend shares, retrying lost episodes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pegbt.core.diagnostics import InputError
from pegbt.trees.cli.main import main
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.runs.batch import Job, RunRequest, WorkerLost, _stream
from pegbt.trees.runs.grid import Grid

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")
GRID = ["--grid", "time_limit=[0.5, 5]", "--grid", "control_period=[8 ms, 16 ms]"]


def _sweep(out: Path, *more: str) -> int:
    return main(["sweep", LOGIC, *GRID, "--episodes", "2", "--seed", "7", "--json", str(out), "--quiet", *more])


def _without_wall(results: dict) -> list[dict]:
    return [{k: v for k, v in e.items() if k != "wall_time_s"} for e in results["episodes"]]


def test_a_sweep_runs_every_combination_and_records_it_per_episode(tmp_path, capsys) -> None:
    out = tmp_path / "sweep.json"
    assert _sweep(out) == 0
    results = json.loads(out.read_text())
    assert results["config"]["grid"] == {"time_limit": [0.5, 5], "control_period": ["8 ms", "16 ms"]}
    combos = [(e["grid"]["time_limit"], e["grid"]["control_period"], e["seed"]) for e in results["episodes"]]
    assert combos == [(t, p, s) for t in (0.5, 5) for p in ("8 ms", "16 ms") for s in (7, 8)]
    reasons = {e["grid"]["time_limit"]: e["reason"] for e in results["episodes"] if e["status"] != "SUCCESS"}
    assert reasons == {0.5: "time limit 0.5 s reached"}  # the combination reached the cell
    assert "sweep: success per combination" in capsys.readouterr().out
    plain = tmp_path / "plain.json"
    assert main(["run", LOGIC, "--json", str(plain), "--quiet"]) == 0
    assert "grid" not in json.loads(plain.read_text())["episodes"][0]  # a plain run's records are as they were


def test_a_sweep_on_workers_equals_the_serial_sweep(tmp_path) -> None:
    serial, pool = tmp_path / "a.json", tmp_path / "b.json"
    assert _sweep(serial) == 0 and _sweep(pool, "--workers", "2") == 0
    assert _without_wall(json.loads(serial.read_text())) == _without_wall(json.loads(pool.read_text()))


def test_bad_grids_are_refused_before_anything_runs(tmp_path, capsys) -> None:
    out = tmp_path / "r.json"
    cases = [
        (
            ["--grid", "time_limt=[1, 2]"],
            "--grid time_limt: no cell parameter 'time_limt' (did you mean 'time_limit'?)",
        ),
        (["--grid", "time_limit=3"], "--grid time_limit=3: expected PATH=[value, ...]"),
        (["--grid", "time_limit=[]"], "expected PATH=[value, ...]"),
        (["--grid", "time_limit=[1, -2]"], "--grid time_limit=-2: time_limit: -2 is out of range"),
        (["--grid", "time_limit=[1]", "--grid", "time_limit=[2]"], "swept by an earlier --grid"),
        (["--grid", "time_limit=[1]", "--cell-param", "time_limit=2"], "also given as --cell-param"),
        ([], "--grid: a sweep needs at least one --grid"),
    ]
    for grid, message in cases:
        assert main(["sweep", LOGIC, *grid, "--json", str(out), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err
    done = main(["sweep", LOGIC, "--cell", "round_hole", "--grid", "peg.frction=[0.2]", "--quiet"])
    assert done == 2 and "did you mean 'random.friction'" in capsys.readouterr().err
    assert not out.exists() and not Path(f"{out}.partial.jsonl").exists()


def test_resume_counts_each_combination_and_seed_once(tmp_path) -> None:
    out = tmp_path / "r.json"
    assert _sweep(out) == 0
    whole = json.loads(out.read_text())
    partial = tmp_path / "r.json.partial.jsonl"  # broke off after 3 of 8, a line cut mid-write
    lines = [json.dumps({"type": "config", "config": whole["config"]})]
    lines += [json.dumps({"type": "episode", "episode": e}) for e in whole["episodes"][:3]]
    partial.write_text("\n".join(lines) + "\n" + lines[-1][:30])
    out.unlink()
    assert main(["sweep", "--resume", str(out), "--quiet"]) == 0
    resumed = json.loads(out.read_text())
    assert resumed["episodes"][:3] == whole["episodes"][:3] and _without_wall(resumed) == _without_wall(whole)
    assert main(["run", "--resume", str(out), "--quiet"]) == 0  # nothing left: nothing added
    assert len(json.loads(out.read_text())["episodes"]) == 8
    assert main(["sweep", "--resume", str(out), "--grid", "time_limit=[1]", "--quiet"]) == 2


class _Flaky:
    """A backend whose episodes are lost with their worker the first `losses[seed]` times."""

    retries = 2

    def __init__(self, losses: dict[int, int]) -> None:
        self.losses, self.running, self.submitted = dict(losses), {}, []

    def slots(self) -> int:
        return 2

    def submit(self, job: Job) -> int:
        handle = len(self.submitted)
        self.submitted.append(job.seed)
        self.running[handle] = job
        return handle

    def wait(self, handles):
        return [min(handles)]

    def result(self, handle: int) -> EpisodeResult:
        job = self.running.pop(handle)
        if self.losses.get(job.seed, 0) > 0:
            self.losses[job.seed] -= 1
            raise WorkerLost("the worker was lost")
        return EpisodeResult(job.seed, "SUCCESS", "", 1.0, 0.0)

    def kill(self, handles) -> None:
        raise AssertionError("nothing to kill")

    def close(self) -> None:
        self.closed = True


def test_the_batch_loop_runs_a_lost_episode_again_and_counts_it_once() -> None:
    backend = _Flaky({1: 1, 3: 5})  # seed 1 is lost once, seed 3 more often than it may be
    jobs = (Job(RunRequest("t.yaml"), seed) for seed in range(5))
    results = list(_stream(backend, jobs))
    assert sorted(r.seed for r in results) == [0, 1, 2, 3, 4]
    by_seed = {r.seed: r for r in results}
    assert by_seed[1].status == "SUCCESS"
    assert by_seed[3].status == "FAILURE" and by_seed[3].reason == "error: the worker was lost (3 attempts)"
    assert backend.submitted.count(1) == 2 and backend.submitted.count(3) == 3 and backend.closed


def test_a_grid_varies_the_last_path_fastest_and_knows_each_combination_s_place() -> None:
    grid = Grid({"a": [1, 2], "b": ["x", "y"]})
    assert list(grid) == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 2, "b": "x"}, {"a": 2, "b": "y"}]
    assert [grid.place(point) for point in grid] == [0, 1, 2, 3]
    assert grid.place({"a": 3, "b": "x"}) is None and grid.place({"a": 1}) is None
    assert list(Grid({})) == [] and len(Grid({})) == 0


def test_a_huge_grid_is_never_materialised_and_is_refused_by_its_size() -> None:
    """10 paths x 10 values: 10^10 combinations, computed at once (today: 3.8 GB, then MemoryError)."""
    grid = Grid({f"p{i}": list(range(10)) for i in range(10)})
    assert len(grid) == 10**10
    assert grid[-1] == {f"p{i}": 9 for i in range(10)} and grid.place(grid[123_456_789]) == 123_456_789
    with pytest.raises(InputError, match=r"10 x 10 x .* = 10,000,000,000 combinations, more than the limit"):
        grid.refuse_beyond()


def test_a_value_given_twice_is_refused() -> None:
    with pytest.raises(InputError, match=r"--grid a: the value 1 is given twice"):
        Grid({"a": [1, 2, 1]})


def test_a_combination_the_cell_refuses_only_as_a_whole_fails_its_own_episodes(tmp_path) -> None:
    """Each swept value passes alone; together a 10 mm peg and a 6 mm tip chamfer do not fit.
    The sweep starts at once and that combination's episodes fail with the cell's reason."""
    from pegbt.trees.runs.batch import run_job

    point = {"peg.size": "10 mm", "peg.chamfer": "6 mm"}
    request = RunRequest(str(ROOT / "trees" / "round_hole_insertion.yaml"), cell_params=point)
    result = run_job(Job(request, seed=0, point=point))
    assert result.status == "FAILURE" and result.grid == point
    assert result.reason.startswith("error: cannot open this combination: chamfer 6 mm does not fit the 10 mm peg")


def test_a_value_refused_alone_is_accepted_when_another_swept_value_makes_it_fit(tmp_path) -> None:
    """A 28 mm peg does not fit the cell's 25.3 mm hole, but the sweep's 30 and 35 mm holes take it."""
    out = tmp_path / "s.json"
    grid = ["--grid", 'fixture.hole.size=["30 mm", "35 mm"]', "--grid", 'peg.size=["28 mm"]']
    args = ["sweep", str(ROOT / "trees" / "round_hole_insertion.yaml"), *grid, "--episodes", "1"]
    assert main([*args, "--quiet", "--json", str(out)]) == 0
    assert len(json.loads(out.read_text())["episodes"]) == 2
    assert main(["sweep", str(ROOT / "trees" / "round_hole_insertion.yaml"), "--grid", 'peg.size=["28 mm"]']) == 2
