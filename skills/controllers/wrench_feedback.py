"""Force/torque error feedback on a displaced DMP trajectory, as a stiffness law (003 sec. 3.2,
after Villani and De Schutter 2008), and the combined error that stops the phase:

    p_r(x) = p~_DMP(x) + K_s1 e_p(x)                                  (003 eq. 8)
    q_r(x) = Xi(K_s2 e_q(x)) * q~_DMP(x)                              (003 eq. 9)
    e_p(x) = R(q) (F - F_d(x))                                        (003 eq. 12)
    e_q(x) = q * (M - M_d(x)) * conj(q)                               (003 eq. 13)
    Xi(r)  = (cos(|r|/2), sin(|r|/2) r/|r|)                           (003 eq. 14)
    e      = |e_p| + rho |e_q|                                        (003 eq. 16)

F, M are measured and F_d(x), M_d(x) the demonstration's, both in tcp (the sensor's frame); q is
the tool's present orientation, so eq. 12-13 turn the error into the robot's base frame (003
Fig. 3, block T_2). The measured wrench is the one the environment exerts on the peg (pegbt's
convention), so a plate pushing back harder than in the demonstration moves the reference away
from it: K_s1, K_s2 are compliances (m/N, rad/(N m)), small for stable adaptation (003 sec. 3.2).
Eq. 14 maps the rotation an angular velocity makes in one sampling time to a quaternion; here it
maps the rotation K_s2 e_q itself, which makes K_s2 the rotational counterpart of K_s1.
rho (m) weighs torque against force in the combined error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import Pose, quat_mul, rotvec_to_quat


@dataclass(frozen=True)
class FeedbackError:
    """e_p (N), e_q (N m) in world, and their combination e (N) of eq. 16."""

    force: np.ndarray
    torque: np.ndarray
    combined: float


@dataclass(frozen=True)
class WrenchFeedback:
    """003 eq. 8-9, 12-14, 16 with diagonal K_s1, K_s2."""

    force_compliance: np.ndarray  # diag K_s1, m/N
    torque_compliance: np.ndarray  # diag K_s2, rad/(N m)
    torque_weight: float = 10.0  # rho of eq. 16, m: 0.1 N m weighs as 1 N

    def __post_init__(self) -> None:
        for name in ("force_compliance", "torque_compliance"):
            value = np.asarray(getattr(self, name), float)
            if value.shape != (3,) or np.any(value < 0.0):
                raise ValueError(f"{name} is a diagonal of three non-negative compliances")
            object.__setattr__(self, name, value)

    def error(self, measured: np.ndarray, desired: np.ndarray, orientation: np.ndarray) -> FeedbackError:
        """eq. 12-13, 16 from the measured and desired wrench in tcp and the tool orientation."""
        rotation = Pose(np.zeros(3), orientation).rotation
        difference = np.asarray(measured, float) - np.asarray(desired, float)
        force, torque = rotation @ difference[:3], rotation @ difference[3:]
        combined = float(np.linalg.norm(force) + self.torque_weight * np.linalg.norm(torque))
        return FeedbackError(force, torque, combined)

    def reference(self, displaced: Pose, error: FeedbackError) -> Pose:
        """(p_r, q_r) of eq. 8-9 from the displaced DMP pose (p~, q~)."""
        position = displaced.position + self.force_compliance * error.force
        turn = rotvec_to_quat(self.torque_compliance * error.torque)  # Xi, eq. 14
        return Pose(position, quat_mul(turn, displaced.quaternion))
