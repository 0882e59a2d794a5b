"""`pegbt render TRACE --seed S -o out.mp4|out.gif`: a video of one traced episode. The trace's
header names the run (tree, cell, parameters: `request`); the episode of seed S is run again
offscreen (use MUJOCO_GL=egl) and filmed as it ticks, each frame the cell through the chosen
camera with the running node's path, sim time and the force and depth plots over it
(`trees/watching/overlay.py`). The re-run is checked against the trace, status change by status change:
MuJoCo is bit-exact only within one release, and a tree or cell file may have changed since, so
a re-run that went another way is said, with where it first differs.

Frames are taken at `fps` per second of video, `speed` seconds of sim time to one of video, from
the world at each tick (a frame between two ticks shows the earlier); the last frame is held
HOLD_S with the outcome. An mp4 is streamed to ffmpeg (memory stays flat); a GIF is held until it
is written, so its size is bounded harder (GIF_BYTES). imageio (the `pegbt[video]` extra) is
imported only here, and only when a video is written."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import check_outputs, write_with
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.results.trace_plot import TraceEpisode, read_episode
from pegbt.trees.runs.batch import RunRequest, open_request, request_from_record
from pegbt.trees.runs.grid import Grid
from pegbt.trees.watching.overlay import Axes, overlay, trace_axes
from pegbt.trees.watching.watch import Watch

if TYPE_CHECKING:
    from pegbt.sim.cell import MujocoCell
    from pegbt.sim.episode import MujocoEpisode
    from pegbt.sim.film import EpisodeCamera
    from pegbt.trees.results.result import EpisodeResult


@dataclass(frozen=True)
class VideoFormat:
    fps: float  # the default frame rate
    max_fps: float


# a GIF's frame delay is counted in 10 ms and browsers slow anything under 20 ms to 100 ms
FORMATS = {".mp4": VideoFormat(fps=25.0, max_fps=240.0), ".gif": VideoFormat(fps=10.0, max_fps=50.0)}
MAX_FRAMES = 100_000  # an hour of 25 fps video: bounded work for any --speed
GIF_BYTES = 2**29  # raw frames a GIF may hold in memory before it is written (~2300 at 320x240)
HOLD_S = 1.0  # the last frame, with the outcome, held this long


@dataclass(frozen=True)
class VideoOptions:
    camera: str
    width: int
    height: int
    speed: float = 1.0  # sim seconds per video second
    fps: float | None = None  # None: the format's own

    def rate(self, suffix: str) -> float:
        return self.fps if self.fps is not None else FORMATS[suffix].fps


def frame_count(duration: float, speed: float, fps: float) -> int:
    """The frames of an episode of `duration` s of sim time: one per `speed / fps` s from 0,
    then HOLD_S of the last."""
    return math.floor(duration * fps / speed + 1e-9) + 1 + round(HOLD_S * fps)


class Film(Observer["MujocoEpisode"]):
    """Films the episode that `watch` (attached before it) watches into `append(frame)`: a frame
    per `step` s of sim time, taken at the tick that reaches it (a tick that passes several gives
    each the same picture), at most `limit` in all. `frames`: how many it appended."""

    def __init__(
        self, cell: MujocoCell, watch: Watch, options: VideoOptions, fps: float, axes: Axes, limit: int, append: Any
    ) -> None:
        self.cell, self.watch, self.options, self.fps, self.axes, self.append = cell, watch, options, fps, axes, append
        self.step = options.speed / fps
        self.frames = 0
        self.limit = limit - round(HOLD_S * fps)  # the frames before the held last one
        self._camera: EpisodeCamera | None = None
        self._last: np.ndarray | None = None

    def episode_started(self, run: Run[MujocoEpisode]) -> None:
        from pegbt.sim.film import EpisodeCamera

        width, height = self.options.width, self.options.height
        self._camera = EpisodeCamera(self.cell, run.episode, width, height, self.options.camera)
        self._shoot()

    def tick_ended(self, now: float) -> None:
        self._shoot()

    def should_stop(self, run: Run[MujocoEpisode]) -> str | None:
        # the frames were bounded for the traced episode's length: a re-run that would need one
        # more has outlasted it, so parted from the trace already (and is said to); it ends here
        return "the video's frames are done" if self.watch.time >= self.limit * self.step - 1e-9 else None

    def _shoot(self) -> None:
        due = math.floor(self.watch.time / self.step + 1e-9) + 1 - self.frames  # frames whose time has come
        if due <= 0 or self._camera is None:
            return
        self._last = self._camera.frame()
        self._put(overlay(self._last, self.watch, self.axes), due)

    def _put(self, picture: np.ndarray, count: int) -> None:
        for _ in range(count):
            self.append(picture)
        self.frames += count

    def episode_ended(self, run: Run[MujocoEpisode], result: EpisodeResult) -> None:
        if self._last is not None:  # the watch has the outcome now
            self._put(overlay(self._last, self.watch, self.axes), round(HOLD_S * self.fps))
        self.close()

    def close(self) -> None:
        if self._camera is not None:
            self._camera.close()
            self._camera = None


def _writer(path: Path, fps: float) -> Any:
    """imageio's writer for `path`: ffmpeg's H.264 for .mp4 (streamed), Pillow's for .gif."""
    try:
        import imageio.v2 as imageio
    except ImportError:
        raise InputError([Diagnostic(str(path), 0, 0, "videos need imageio: pip install 'pegbt[video]'")]) from None
    if path.suffix.lower() == ".gif":
        # loop forever; Pillow's writer takes the frame time in ms
        return imageio.get_writer(path, mode="I", format="GIF", duration=1000.0 / fps, loop=0)
    return imageio.get_writer(
        path,
        format="FFMPEG",
        mode="I",
        fps=fps,
        codec="libx264",
        pixelformat="yuv420p",  # what every player reads
        macro_block_size=2,  # yuv420p needs even sides; --size asks for them, so nothing is scaled
        ffmpeg_log_level="error",
    )


def _rerun_request(trace: str, episode: TraceEpisode, point: int | None) -> RunRequest:
    """The request the trace's header holds, with the sweep combination `point` applied."""
    header = episode.header
    if "request" not in header:
        message = (
            "the trace's header does not say how it was run (a trace of an older pegbt): run it again with --trace"
        )
        raise InputError([Diagnostic(trace, 1, 1, message)])
    request = request_from_record(header["request"], trace=True)
    grid = header.get("grid")
    if grid and point is not None:  # read_episode refused a sweep's trace without one, or past its grid
        request = RunRequest(**{**request.__dict__, "cell_params": request.cell_params | Grid(grid)[point]})
    return request


def _first_difference(traced: list[dict[str, Any]], rerun: list[dict[str, Any]]) -> str:
    """Where the re-run's status changes first part from the trace's ('' where they agree)."""
    keys = ("t", "path", "old", "new", "reason")
    for index, (theirs, mine) in enumerate(zip(traced, rerun, strict=False)):
        if any(theirs.get(key) != mine.get(key) for key in keys):
            return (
                f"status change {index + 1}: the trace has {theirs['path']} {theirs.get('old')} -> {theirs['new']} "
                f"at {theirs['t']:.3f} s, the re-run {mine['path']} {mine['old']} -> {mine['new']} at {mine['t']:.3f} s"
            )
    if len(traced) != len(rerun):
        return f"the trace has {len(traced)} status changes, the re-run {len(rerun)}"
    return ""


def render_trace(
    trace: str, out: str, seed: int | None, options: VideoOptions, point: int | None = None
) -> tuple[Path, int, str]:
    """Film the episode `seed` (default: the trace's first) of `trace` into `out`. Returns the
    path, the frames written, and '' or a line saying how the re-run differs from the trace."""
    import mujoco

    suffix = Path(out).suffix.lower()
    if suffix not in FORMATS:
        raise InputError([Diagnostic(out, 0, 0, f"-o: cannot write a '{suffix}' video; one of {', '.join(FORMATS)}")])
    fps = options.rate(suffix)
    if not 0 < fps <= FORMATS[suffix].max_fps:
        raise InputError(
            [Diagnostic("--fps", 0, 0, f"a {suffix} video takes 0 to {FORMATS[suffix].max_fps:g} fps, got {fps:g}")]
        )
    check_outputs({"-o": out}, [trace])
    episode = read_episode(trace, seed, point)
    if episode.seed is None or not episode.statuses:
        raise InputError(
            [Diagnostic(trace, 0, 0, "no episode in the trace" + (f" with seed {seed}" if seed is not None else ""))]
        )
    request = _rerun_request(trace, episode, point)
    tree, cell = open_request(request)
    check_outputs({"-o": out}, [trace, *tree.sources])
    from pegbt.sim.cell import MujocoCell

    if not isinstance(cell, MujocoCell):
        raise InputError([Diagnostic(trace, 1, 1, f"cell {cell.name} has no scene to film (a MuJoCo cell has)")])
    from pegbt.sim.film import camera_names, gl_problem

    problem = gl_problem(cell.model)
    if problem:
        where = f"MUJOCO_GL={os.environ.get('MUJOCO_GL', '')}"
        raise InputError([Diagnostic(where, 0, 0, f"cannot render offscreen: {problem}")])

    if options.camera not in camera_names(cell.model):
        known = ", ".join(camera_names(cell.model))
        raise InputError([Diagnostic("--camera", 0, 0, f"no camera {options.camera!r} in cell {cell.name}: {known}")])
    ended = (episode.verdict or {}).get("sim_time_s")
    duration = float(ended) if ended is not None else cell.config.time_limit
    frames = frame_count(duration, options.speed, fps)
    held = frames * options.width * options.height * 3
    if frames > MAX_FRAMES or (suffix == ".gif" and held > GIF_BYTES):
        bound = f"at most {MAX_FRAMES} frames" if frames > MAX_FRAMES else f"at most {GIF_BYTES >> 20} MB of GIF frames"
        message = f"{frames} frames of {options.width}x{options.height}: {bound}; raise --speed, lower --fps or --size"
        raise InputError([Diagnostic(out, 0, 0, message)])

    from pegbt.trees.engine.runner import run_episode

    result: list[EpisodeResult] = []
    watch = Watch()
    film: Film | None = None

    def save(temporary: Path) -> None:
        nonlocal film
        writer = _writer(temporary, fps)
        try:
            film = Film(cell, watch, options, fps, trace_axes(episode.samples, duration), frames, writer.append_data)
            result.append(run_episode(tree, cell, episode.seed or 0, trace=True, observers=[watch, film]))
            if not film.frames:  # the renderer could not start (no GL): the runner made it the episode's end
                raise InputError([Diagnostic(out, 0, 0, f"cannot film the episode: {result[0].reason}")])
        finally:
            if film is not None:
                film.close()
            writer.close()

    path = write_with(out, save)
    rerun = [r for r in result[0].trace if r["type"] == "status"]
    difference = _first_difference(episode.statuses, rerun)
    ended = (result[0].status, result[0].reason)
    if (
        not difference
        and episode.verdict is not None
        and (episode.verdict["status"], episode.verdict["reason"]) != ended
    ):
        difference = f"the trace's episode ended {episode.outcome()}, the re-run's {ended}"
    if difference:
        difference = (
            f"warning: the re-run of seed {episode.seed} differs from {trace} ({difference}); "
            f"the video shows the re-run (MuJoCo {mujoco.__version__}, the tree and cell files as they are now)"
        )
    return path, film.frames if film is not None else 0, difference
