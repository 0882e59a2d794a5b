"""The hole pose as a vision system reports it (003: Kinect point-cloud pose estimation, errors up
to 5 mm, larger at the edges of the workspace where calibration and distortion are worst), and
`SimHoleEstimate`, the `perception` capability that serves it."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from pegbt.core.pose import Pose, quat_mul, rotvec_to_quat
from pegbt.sim.config import PerceptionConfig


def error_scale(config: PerceptionConfig, position: np.ndarray) -> float:
    """Std of the position error at `position`: grows quadratically from the workspace centre
    to its edge (normalised so the edge of the rectangle is 1)."""
    centre = np.asarray(config.workspace_centre)
    half = np.asarray(config.workspace_half)
    edge = float(np.max(np.abs((position[:2] - centre) / half)))
    return config.error_centre + (config.error_edge - config.error_centre) * min(edge, 1.5) ** 2


def perceive(config: PerceptionConfig, true_pose: Pose, rng: np.random.Generator) -> Pose:
    """One vision estimate: a position error in the table plane, clipped at the cell's bound,
    plus the cell's fixed bias, and a small orientation error. The peg's task frame is where the
    vision places it, so skills never see the true pose."""
    sigma = error_scale(config, true_pose.position)
    offset = np.zeros(3)
    offset[:2] = sigma * rng.standard_normal(2)
    norm = np.linalg.norm(offset)
    if norm > config.error_max:
        offset *= config.error_max / norm
    offset += np.asarray(config.bias)
    rotation = rotvec_to_quat(config.angle_error * rng.standard_normal(3))
    estimate = Pose(true_pose.position + offset, quat_mul(rotation, true_pose.quaternion))
    for array in (estimate.position, estimate.quaternion):
        array.setflags(write=False)  # handed to every leaf of the episode: none may change it
    return estimate


class SimHoleEstimate:
    """The HoleEstimate capability of a MuJoCo episode: one estimate (`perceive`), taken when the
    episode starts, as a camera's snapshot is. With `follows_mount` on a compliant mount, the
    part is held by a second arm whose own kinematics report where it has moved the part (001's
    dual-arm cell): the estimate then follows the hole, its error fixed in the hole's frame, so
    the fixture yielding under a push is not mistaken for the peg going deeper."""

    def __init__(self, estimate: Pose, true_hole: Callable[[], Pose] | None = None) -> None:
        self._estimate = estimate
        self._true_hole = true_hole
        if true_hole is not None:
            self._error = estimate.relative_to(true_hole())  # the estimate in the hole's own frame

    def perceived_hole_pose(self) -> Pose:
        if self._true_hole is None:
            return self._estimate
        estimate = self._true_hole().compose(self._error)
        for array in (estimate.position, estimate.quaternion):
            array.setflags(write=False)
        return estimate
