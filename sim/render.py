"""`pegbt cell render`: an offscreen picture of a cell's first episode (use MUJOCO_GL=egl)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image
import mujoco
import numpy as np

from pegbt.sim.cell import MujocoCell


def render_cell(cell: MujocoCell, out_path: str | Path, width: int = 640, height: int = 480, seed: int = 0) -> Path:
    episode = cell.episode(seed)
    model, data = episode.model, episode.data  # the episode's own copy, its fixture where it drew it
    hole = episode.task.true_hole_pose()
    camera = mujoco.MjvCamera()
    camera.lookat[:] = hole.position + np.array([0.0, 0.0, 0.01])
    camera.distance = 3.0 * max(cell.config.fixture.size_x, cell.config.fixture.size_y, 0.08)
    camera.azimuth, camera.elevation = 135.0, -30.0
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    with mujoco.Renderer(model, height, width) as renderer:
        renderer.update_scene(data, camera)
        pixels = renderer.render()
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    matplotlib.image.imsave(out, pixels)
    episode.close()
    return out
