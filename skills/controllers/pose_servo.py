"""Position control towards a pose (the Approach state S1 of 004 runs under position control):
a proportional twist, saturated, for a velocity-controlled robot (speedL)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import Pose, quat_conj, quat_mul, quat_to_rotvec


@dataclass(frozen=True)
class PoseServo:
    gain: float  # 1/s on the position error
    rot_gain: float  # 1/s on the orientation error
    max_speed: float  # m/s
    max_rot_speed: float  # rad/s

    @staticmethod
    def _saturate(vector: np.ndarray, limit: float) -> np.ndarray:
        norm = float(np.linalg.norm(vector))
        return vector * (limit / norm) if norm > limit else vector

    def twist(self, current: Pose, target: Pose) -> np.ndarray:
        """World twist [v, w] driving `current` towards `target`: v = k e_p, w = k_r e_R with
        e_R the rotation vector of target * current^-1, each clipped to its speed limit."""
        linear = self._saturate(self.gain * (target.position - current.position), self.max_speed)
        error = quat_to_rotvec(quat_mul(target.quaternion, quat_conj(current.quaternion)))
        angular = self._saturate(self.rot_gain * error, self.max_rot_speed)
        return np.concatenate([linear, angular])

    @staticmethod
    def errors(current: Pose, target: Pose) -> tuple[float, float]:
        """Position error (m) and orientation error (rad)."""
        rot = quat_to_rotvec(quat_mul(target.quaternion, quat_conj(current.quaternion)))
        return float(np.linalg.norm(target.position - current.position)), float(np.linalg.norm(rot))
