"""Frames of a running MuJoCo episode, for a video (`pegbt render`): one offscreen renderer kept
open for the whole episode (opening one takes a GL context, far longer than a frame), looking
through the free camera `pegbt cell render` uses (`OVERVIEW`) or through a camera of the cell's
model by name. Rendering only reads the episode's state (mjv_updateScene), so the episode filmed
runs as it would unfilmed."""

from __future__ import annotations

import mujoco
import numpy as np

from pegbt.sim.cell import MujocoCell
from pegbt.sim.episode import MujocoEpisode
from pegbt.sim.render import overview_camera

OVERVIEW = "overview"  # the free camera looking at the hole, as `pegbt cell render` shows the cell
# Where EGL has no GPU (Mesa's software renderer) a frame's cost is its shadow map and its
# multisampling: MuJoCo's default 4096 px map and 4x samples took 100 ms a 320x240 frame of the
# lock cell, 1024 px and none 15 ms (benchmarks/render_speed.py). The shadows stay: they show
# how high the peg is above the plate.
SHADOW_PIXELS, SAMPLES = 1024, 0


def camera_names(model: mujoco.MjModel) -> list[str]:
    """The cameras a film of the cell's episodes may look through: OVERVIEW, then the model's
    own, by name."""
    named = (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, index) for index in range(model.ncam))
    return [OVERVIEW, *(name for name in named if name)]


def gl_problem(model: mujoco.MjModel) -> str:
    """Why MuJoCo cannot render offscreen here ('' when it can): no GL library for MUJOCO_GL."""
    try:
        mujoco.Renderer(model, 32, 32).close()
    except Exception as exc:  # noqa: BLE001 - whatever the GL binding raises is the reason
        return f"{type(exc).__name__}: {exc}"
    return ""


class EpisodeCamera:
    """Pictures of `episode` now, `width` x `height` pixels, through the camera named `camera`
    (a ValueError naming those there are for a name the episode has not). Close it (or use it as
    a context manager) to free the GL context."""

    def __init__(
        self, cell: MujocoCell, episode: MujocoEpisode, width: int, height: int, camera: str = OVERVIEW
    ) -> None:
        names = camera_names(episode.model)
        if camera not in names:
            raise ValueError(f"no camera {camera!r} in cell {cell.name}: {', '.join(names)}")
        model = episode.model
        self._data = episode.data
        self._camera: mujoco.MjvCamera | int = (
            overview_camera(cell, episode)
            if camera == OVERVIEW
            else mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        )
        # the episode's own copy of the model: its look changes, never its physics
        model.vis.quality.shadowsize = min(model.vis.quality.shadowsize, SHADOW_PIXELS)
        model.vis.quality.offsamples = SAMPLES
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        self._renderer = mujoco.Renderer(model, height, width)

    def __enter__(self) -> EpisodeCamera:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    def frame(self) -> np.ndarray:
        """The picture now, (height, width, 3) uint8."""
        self._renderer.update_scene(self._data, self._camera)
        return self._renderer.render()

    def close(self) -> None:
        self._renderer.close()
