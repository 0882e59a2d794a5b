"""How long `pegbt render` takes: a lock-insertion episode (seed 0, about 5 s of sim time) filmed
at every 8 ms tick (speed 1 at 125 fps) into an .mp4 at 320x240, against the same episode run
unfilmed; also the default GIF (10 fps) and the cost of one frame's parts (the offscreen render,
the overlay). Target (issue 30): seconds, not minutes, with EGL.

    MUJOCO_GL=egl nice python -m benchmarks.render_speed [--repeats 3] [--size 320x240] [--out FILE]

The figures hold for the load beside them: the box is shared (see `machine.load_average`)."""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from benchmarks._common import write_result
from pegbt.core.arguments import frame_size
from pegbt.trees.cli.main import main
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.runs.batch import RunRequest, open_request
from pegbt.trees.watching.overlay import overlay, trace_axes
from pegbt.trees.watching.video import VideoOptions, render_trace
from pegbt.trees.watching.watch import Watch

TREE = str(Path(__file__).resolve().parents[1] / "trees" / "lock_insertion.yaml")
SEED = 0
TICK_FPS = 125.0  # one frame per 8 ms tick at speed 1
PARTS = 200  # frames timed for the per-frame parts


def _median_s(action: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        action()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _frame_parts(width: int, height: int) -> dict[str, float]:
    """ms per frame of the offscreen render and of the overlay, on the episode's first state."""
    from pegbt.sim.cell import MujocoCell
    from pegbt.sim.film import EpisodeCamera

    _, cell = open_request(RunRequest(TREE))
    assert isinstance(cell, MujocoCell)
    episode = cell.episode(SEED)
    watch = Watch()
    try:
        with EpisodeCamera(cell, episode, width, height) as camera:
            pixels = camera.frame()
            start = time.perf_counter()
            for _ in range(PARTS):
                pixels = camera.frame()
            render_ms = (time.perf_counter() - start) / PARTS * 1e3
        axes = trace_axes([], 5.0)
        watch.history.extend((0.008 * i, 1.0, 0.001 * i) for i in range(600))
        start = time.perf_counter()
        for _ in range(PARTS):
            overlay(pixels, watch, axes)
        overlay_ms = (time.perf_counter() - start) / PARTS * 1e3
    finally:
        episode.close()
    return {"render_ms_per_frame": render_ms, "overlay_ms_per_frame": overlay_ms}


def run(argv: Sequence[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--size", type=frame_size, default=(320, 240), metavar="WxH")
    parser.add_argument("--out", help="the JSON result (default benchmarks/results/render_speed.json)")
    args = parser.parse_args(argv)
    os.environ.setdefault("MUJOCO_GL", "egl")  # before the first mujoco import, which the cell's opening makes
    width, height = args.size
    load_before = list(os.getloadavg())
    with tempfile.TemporaryDirectory() as folder:
        trace = Path(folder) / "lock.jsonl"
        assert main(["run", TREE, "--seed", str(SEED), "--trace", str(trace), "--quiet"]) == 0
        tree, cell = open_request(RunRequest(TREE))
        result = run_episode(tree, cell, SEED)
        episode_s = _median_s(lambda: run_episode(tree, cell, SEED), args.repeats)
        films = {}
        for name, suffix, fps in (("mp4_every_tick", ".mp4", TICK_FPS), ("gif_default", ".gif", None)):
            options = VideoOptions("overview", width, height, 1.0, fps)
            out = Path(folder) / f"{name}{suffix}"
            frames: list[int] = []

            def film(out: Path = out, options: VideoOptions = options, frames: list[int] = frames) -> None:
                _, count, difference = render_trace(str(trace), str(out), SEED, options)
                assert not difference, difference
                frames.append(count)

            films[name] = {
                "wall_s": _median_s(film, args.repeats),
                "frames": frames[0],
                "fps": fps or 10.0,
                "bytes": out.stat().st_size,
            }
    summary = {
        "tree": "trees/lock_insertion.yaml",
        "seed": SEED,
        "size": f"{width}x{height}",
        "sim_time_s": result.sim_time_s,
        "ticks": round(result.sim_time_s / 0.008),
        "repeats": args.repeats,
        "mujoco_gl": os.environ.get("MUJOCO_GL"),
        "episode_unfilmed_wall_s": episode_s,
        "films": films,
        **_frame_parts(width, height),
        "load_average_before": load_before,
    }
    path = write_result("render_speed", summary, args.out)
    every = films["mp4_every_tick"]
    print(
        f"{summary['ticks']} ticks ({result.sim_time_s:.2f} s) at {width}x{height}: mp4 of every tick "
        f"{every['wall_s']:.2f} s ({every['frames']} frames), unfilmed episode {episode_s:.2f} s, "
        f"GIF {films['gif_default']['wall_s']:.2f} s; load {load_before}"
    )
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    run()
