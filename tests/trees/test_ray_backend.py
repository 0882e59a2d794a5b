"""`--backend ray` on a local Ray instance of 2 CPUs (started once for the module, about 3 s):
results identical to a local run, a sweep, a worker killed mid-episode costing only a retry.
Skipped where ray is not installed (`pip install 'pegbt[ray]'`); that pegbt never imports ray
unless asked is checked either way."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from pegbt.trees.cli.main import main
from pegbt.trees.runs.batch import RunRequest, run_batch

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")


def _plain(episodes) -> list[dict]:
    return [{k: v for k, v in e.to_json().items() if k != "wall_time_s"} for e in episodes]


def test_help_validate_and_local_runs_never_import_ray(tmp_path) -> None:
    code = (
        "import sys, contextlib, io\n"
        "from pegbt.trees.cli.main import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    main(['--help'])\n"
        f"assert main(['validate', {LOGIC!r}]) == 0\n"
        f"assert main(['run', {LOGIC!r}, '--quiet', '--workers', '2', '--episodes', '2']) == 0\n"
        "assert 'ray' not in sys.modules, 'ray was imported'\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr


@pytest.fixture(scope="module")
def ray_instance():
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="WARNING")
    yield ray
    ray.shutdown()


def test_ray_results_equal_a_local_run_for_the_same_seeds(ray_instance, tmp_path) -> None:
    request = RunRequest(LOGIC)
    local = run_batch(request, range(3, 9))
    on_ray = run_batch(request, range(3, 9), backend="ray")
    assert _plain(on_ray.episodes) == _plain(local.episodes) and not on_ray.interrupted
    out = tmp_path / "r.json"
    args = ["sweep", LOGIC, "--grid", "time_limit=[0.5, 5]", "--episodes", "3", "--backend", "ray"]
    assert main([*args, "--json", str(out), "--quiet"]) == 0
    results = json.loads(out.read_text())
    assert results["config"]["backend"] == {"name": "ray"}
    assert results["config"]["workers"] == os.cpu_count()  # no --workers: a local instance of every core
    assert [(e["grid"]["time_limit"], e["seed"]) for e in results["episodes"]] == [
        (t, s) for t in (0.5, 5) for s in range(3)
    ]
    assert ray_instance.is_initialized()  # the backend leaves an instance it did not start alone


def _ray_workers_running_an_episode() -> list[int]:
    """Ray names a worker process after the task it runs: `ray::run_job`."""
    out = subprocess.run(["pgrep", "-f", "^ray::run_job"], capture_output=True, text=True).stdout
    return [int(pid) for pid in out.split()]


def test_a_ray_worker_killed_mid_episode_costs_a_retry_not_an_episode(ray_instance, tmp_path) -> None:
    tree = tmp_path / "slow.yaml"
    tree.write_text("pegbt: 1\nname: slow\nroot:\n  skill: Wait\n  with: {duration: 20000 s}\n")
    request = RunRequest(str(tree), cell_params={"time_limit": 200})  # 25,000 ticks: a second or so each
    killed: list[int] = []

    def kill_one() -> None:
        end = time.monotonic() + 60
        while not killed and time.monotonic() < end:
            workers = _ray_workers_running_an_episode()
            if workers:
                os.kill(workers[0], signal.SIGKILL)  # as the OOM killer, or a node going away, would
                killed.append(workers[0])
            time.sleep(0.05)

    killer = threading.Thread(target=kill_one)
    killer.start()
    batch = run_batch(request, range(4), backend="ray")
    killer.join()
    assert killed
    assert [e.seed for e in batch.episodes] == [0, 1, 2, 3]  # each once
    assert {e.reason for e in batch.episodes} == {"time limit 200 s reached"}  # the lost one ran again


def test_the_address_probe_knows_a_ray_head_from_any_other_listener(ray_instance) -> None:
    """A real GCS passes the probe; a listener that is no gRPC server (a web server, here a
    socket that accepts and stays silent) is refused within seconds, where ray.init would
    retry it without end."""
    import socket

    from pegbt.core.diagnostics import InputError
    from pegbt.trees.runs.ray_backend import CONNECT_S, _check_reachable

    _check_reachable(ray_instance.get_runtime_context().gcs_address)
    with socket.create_server(("127.0.0.1", 0)) as silent:
        address = f"127.0.0.1:{silent.getsockname()[1]}"
        started = time.monotonic()
        with pytest.raises(InputError, match="is not a Ray head"):
            _check_reachable(address)
        assert time.monotonic() - started < CONNECT_S + 5
