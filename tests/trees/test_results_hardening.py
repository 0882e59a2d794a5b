"""No finished episode is ever lost, no traceback where a message belongs: signals, streaming,
--resume/--replay, output paths, the run's configuration, and bad inputs of report and render.
Signals and exit codes are tested on `pegbt` as a subprocess, as a user meets them."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pegbt.trees.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")
PEGBT = [sys.executable, "-m", "pegbt.trees.cli.main"]
AS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0  # root writes into read-only folders
SLOW = "pegbt: 1\nname: slow\nroot:\n  skill: Wait\n  with: {duration: 20000 s}\n"
LONG = ("--cell-param", "time_limit=20000")  # 2.5 million ticks of the clock cell: many seconds of wall time


def _pegbt(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*PEGBT, *args], capture_output=True, text=True, cwd=cwd, timeout=120)


def _message(done: subprocess.CompletedProcess[str], code: int, text: str) -> None:
    """Exit `code` with `text` in a one-line message and no traceback."""
    assert done.returncode == code, done.stderr
    assert "Traceback" not in done.stderr + done.stdout
    lines = [line for line in done.stderr.splitlines() if text in line]
    assert lines, done.stderr


def _start(tmp_path: Path, *args: str) -> subprocess.Popen[str]:
    tree = tmp_path / "slow.yaml"
    tree.write_text(SLOW)
    return subprocess.Popen(
        [*PEGBT, "run", str(tree), "--quiet", "--json", str(tmp_path / "out.json"), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for(condition, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < end, "timed out"
        time.sleep(0.05)


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _episodes_streamed(tmp_path: Path) -> int:
    partial = tmp_path / "out.json.partial.jsonl"
    return partial.read_text().count('"type": "episode"') if partial.exists() else 0


@pytest.mark.parametrize(
    ("signum", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143), (signal.SIGHUP, 129)], ids=["INT", "TERM", "HUP"]
)
@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_billion_episodes_run_lazily_and_a_signal_keeps_the_finished_ones(tmp_path, signum, code, workers) -> None:
    run = _start(tmp_path, "--episodes", "1000000000", "--cell-param", "time_limit=0.05", "--workers", workers)
    _wait_for(lambda: _episodes_streamed(tmp_path) >= 5)
    workers_of_the_run = _children(run.pid)
    run.send_signal(signum)
    _, err = run.communicate(timeout=60)
    assert run.returncode == code, err
    assert "Traceback" not in err
    results = json.loads((tmp_path / "out.json").read_text())
    assert results["interrupted"] is True and len(results["episodes"]) >= 5
    seeds = [e["seed"] for e in results["episodes"]]
    assert seeds == sorted(set(seeds))
    assert not (tmp_path / "out.json.partial.jsonl").exists()
    _wait_for(lambda: not any(_alive(p) for p in workers_of_the_run), timeout=10)


def test_ctrl_c_with_workers_stops_them_at_once(tmp_path) -> None:
    run = _start(tmp_path, "--episodes", "4", "--workers", "2", *LONG)
    _wait_for(lambda: len(_children(run.pid)) >= 3)  # the resource tracker and two workers
    time.sleep(1.0)
    started = time.monotonic()
    run.send_signal(signal.SIGINT)
    run.communicate(timeout=60)
    assert run.returncode == 130
    assert time.monotonic() - started < 5  # not the many seconds an episode takes


def test_workers_exit_when_their_parent_is_killed(tmp_path) -> None:
    run = _start(tmp_path, "--episodes", "4", "--workers", "2", *LONG)
    _wait_for(lambda: len(_children(run.pid)) >= 3)
    workers = _children(run.pid)
    run.kill()
    run.communicate(timeout=30)
    _wait_for(lambda: not any(_alive(p) for p in workers), timeout=10)


def test_a_worker_killed_fails_its_episodes_only_and_the_batch_goes_on(tmp_path) -> None:
    run = _start(tmp_path, "--episodes", "8", "--workers", "2", "--cell-param", "time_limit=1000")
    _wait_for(lambda: len(_children(run.pid)) >= 3)
    time.sleep(0.5)
    workers = [p for p in _children(run.pid) if "resource_tracker" not in Path(f"/proc/{p}/cmdline").read_text()]
    os.kill(workers[0], signal.SIGKILL)  # as the OOM killer would
    _, err = run.communicate(timeout=120)
    assert run.returncode == 0 and "Traceback" not in err, err
    episodes = json.loads((tmp_path / "out.json").read_text())["episodes"]
    assert [e["seed"] for e in episodes] == list(range(8))
    broken = [e for e in episodes if "the worker process failed" in e["reason"]]
    assert 1 <= len(broken) <= 4  # those in flight; the rest ran in a fresh pool
    assert episodes[-1]["reason"] == "time limit 1000 s reached"


def test_output_paths_are_checked_before_the_first_tick(tmp_path) -> None:
    tree = tmp_path / "t.yaml"
    tree.write_text("pegbt: 1\nname: t\nroot:\n  skill: Wait\n  with: {duration: 0.05 s}\n")
    before = tree.read_text()
    _message(_pegbt("run", str(tree), "--json", str(tmp_path)), 2, "is a directory")
    _message(_pegbt("run", str(tree), "--json", str(tree)), 2, "is an input of this command")
    _message(_pegbt("run", str(tree), "--trace", str(tree)), 2, "is an input of this command")
    same = str(tmp_path / "r.json")
    _message(_pegbt("run", str(tree), "--json", same, "--trace", same), 2, "the same file as --json")
    under_a_file = str(tree / "r.json")  # a place nobody can write, root included
    _message(_pegbt("run", str(tree), "--json", under_a_file), 2, "cannot write here")
    _message(_pegbt("report", LOGIC, "--out", str(tree / "r.png")), 2, "cannot write here")
    assert tree.read_text() == before and not Path(same).exists()


@pytest.mark.skipif(AS_ROOT, reason="root writes into read-only folders")
def test_a_read_only_folder_is_refused_before_the_run(tmp_path) -> None:
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    _message(_pegbt("run", LOGIC, "--json", str(locked / "r.json")), 2, "cannot write here")
    _message(_pegbt("report", LOGIC, "--out", str(locked / "r.png")), 2, "cannot write here")


def test_results_record_the_configuration_with_clean_times(tmp_path) -> None:
    out = tmp_path / "r.json"
    assert main(["run", LOGIC, "--episodes", "2", "--seed", "3", "--json", str(out), "--quiet"]) == 0
    results = json.loads(out.read_text())
    config = results["config"]
    assert config["tree"]["path"] == str(Path(LOGIC).resolve())
    assert len(config["tree"]["sha256"]) == 64 and config["cell"]["path"] is None
    assert (config["seed"], config["episodes"], config["workers"]) == (3, 2, 1)
    assert {"pegbt", "mujoco"} <= set(config["versions"]) and "argv" in config
    assert config["request"]["params"] == {} and config["request"]["cell_params"] == {}
    times = [e["sim_time_s"] for e in results["episodes"]]
    times += [t for e in results["episodes"] for s in e["stages"] for t in (s["start_s"], s["end_s"]) if t is not None]
    assert all(t == round(t, 6) and len(repr(t)) < 12 for t in times)


def test_torch_stays_out_of_the_configuration_unless_the_run_imported_it(tmp_path) -> None:
    out = tmp_path / "r.json"
    code = f"from pegbt.trees.cli.main import main; main(['run', {LOGIC!r}, '--json', {str(out)!r}, '--quiet'])"
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
    assert "torch" not in json.loads(out.read_text())["config"]["versions"]


def _without_wall(results: dict) -> list[dict]:
    return [{k: v for k, v in e.items() if k != "wall_time_s"} for e in results["episodes"]]


def test_resume_runs_only_the_missing_seeds_and_counts_none_twice(tmp_path) -> None:
    out = tmp_path / "r.json"
    assert main(["run", LOGIC, "--episodes", "5", "--seed", "10", "--json", str(out), "--quiet"]) == 0
    whole = json.loads(out.read_text())
    # a batch killed after three episodes: the partial file with a line cut off mid-write
    partial = tmp_path / "r.json.partial.jsonl"
    lines = [json.dumps({"type": "config", "config": whole["config"]})]
    lines += [json.dumps({"type": "episode", "episode": e}) for e in whole["episodes"][:3]]
    partial.write_text("\n".join(lines) + "\n" + lines[-1][:20])
    out.unlink()
    assert main(["run", "--resume", str(out), "--quiet"]) == 0
    resumed = json.loads(out.read_text())
    assert [e["seed"] for e in resumed["episodes"]] == [10, 11, 12, 13, 14]
    assert resumed["episodes"][:3] == whole["episodes"][:3]  # kept, not run again
    assert _without_wall(resumed) == _without_wall(whole)
    assert not partial.exists() and resumed["interrupted"] is False
    assert main(["run", "--resume", str(out), "--quiet"]) == 0  # nothing left: nothing is added
    assert len(json.loads(out.read_text())["episodes"]) == 5
    partial.write_text(lines[0] + "\n")  # another batch broke off: a fresh run must not overwrite it
    _message(_pegbt("run", LOGIC, "--json", str(out)), 2, "holds the episodes of a batch that broke off")
    assert partial.read_text() == lines[0] + "\n"


def test_resume_and_replay_refuse_another_configuration(tmp_path) -> None:
    tree = tmp_path / "t.yaml"
    tree.write_text("pegbt: 1\nname: t\nparams:\n  d: 0.05 s\nroot:\n  skill: Wait\n  with: {duration: '${d}'}\n")
    out = str(tmp_path / "r.json")
    assert main(["run", str(tree), "--episodes", "2", "--json", out, "--quiet"]) == 0
    _message(_pegbt("run", "--resume", out, "--param", "d=1"), 2, "differs in --param")
    _message(_pegbt("run", "--resume", out, "--episodes", "7"), 2, "differs in --episodes")
    _message(_pegbt("run", LOGIC, "--replay", out), 2, "differs in TREE")
    tree.write_text(tree.read_text().replace("0.05 s", "0.06 s"))
    _message(_pegbt("run", "--replay", out), 2, "the tree file changed")
    _message(_pegbt("run", "--resume", out), 2, "the tree file changed")
    _message(_pegbt("run", "--resume", str(tree)), 2, "not a results file")
    _message(_pegbt("run"), 2, "a TREE, or --resume OUT or --replay OUT")


def test_replay_reruns_the_batch_from_its_results_alone(tmp_path) -> None:
    first, again = tmp_path / "a.json", tmp_path / "b.json"
    args = ["run", LOGIC, "--episodes", "3", "--seed", "4", "--param", "pause=0.1", "--json", str(first), "--quiet"]
    assert main(args) == 0
    assert main(["run", "--replay", str(first), "--json", str(again), "--quiet"]) == 0
    a, b = json.loads(first.read_text()), json.loads(again.read_text())
    assert _without_wall(a) == _without_wall(b)
    assert b["config"]["request"]["params"] == {"pause": 0.1}


def test_report_and_render_refuse_what_they_cannot_write(tmp_path) -> None:
    _message(_pegbt("report", LOGIC, "--out", str(tmp_path / "x.bmpq")), 2, "cannot write a '.bmpq' image")
    _message(_pegbt("cell", "render", "round_hole", "--out", str(tmp_path / "x.bmpq")), 2, "'.bmpq'")
    _message(_pegbt("cell", "render", "round_hole", "--out", str(tmp_path)), 2, "is a directory")
    done = _pegbt("cell", "render", "round_hole", "--out", str(tmp_path / "x.png"), "--width", "100000")
    _message(done, 2, "at most 8192 pixels")


def _sample(seed: int, t: float) -> dict:
    return {"type": "sample", "seed": seed, "t": t, "wrench": [0, 0, 1, 0, 0, 0], "tcp": [0, 0, 0], "depth": 0.001}


def test_traces_with_wrong_types_or_binary_content_are_messages(tmp_path) -> None:
    wrong = tmp_path / "wrong.jsonl"
    wrong.write_text(json.dumps(_sample(0, 0.0) | {"t": "soon"}) + "\n")
    _message(
        _pegbt("report", str(wrong), "--out", str(tmp_path / "x.png")), 2, "sample record t: 'soon' is not of type"
    )
    wrong.write_text(json.dumps(_sample(0, 0.0) | {"wrench": [1, 2]}) + "\n")
    _message(
        _pegbt("report", str(wrong), "--out", str(tmp_path / "x.png")), 2, "sample record wrench: [1, 2] is too short"
    )
    wrong.write_text("[1, 2]\n")
    _message(_pegbt("report", str(wrong), "--out", str(tmp_path / "x.png")), 2, "a JSON object")
    binary = tmp_path / "binary.jsonl"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    _message(_pegbt("report", str(binary), "--out", str(tmp_path / "x.png")), 2, "binary content")


def test_a_trace_cut_off_mid_line_plots_its_complete_episodes(tmp_path) -> None:
    trace = tmp_path / "cut.jsonl"
    records = [{"type": "run", "tree": "t.yaml", "cell": "round_hole"}, *(_sample(0, i * 0.008) for i in range(5))]
    trace.write_text("".join(json.dumps(r) + "\n" for r in records) + json.dumps(_sample(1, 0.0))[:25])
    done = _pegbt("report", str(trace), "--out", str(tmp_path / "x.png"))
    assert done.returncode == 0, done.stderr
    assert "the last line is cut off" in done.stderr and "Traceback" not in done.stderr
    assert (tmp_path / "x.png").stat().st_size > 0
