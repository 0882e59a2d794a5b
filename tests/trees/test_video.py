"""`pegbt render`: a traced episode re-run offscreen and written as .gif and .mp4, read back with
imageio; the re-run checked against the trace; bad input one line and exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pegbt.trees.cli.main import main
from pegbt.trees.watching.video import HOLD_S, frame_count

imageio = pytest.importorskip("imageio.v3", reason="pegbt[video] is not installed")

ROOT = Path(__file__).resolve().parents[2]
LOCK = str(ROOT / "trees" / "lock_insertion.yaml")
SECONDS = 1.0  # a short episode: the time limit cuts it off at 1 s


@pytest.fixture(scope="module")
def trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("video") / "lock.jsonl"
    args = ["run", LOCK, "--seed", "2", "--episodes", "2", "--trace", str(path), "--quiet"]
    assert main([*args, "--cell-param", f"time_limit={SECONDS}"]) == 0
    return path


def _render(trace: Path, out: Path, *extra: str) -> None:
    assert main(["render", str(trace), "-o", str(out), "--seed", "3", "--size", "96x72", *extra]) == 0


def test_a_gif_holds_a_frame_per_step_of_sim_time_and_the_held_outcome(trace: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "episode.gif"
    _render(trace, out, "--fps", "10", "--speed", "0.5")
    expected = round(SECONDS * 10 / 0.5) + 1 + round(HOLD_S * 10)  # 0.05 s of sim time a frame, from 0 to 1 s
    assert f"({expected} frames)" in capsys.readouterr().out
    frames = imageio.imread(out, index=None)
    assert frames.shape[1:3] == (72, 96)
    # Pillow folds identical frames into one of longer duration: the durations add up to every frame
    durations = [imageio.immeta(out, index=i)["duration"] for i in range(len(frames))]
    assert sum(durations) == pytest.approx(expected * 100)
    assert imageio.immeta(out, index=0)["loop"] == 0
    assert len({f.tobytes() for f in frames}) > 10, "the picture changes as the episode runs"


def test_an_mp4_holds_every_frame_at_the_rate_asked(trace: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "episode.mp4"
    _render(trace, out, "--fps", "50")
    expected = round(SECONDS * 50) + 1 + round(HOLD_S * 50)
    assert f"({expected} frames)" in capsys.readouterr().out
    frames = imageio.imread(out, plugin="FFMPEG", index=None)
    assert frames.shape == (expected, 72, 96, 3)
    assert imageio.immeta(out, plugin="FFMPEG")["fps"] == pytest.approx(50)
    first, last = frames[0].astype(int), frames[-1].astype(int)
    assert np.abs(first - last).mean() > 1.0, "the arm moved"


def test_an_episode_the_tree_ends_is_filmed_to_its_end_as_traced(tmp_path: Path, capsys) -> None:
    trace = tmp_path / "whole.jsonl"
    assert main(["run", LOCK, "--seed", "0", "--trace", str(trace), "--quiet"]) == 0
    ended = json.loads(trace.read_text().splitlines()[-1])
    assert ended["status"] == "SUCCESS" and ended["sim_time_s"] < 29, "the tree ended it, not the time limit"
    capsys.readouterr()
    assert main(["render", str(trace), "-o", str(tmp_path / "whole.gif"), "--size", "64x48"]) == 0
    captured = capsys.readouterr()
    assert captured.err == "" and f"({frame_count(ended['sim_time_s'], 1.0, 10.0)} frames)" in captured.out


def test_a_rerun_that_parts_from_its_trace_is_said(trace: Path, tmp_path: Path, capsys) -> None:
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    changed = next(r for r in records if r["type"] == "status" and r["seed"] == 3 and r["new"] == "SUCCESS")
    changed["t"] += 0.008  # as if the trace came from another MuJoCo
    altered = tmp_path / "altered.jsonl"
    altered.write_text("".join(json.dumps(r) + "\n" for r in records))
    _render(altered, tmp_path / "episode.gif")
    err = capsys.readouterr().err
    assert "warning: the re-run of seed 3 differs from" in err and changed["path"] in err
    _render(trace, tmp_path / "again.gif")
    assert capsys.readouterr().err == "", "the faithful trace re-runs as it was recorded"


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["-o", "x.avi"], "cannot write a '.avi' video"),
        (["-o", "x.gif", "--camera", "nowhere"], "no camera 'nowhere' in cell inclined_lock: overview"),
        (["-o", "x.gif", "--seed", "99"], "no episode in the trace with seed 99"),
        (["-o", "x.gif", "--size", "33x20"], "each side even"),
        (["-o", "x.gif", "--size", "big"], "expected WIDTHxHEIGHT"),
        (["-o", "x.gif", "--speed", "0"], "a speed above 0"),
        (["-o", "x.gif", "--fps", "60"], "a .gif video takes 0 to 50 fps"),
        (["-o", "x.gif", "--size", "1920x1080", "--speed", "0.001"], "frames of 1920x1080"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(trace: Path, tmp_path: Path, capsys, extra, message) -> None:
    extra = [str(tmp_path / e) if e.startswith("x.") else e for e in extra]
    assert _exit_code(["render", str(trace), *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not list(tmp_path.iterdir()), "nothing written"


def _exit_code(args: list[str]) -> int:
    """`pegbt ARGS`'s exit code, an option's refusal by argparse included."""
    try:
        return main(args)
    except SystemExit as exc:
        return int(exc.code or 0)


def test_a_trace_without_its_request_is_refused(tmp_path: Path, capsys) -> None:
    old = tmp_path / "old.jsonl"
    old.write_text(
        json.dumps({"type": "run", "tree": LOCK, "cell": "inclined_lock"})
        + "\n"
        + json.dumps({"type": "status", "seed": 0, "t": 0.0, "path": "/x", "new": "RUNNING"})
        + "\n"
    )
    assert main(["render", str(old), "-o", str(tmp_path / "x.gif")]) == 2
    assert "does not say how it was run" in capsys.readouterr().err


def test_a_sweeps_trace_names_its_combination(tmp_path: Path, capsys) -> None:
    trace = tmp_path / "sweep.jsonl"
    assert main(["sweep", LOCK, "--grid", "time_limit=[0.3, 0.6]", "--trace", str(trace), "--quiet"]) == 0
    assert main(["render", str(trace), "-o", str(tmp_path / "x.gif")]) == 2
    assert "a sweep's trace: --point 0 to 1 names the combination" in capsys.readouterr().err
    assert main(["render", str(trace), "-o", str(tmp_path / "x.gif"), "--point", "1", "--size", "64x48"]) == 0
    captured = capsys.readouterr()
    assert f"({round(0.6 * 10) + 1 + round(HOLD_S * 10)} frames)" in captured.out and captured.err == ""


def test_a_camera_of_the_cell_films_its_own_view(tmp_path: Path, capsys) -> None:
    trace = tmp_path / "vision.jsonl"
    tree = str(ROOT / "trees" / "vision_adjust_insertion.yaml")
    assert main(["run", tree, "--cell-param", "time_limit=0.2", "--trace", str(trace), "--quiet"]) == 0
    views = {}
    for camera in ("overview", "overhead"):  # the large_hole cell's RGB-D camera, above the plate
        out = tmp_path / f"{camera}.gif"
        assert main(["render", str(trace), "-o", str(out), "--size", "64x48", "--camera", camera]) == 0
        views[camera] = imageio.imread(out, index=0)
    assert capsys.readouterr().err == ""
    assert np.abs(views["overview"].astype(int) - views["overhead"].astype(int)).mean() > 5.0
