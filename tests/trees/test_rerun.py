"""`--rerun`: episodes as a Rerun recording, read back with Rerun's own reader (rerun.chunk's
RrdReader) and held against the trace the same run wrote; the live stream goes to a real
`rerun --save` server on loopback. Nothing is mocked."""

from __future__ import annotations

import gzip
import json
import socket
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

rr = pytest.importorskip("rerun", reason="the rerun extra: pip install 'pegbt[rerun]'")
import pyarrow as pa  # noqa: E402 - rerun-sdk's own dependency, there only with it

from pegbt.trees.cli.main import main  # noqa: E402
from pegbt.trees.engine.runner import run_episode  # noqa: E402
from pegbt.trees.results.trace_file import trace_text  # noqa: E402
from pegbt.trees.results.trace_plot import read_episode  # noqa: E402
from pegbt.trees.runs.batch import RunRequest, open_request  # noqa: E402
from pegbt.trees.watching.rerun_log import TIMELINE, entity  # noqa: E402
from pegbt.trees.watching.scene_trace import SCENE_RECORDS  # noqa: E402
from tests.trees.conftest import free_port  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
LOCK = str(ROOT / "trees" / "lock_insertion.yaml")
VISION = str(ROOT / "trees" / "vision_adjust_insertion.yaml")
RERUN = Path(sys.executable).with_name("rerun")  # the CLI rerun-sdk installs beside the interpreter


def records(trace: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in trace_text(trace).splitlines()]


def chunks(rrd: Path) -> list[Any]:
    (recording,) = rr.chunk.RrdReader(rrd).recordings()  # one recording per batch
    return list(rr.chunk.RrdReader(rrd).stream(store=recording))


def rows(rrd: Path) -> Counter[str]:
    """Rows on the timeline per entity, as Rerun reads the file."""
    counted: Counter[str] = Counter()
    for chunk in chunks(rrd):
        if not chunk.is_static:
            counted[chunk.entity_path.lstrip("/")] += chunk.num_rows
    return counted


def node_status_at(rrd: Path, key: str, node: str, t: float) -> str:
    """The status column of the tree graph for `node` at sim time `t` (the latest row at or
    before it)."""
    best: tuple[int, str] | None = None
    for chunk in chunks(rrd):
        if chunk.entity_path != "/" + entity(key, "tree") or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        times = batch.column(TIMELINE).cast(pa.int64()).to_pylist()
        ids, statuses = batch.column("GraphNodes:node_ids").to_pylist(), batch.column("status").to_pylist()
        for when, nodes, status in zip(times, ids, statuses, strict=True):
            if when <= round(t * 1e9) and (best is None or when >= best[0]):
                best = (when, status[nodes.index(node)])
    assert best is not None
    return best[1]


def trace_status_at(trace: list[dict[str, Any]], seed: int, node: str, t: float) -> str:
    status = "INVALID"
    for record in trace:
        if record.get("type") == "status" and record["seed"] == seed and record["path"] == node and record["t"] <= t:
            status = record["new"]
    return status


@pytest.fixture(scope="module")
def lock_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """Two lock-insertion episodes, with a recording and a compact trace."""
    folder = tmp_path_factory.mktemp("lock")
    rrd, trace = folder / "lock.rrd", folder / "lock.jsonl.gz"
    assert main(["run", LOCK, "--episodes", "2", "--quiet", "--rerun", str(rrd), "--trace", str(trace)]) == 0
    return rrd, trace


def test_each_entity_has_a_sample_per_record_of_the_trace(lock_run) -> None:
    rrd, trace_file = lock_run
    trace, counted = records(trace_file), rows(rrd)
    for seed in (0, 1):
        mine = [r for r in trace if r.get("seed") == seed]
        frames = [r for r in mine if r["type"] == "frame"]
        samples = [r for r in mine if r["type"] == "sample"]
        statuses = [r for r in mine if r["type"] == "status"]
        (scene,) = [r for r in mine if r["type"] == "scene"]
        key = str(seed)
        assert set(scene["moving"]) == {"fixture", "peg"}  # the lock base on its compliant mount, the key
        for body in scene["moving"]:
            assert counted[entity(key, "cell", body)] == len(frames)
        assert counted[entity(key, "cell", "hole", "true")] == len(frames)
        assert counted[entity(key, "cell", "hole", "perceived")] == len(frames)
        for signal in ("force", "torque", "force_norm"):
            assert counted[entity(key, "wrench", signal)] == len(samples)
        assert counted[entity(key, "depth")] == len(samples)
        assert counted[entity(key, "command", "twist")] + counted[entity(key, "command", "wrench")] == sum(
            "command" in f for f in frames
        )
        assert counted[entity(key, "tree", "log")] == len(statuses)
        ticks_with_changes = len({r["t"] for r in statuses})
        assert counted[entity(key, "tree")] == ticks_with_changes + 1  # and the idle tree at the start
        assert counted[entity(key, "blackboard")] == sum(r["type"] == "blackboard" for r in mine)
    static = {c.entity_path for c in chunks(rrd) if c.is_static}
    assert "/" + entity("0", "cell", "fixture", "geom0") in static  # the parts drawn from the model's geoms
    assert "/__properties/episode_1" in static  # each episode's outcome, to filter on


def test_a_nodes_status_at_a_chosen_time_is_the_traces(lock_run) -> None:
    rrd, trace_file = lock_run
    trace = records(trace_file)
    changes = [r for r in trace if r.get("type") == "status" and r["seed"] == 0]
    nodes = {r["path"] for r in changes}
    end = max(r["t"] for r in changes)
    checked = Counter()
    for node in sorted(nodes):
        for t in (0.5 * end, 0.3 * end, 0.9 * end, end + 1.0):
            expected = trace_status_at(trace, 0, node, t)
            assert node_status_at(rrd, "0", node, t) == expected, (node, t)
            checked[expected] += 1
    assert checked["RUNNING"] and checked["SUCCESS"]  # the check saw nodes in more than one state


def test_a_trace_rebuilds_the_same_recording(lock_run, tmp_path, capsys) -> None:
    rrd, trace = lock_run
    rebuilt = tmp_path / "rebuilt.rrd"
    assert main(["report", str(trace), "--rerun", str(rebuilt)]) == 0
    assert "wrote 2 episodes" in capsys.readouterr().out
    assert rows(rebuilt) == rows(rrd)
    assert [p.name for p in tmp_path.iterdir()] == ["rebuilt.rrd"]  # written beside, then moved into place
    one = tmp_path / "one.rrd"
    assert main(["report", str(trace), "--rerun", str(one), "--seed", "1"]) == 0
    assert {path.split("/")[1] for path in rows(one)} == {"1"}


def test_recording_leaves_the_episodes_bit_identical() -> None:
    tree, cell = open_request(RunRequest(LOCK))
    plain, recorded = (run_episode(tree, cell, 3, trace=True, scene=scene) for scene in (False, True))
    mine = plain.to_json() | {"wall_time_s": 0}
    assert recorded.to_json() | {"wall_time_s": 0} == mine
    kept = [r for r in recorded.trace if r["type"] not in SCENE_RECORDS]
    assert kept == plain.trace  # every record a plain trace holds, to the last bit: the scene only adds


def test_a_camera_cell_records_its_frames_with_the_located_hole(tmp_path) -> None:
    rrd, trace_file = tmp_path / "vision.rrd", tmp_path / "vision.jsonl"
    assert main(["run", VISION, "--quiet", "--rerun", str(rrd), "--trace", str(trace_file)]) == 0
    images = [r for r in records(trace_file) if r.get("type") == "image"]
    assert images and images[0]["camera"] == "overhead"
    counted = rows(rrd)
    assert counted[entity("0", "cell", "camera", "overhead")] == len(images)
    assert counted[entity("0", "cell", "camera", "overhead", "holes")] == len(images)
    (holes,) = [c for c in chunks(rrd) if c.entity_path.endswith("/holes")][:1]
    labels = holes.to_record_batch().column("Points2D:labels").to_pylist()[0]
    assert labels == ["true hole", "perceived hole"]


@pytest.mark.filterwarnings("ignore:RRD file has no footer")  # a live stream has no end to put one at
def test_the_recording_streams_live_to_a_viewer_server(tmp_path) -> None:
    port, saved = free_port(), tmp_path / "received.rrd"
    server = subprocess.Popen(
        [str(RERUN), "--bind", "127.0.0.1", "--port", str(port), "--save", str(saved)],
        env={"RERUN_ANALYTICS": "0", "PATH": "/usr/bin:/bin"},
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            with socket.socket() as probe:
                if probe.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.1)
        url = f"rerun+http://127.0.0.1:{port}/proxy"
        args = ["run", LOCK, "--quiet", "--cell-param", "time_limit=1 s", "--rerun-connect", url]
        assert main(args) == 0  # the episode ends on the time limit: what counts is the stream
    finally:
        time.sleep(1.0)  # the server writes what it received as it arrives
        server.terminate()
        server.wait(timeout=30)
    counted = rows(saved)
    assert counted[entity("0", "cell", "peg")] > 100  # 1 s of 8 ms periods
    assert counted[entity("0", "tree")] >= 2


def test_bad_requests_are_one_line(tmp_path, capsys) -> None:
    assert main(["report", str(tmp_path / "missing.jsonl"), "--rerun", str(tmp_path / "x.rrd")]) == 2
    assert "file not found" in capsys.readouterr().err
    assert main(["report", str(tmp_path / "missing.jsonl")]) == 2
    assert "--out FILE, or --rerun OUT.rrd" in capsys.readouterr().err
    empty = tmp_path / "empty.jsonl.gz"
    empty.write_bytes(gzip.compress(b'{"type": "run", "tree": "t", "cell": "c"}\n'))
    assert main(["report", str(empty), "--rerun", str(tmp_path / "x.rrd")]) == 2
    assert "holds no episode" in capsys.readouterr().err
    broken = tmp_path / "broken.jsonl"
    broken.write_text('{"type": "frame", "seed": 0, "t": 0.1, "poses": [[0, 0, 0]], "hole": [0, 0, 0, 1, 0, 0, 0]}\n')
    assert main(["report", str(broken), "--rerun", str(tmp_path / "x.rrd")]) == 2
    assert (
        "broken.jsonl:1:1: not a trace record: frame record poses/0: [0, 0, 0] is too short" in capsys.readouterr().err
    )
    results = tmp_path / "results.json"
    assert main(["run", str(ROOT / "examples" / "logic.yaml"), "--quiet", "--json", str(results)]) == 0
    capsys.readouterr()
    assert main(["report", str(results), "--rerun", str(tmp_path / "x.rrd")]) == 2
    assert "a results file: a recording is made from the run's --trace" in capsys.readouterr().err
    assert not (tmp_path / "x.rrd").exists()


def test_the_compact_trace_reads_as_the_plain_one(lock_run, tmp_path) -> None:
    _, compact = lock_run
    plain = tmp_path / "lock.jsonl"
    plain.write_text(gzip.decompress(compact.read_bytes()).decode())
    assert compact.stat().st_size * 3 < plain.stat().st_size
    for seed in (0, 1):
        a, b = read_episode(compact, seed), read_episode(plain, seed)
        assert (a.statuses, a.samples, a.verdict) == (b.statuses, b.samples, b.verdict)
    cut = tmp_path / "cut.jsonl.gz"  # killed mid-write: the episodes before the last member still read
    data = compact.read_bytes()
    cut.write_bytes(data[: len(data) - 1000])
    assert read_episode(cut, 0).verdict is not None
    assert main(["report", str(compact), "--seed", "1", "--out", str(tmp_path / "one.png")]) == 0


def test_a_tree_on_the_clock_cell_records_the_tree_alone(tmp_path) -> None:
    rrd = tmp_path / "logic.rrd"
    assert main(["run", str(ROOT / "examples" / "logic.yaml"), "--quiet", "--rerun", str(rrd)]) == 0
    counted = rows(rrd)
    assert counted[entity("0", "tree")] >= 2 and counted[entity("0", "tree", "log")] >= 2
    assert not any("/cell/" in path or "/wrench/" in path for path in counted)  # no parts, no sensors


def test_an_arm_cell_moves_every_link(tmp_path) -> None:
    rrd, trace_file = tmp_path / "ur5e.rrd", tmp_path / "ur5e.jsonl"
    tree = str(ROOT / "trees" / "round_hole_insertion.yaml")
    ur5e = ["--cell-param", "embodiment.kind=ur5e", "--cell-param", "time_limit=0.3 s"]
    assert main(["run", tree, *ur5e, "--quiet", "--rerun", str(rrd), "--trace", str(trace_file)]) == 0
    trace = records(trace_file)
    (scene,) = [r for r in trace if r["type"] == "scene"]
    links = [body for body in scene["moving"] if body.startswith("arm_")]
    assert len(links) == 6 and "arm_base" in scene["fixed"]  # the UR5e's six moving links, its base fixed
    frames, counted = sum(r["type"] == "frame" for r in trace), rows(rrd)
    assert all(counted[entity("0", "cell", link)] == frames for link in links)
    assert any(g["shape"] == "capsule" for g in scene["geoms"])


LOGIC = str(ROOT / "examples" / "logic.yaml")


def test_a_viewer_url_is_checked_before_any_work(tmp_path, capsys) -> None:
    results = tmp_path / "r.json"
    with pytest.raises(SystemExit) as bad:
        main(["run", LOGIC, "--quiet", "--json", str(results), "--rerun-connect", "bad"])
    assert bad.value.code == 2
    assert "a viewer's URL starts rerun://" in capsys.readouterr().err
    url = f"rerun+http://127.0.0.1:{free_port()}/proxy"  # nothing listens there
    assert main(["run", LOGIC, "--quiet", "--json", str(results), "--rerun-connect", url]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert "no Rerun viewer listening" in line
    assert list(tmp_path.iterdir()) == []  # refused before any file was made


def test_a_recording_that_fails_to_close_is_a_warning_after_the_results(tmp_path, monkeypatch, capsys) -> None:
    def failing_flush(self: Any, **_: Any) -> None:  # what rerun-sdk raises when a viewer has gone
        raise RuntimeError("gRPC has been unable to connect for 7s")

    monkeypatch.setattr(rr.RecordingStream, "flush", failing_flush)
    results, rrd = tmp_path / "r.json", tmp_path / "x.rrd"
    assert main(["run", LOGIC, "--quiet", "--json", str(results), "--rerun", str(rrd)]) == 0
    assert json.loads(results.read_text())["episodes"]
    assert "warning: the recording: --rerun " in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json", "x.rrd"]  # no temporary left


def test_a_run_that_fails_abandons_its_recording(tmp_path, monkeypatch) -> None:
    from pegbt.trees.cli import main as cli

    def broken(*_: Any, **__: Any) -> None:
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr("pegbt.trees.runs.batch.run_plan", broken)
    with pytest.raises(ZeroDivisionError):
        cli.main(["run", LOGIC, "--quiet", "--rerun", str(tmp_path / "x.rrd")])
    assert list(tmp_path.iterdir()) == []


def test_a_recording_makes_its_folder(tmp_path, capsys) -> None:
    trace = tmp_path / "t.jsonl"
    assert main(["run", LOGIC, "--quiet", "--trace", str(trace)]) == 0
    assert main(["report", str(trace), "--rerun", str(tmp_path / "sub" / "dir" / "x.rrd")]) == 0
    assert (tmp_path / "sub" / "dir" / "x.rrd").is_file()
    (tmp_path / "file").write_text("")
    assert main(["report", str(trace), "--rerun", str(tmp_path / "file" / "x.rrd")]) == 2
    assert "cannot write" in capsys.readouterr().err


def _hostile(tmp_path: Path, name: str, records: list[dict[str, Any]]) -> Path:
    trace = tmp_path / f"{name}.jsonl"
    end = {"type": "episode", "seed": 0, "status": "SUCCESS", "reason": "", "t": 0.1}
    trace.write_text("".join(json.dumps(r) + "\n" for r in [{"type": "run", "tree": "t", "cell": "c"}, *records, end]))
    return trace


def _scene(nodes: list[str], edges: list[list[str]], **more: Any) -> dict[str, Any]:
    return {
        "type": "scene",
        "seed": 0,
        "t": 0.0,
        "guards": [],
        "nodes": [{"path": p, "name": p} for p in nodes],
        "edges": edges,
    } | more


@pytest.mark.parametrize(
    ("name", "records", "message"),
    [
        ("chain", [_scene([f"/n{i}" for i in range(5000)], [[f"/n{i}", f"/n{i + 1}"] for i in range(4999)])], "deeper"),
        ("cycle", [_scene(["/a", "/b", "/c"], [["/a", "/b"], ["/b", "/c"], ["/c", "/b"]])], "two parents"),
        ("loop", [_scene(["/a", "/b"], [["/a", "/b"], ["/b", "/a"]])], "cycle"),
        ("stranger", [_scene(["/a"], [["/a", "/z"]])], "does not name"),
        (
            "poses",
            [
                _scene(["/a"], [], moving=["peg"]),
                {
                    "type": "frame",
                    "seed": 0,
                    "t": 0.0,
                    "hole": [0, 0, 0, 1, 0, 0, 0],
                    "poses": [[0, 0, 0, 1, 0, 0, 0]] * 2,
                },
            ],
            "one per moving body",
        ),
        (
            "wide",
            [{"type": "status", "seed": 0, "t": 0.0, "path": f"/r/n{i}", "new": "RUNNING"} for i in range(10_001)],
            "at most",
        ),
    ],
)
def test_a_hostile_trace_is_one_line(tmp_path, capsys, name, records, message) -> None:
    trace = _hostile(tmp_path, name, records)
    assert main(["report", str(trace), "--rerun", str(tmp_path / "x.rrd")]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert message in line, line
    assert not (tmp_path / "x.rrd").exists()


def test_parent_edges_from_paths_alone() -> None:
    from pegbt.trees.watching.rerun_log import _edges_from_paths

    paths = ["/a", "/a/b", "/a/b/c", "/a/b@guard", "/a/bc"]
    assert _edges_from_paths(paths) == [["/a", "/a/b"], ["/a/b", "/a/b/c"], ["/a/b", "/a/b@guard"], ["/a", "/a/bc"]]
