"""`pegbt cell render`: an offscreen picture of a cell at the start of an episode (use
MUJOCO_GL=egl), annotated so that it reads on its own: the true hole and the hole perception
reports (what the skills see) as outlines with a legend, a scale bar and the world axes at the
hole, and a caption naming the cell and the seed. The picture keeps the pixel size asked for."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import mujoco
import numpy as np
from matplotlib import patheffects
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pegbt.core.capability_names import Capability
from pegbt.core.files import write_with
from pegbt.core.pose import Pose
from pegbt.sim.cell import MujocoCell
from pegbt.sim.episode import MujocoEpisode

Projection = Callable[[np.ndarray], np.ndarray]  # world points (n, 3) -> pixels (n, 2), y down
OUTLINED = [patheffects.withStroke(linewidth=2.0, foreground="black")]  # white on black: reads on any background
TRUE, PERCEIVED = "#1a9850", "#d73027"  # green, red: the legend's two holes


def _flat(vector: np.ndarray) -> np.ndarray:
    """`vector` in the table plane (z dropped), of unit length."""
    flat = np.array([vector[0], vector[1], 0.0])
    return flat / np.linalg.norm(flat)


class SceneView(NamedTuple):
    """A rendered view of an episode: its pixels, the camera's projection of world points onto
    them, and the directions in the table plane that point right in the picture and towards
    the camera."""

    pixels: np.ndarray  # (height, width, 3) uint8
    project: Projection
    right: np.ndarray
    front: np.ndarray


# The cell's own light is a spot aimed at the world origin, which leaves a plate half a metre away
# dark, its bore unseen. A picture adds a directional light from above and behind the camera, to
# the renderer's scene only: the model, and so what a cell's camera sees, stays as it is.
PICTURE_LIGHT_DIR = np.array([0.4, 0.6, -1.0]) / np.linalg.norm([0.4, 0.6, -1.0])


def light_from_above(scene: mujoco.MjvScene) -> None:
    """Add the picture's light to `scene` (after `update_scene`, which sets its lights anew):
    without shadows, whose map spans the whole model and is too coarse for a plate."""
    if scene.nlight >= len(scene.lights):
        return  # no room: the model's own lights alone
    light = scene.lights[scene.nlight]
    light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    light.headlight, light.castshadow = 0, 0
    light.dir[:] = PICTURE_LIGHT_DIR
    light.pos[:] = -PICTURE_LIGHT_DIR  # a directional light's position is unused but kept finite
    light.ambient[:], light.diffuse[:], light.specular[:] = 0.15, 0.6, 0.2
    light.intensity = 1.0
    scene.nlight += 1


def overview_camera(cell: MujocoCell, episode: MujocoEpisode, distance: float | None = None) -> mujoco.MjvCamera:
    """The free camera `pegbt cell render` looks through: at the hole from `distance` (default:
    three plates away), or framing a hand cell's peg stand and hole."""
    hole = episode.task.true_hole_pose()
    camera = mujoco.MjvCamera()
    camera.lookat[:] = hole.position + np.array([0.0, 0.0, 0.01])
    camera.distance = distance or 3.0 * max(cell.config.fixture.size_x, cell.config.fixture.size_y, 0.08)
    hand = cell.config.hand
    # a hand cell's peg stands on the table beside the fixture: frame both, the hand above
    if hand is not None and distance is None:
        stand = np.asarray(hand.peg_stand, float)
        camera.lookat[:] = (hole.position + stand) / 2.0 + np.array([0.0, 0.0, 0.04])
        camera.distance = 1.5 * float(np.linalg.norm(hole.position - stand)) + camera.distance / 2.0
    camera.azimuth, camera.elevation = 135.0, -30.0
    return camera


def scene_view(
    cell: MujocoCell, episode: MujocoEpisode, width: int, height: int, distance: float | None = None
) -> SceneView:
    """The episode now, seen through `overview_camera`."""
    model, data = episode.model, episode.data  # the episode's own copy, its fixture where it drew it
    camera = overview_camera(cell, episode, distance)
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    with mujoco.Renderer(model, height, width) as renderer:
        renderer.update_scene(data, camera)
        light_from_above(renderer.scene)
        pixels = renderer.render()
        # the scene keeps a camera per eye, ipd apart; a mono picture is taken from between them
        eyes = renderer.scene.camera
        position = (np.array(eyes[0].pos) + np.array(eyes[1].pos)) / 2.0
        forward, up = np.array(eyes[0].forward, dtype=float), np.array(eyes[0].up, dtype=float)
    right = np.cross(forward, up)
    # a free camera's vertical field of view is the model's fovy; the width follows the aspect
    half_height = np.tan(np.radians(model.vis.global_.fovy) / 2.0)
    half_width = half_height * width / height

    def project(points: np.ndarray) -> np.ndarray:
        relative = np.atleast_2d(points) - position
        depth = relative @ forward
        x = (relative @ right) / (depth * half_width)
        y = (relative @ up) / (depth * half_height)
        return np.column_stack([(x + 1.0) * width / 2.0, (1.0 - y) * height / 2.0])

    return SceneView(pixels, project, _flat(right), _flat(-forward))


def _outline(pose: Pose, radius: float, points: int = 64) -> np.ndarray:
    """A circle of `radius` about the pose's z axis at its origin (a hole's entry), in world."""
    angles = np.linspace(0.0, 2.0 * np.pi, points)
    circle = np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros(points)])
    return circle @ pose.rotation.T + pose.position


def _scale_length(plate: float) -> float:
    """A round scale-bar length, about a quarter of the plate: 5, 10, 20 or 50 mm."""
    return next((length for length in (0.005, 0.01, 0.02, 0.05) if length >= plate / 4), 0.1)


def render_cell(
    cell: MujocoCell,
    out_path: str | Path,
    width: int = 640,
    height: int = 480,
    seed: int = 0,
    distance: float | None = None,
) -> Path:
    episode = cell.episode(seed)
    try:
        pixels, project, right, front = scene_view(cell, episode, width, height, distance)
        true_hole = episode.task.true_hole_pose()
        # a camera cell has no estimate before a tree's LocateHole has looked
        perception = episode.capabilities.get(Capability.PERCEPTION)
        perceived: Pose | None = perception.perceived_hole_pose() if perception is not None else None
    finally:
        episode.close()
    fixture, target = cell.config.fixture, cell.config.target_hole
    dpi = 100.0
    fig = Figure(figsize=(width / dpi, height / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.imshow(pixels, interpolation="nearest")
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
    ax.set_axis_off()
    size = max(4.0, height / 45.0)  # text in points, in proportion to the picture

    holes = [(true_hole, TRUE, "-", "true hole")]
    if perceived is not None:
        error = float(np.linalg.norm(perceived.position[:2] - true_hole.position[:2]))
        holes.append((perceived, PERCEIVED, "--", f"perceived hole ({error * 1e3:.1f} mm off)"))
    for pose, colour, style, label in holes:
        outline = project(_outline(pose, target.size / 2.0))
        ax.plot(outline[:, 0], outline[:, 1], style, color=colour, lw=max(0.6, height / 400), label=label)
        centre = project(pose.position)[0]
        ax.plot(*centre, "+", color=colour, ms=size * 1.5, mew=max(0.6, height / 400))
    ax.legend(loc="upper right", fontsize=size, framealpha=0.8)

    # the scale bar in front of the hole, level in the picture; the world axes to its left
    length = _scale_length(max(fixture.size_x, fixture.size_y))
    reach = 0.3 * min(fixture.size_x, fixture.size_y)
    middle = true_hole.position + reach * front
    bar = project(np.array([middle - length / 2 * right, middle + length / 2 * right]))
    ax.plot(bar[:, 0], bar[:, 1], color="white", lw=max(1.0, height / 200), path_effects=OUTLINED)
    ax.annotate(
        f"{length * 1e3:g} mm",
        bar.mean(axis=0),
        xytext=(0, -size),
        textcoords="offset points",
        ha="center",
        va="top",
        fontsize=size,
        color="white",
        path_effects=OUTLINED,
    )
    axes_origin = middle - (length / 2 + reach) * right
    start = project(axes_origin)[0]
    for index, (axis, colour) in enumerate(zip("xyz", ("#e41a1c", "#4daf4a", "#377eb8"), strict=True)):
        tip = project(axes_origin + length / 2 * np.eye(3)[index])[0]
        ax.annotate("", tip, start, arrowprops={"arrowstyle": "->", "color": colour, "lw": max(0.8, height / 300)})
        ax.annotate(axis, tip, fontsize=size, color=colour, ha="center", va="center", path_effects=OUTLINED)
    caption = f"cell {cell.name}, episode seed {seed}, at its start; world axes and scale bar on the plate"
    ax.text(
        0.01,
        0.01,
        caption,
        transform=ax.transAxes,
        fontsize=size,
        va="bottom",
        bbox={"facecolor": "white", "alpha": 0.75, "lw": 0},
    )
    return write_with(out_path, lambda temporary: fig.savefig(temporary, dpi=dpi))
