"""Position control towards a pose (the Approach state S1 of 004 runs under position control):
a proportional twist, saturated, for a velocity-controlled robot (speedL)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import Pose, orientation_error
from pegbt.core.vectors import clip_norm, norm


@dataclass(frozen=True)
class PoseServo:
    gain: float  # 1/s on the position error
    rot_gain: float  # 1/s on the orientation error
    max_speed: float  # m/s
    max_angular_speed: float  # rad/s

    def twist(self, current: Pose, target: Pose) -> np.ndarray:
        """World twist [v, w] driving `current` towards `target`: v = k e_p, w = k_r e_R with
        e_R the rotation vector of target * current^-1, each clipped to its speed limit."""
        linear = clip_norm(self.gain * (target.position - current.position), self.max_speed)
        angular = clip_norm(
            self.rot_gain * orientation_error(target.quaternion, current.quaternion), self.max_angular_speed
        )
        return np.concatenate([linear, angular])

    @staticmethod
    def errors(current: Pose, target: Pose) -> tuple[float, float]:
        """Position error (m) and orientation error (rad)."""
        rotation = orientation_error(target.quaternion, current.quaternion)
        return norm(target.position - current.position), norm(rotation)
