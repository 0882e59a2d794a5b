"""The `camera` capability of a MuJoCo episode: an RGB-D camera (002 sec. 2, a RealSense D455)
built into the cell's MjSpec, fixed in the world or on the wrist, rendered offscreen only when a
leaf asks for a frame (use MUJOCO_GL=egl). One `mujoco.Renderer` per episode, made at the first
frame and released with the episode: nothing is cached across episodes, so a seed still fixes
everything. Sites (the true hole frame among them) are never drawn: the camera sees the parts."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pegbt.core.pose import Pose
from pegbt.core.rgbd import RGBDFrame
from pegbt.sim.config import CameraConfig
from pegbt.sim.physics import SimClock

# MuJoCo's camera looks along its -z with +y up; an RGBDFrame's pose is the optical frame
# (+x right, +y down, +z along the view), the convention the intrinsics assume
_OPTICAL = np.diag([1.0, -1.0, -1.0])


def look_at(position: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The orientation (w-x-y-z) of a MuJoCo camera at `position` looking at `target`, level:
    its x axis in the horizontal plane (world +y serves as up for a camera looking straight
    down)."""
    forward = (target - position) / np.linalg.norm(target - position)
    up_hint = np.array([0.0, 1.0, 0.0]) if abs(forward[2]) > 0.99 else np.array([0.0, 0.0, 1.0])
    right = np.cross(forward, up_hint)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([right, up, -forward]).ravel())
    return quat


def add_camera(spec: mujoco.MjSpec, camera: CameraConfig, tcp_body: mujoco.MjsBody) -> mujoco.MjsCamera:
    """Add `camera` to the spec: on the world body, or for a wrist camera on the body whose frame
    is `tcp` (the rigid peg's, or the end effector a hand's grasp frame sits on); the offscreen
    buffer is made large enough for its resolution."""
    parent = tcp_body if camera.mount == "wrist" else spec.worldbody
    position = np.asarray(camera.position, dtype=float)
    quat = look_at(position, np.asarray(camera.target, dtype=float))
    element = parent.add_camera(name=camera.name, pos=list(position), quat=list(quat), fovy=math.degrees(camera.fovy))
    visual = spec.visual.global_
    visual.offwidth, visual.offheight = max(visual.offwidth, camera.width), max(visual.offheight, camera.height)
    return element


def intrinsics(camera: CameraConfig) -> np.ndarray:
    """The 3x3 pinhole matrix of the rendered image: square pixels, the principal point at the
    image centre (pixel (u, v) spans u..u+1, so the centre is at (w - 1) / 2 in index terms)."""
    focal = camera.height / 2.0 / math.tan(camera.fovy / 2.0)
    return np.array([[focal, 0.0, (camera.width - 1) / 2.0], [0.0, focal, (camera.height - 1) / 2.0], [0.0, 0.0, 1.0]])


class SimCamera:
    """The Camera capability: colour and metric depth along the optical axis (0 where nothing
    lies within the depth range), each with the cell's Gaussian noise."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        camera_id: int,
        config: CameraConfig,
        clock: SimClock,
        rng: np.random.Generator,
    ) -> None:
        self._model, self._data, self._id = model, data, camera_id
        self.config, self._clock, self._rng = config, clock, rng
        self._intrinsics = intrinsics(config)
        self._intrinsics.setflags(write=False)
        self._renderer: mujoco.Renderer | None = None
        self.last_frame: RGBDFrame | None = None  # the latest frame a leaf took, for a recording
        self._options = mujoco.MjvOption()
        self._options.sitegroup[:] = 0  # the sites mark frames (the true hole among them), not parts

    def frame(self) -> RGBDFrame:
        config = self.config
        if self._renderer is None:
            self._renderer = mujoco.Renderer(self._model, config.height, config.width)
        renderer = self._renderer
        renderer.update_scene(self._data, self._id, self._options)
        rgb = renderer.render().astype(float)
        renderer.enable_depth_rendering()
        renderer.update_scene(self._data, self._id, self._options)
        depth = renderer.render().astype(float)
        renderer.disable_depth_rendering()
        near, far = config.depth_range
        seen = (depth >= near) & (depth <= far)
        depth = np.where(seen, depth + config.depth_noise * self._rng.standard_normal(depth.shape), 0.0)
        rgb = np.clip(rgb + config.rgb_noise * self._rng.standard_normal(rgb.shape), 0, 255).astype(np.uint8)
        rotation = self._data.cam_xmat[self._id].reshape(3, 3) @ _OPTICAL
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rotation.ravel())
        pose = Pose(self._data.cam_xpos[self._id].copy(), quat)
        self.last_frame = RGBDFrame(rgb, depth, self._intrinsics, pose, self._clock.time)
        return self.last_frame

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
