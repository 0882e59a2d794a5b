"""Hybrid force-position control of paper 001 (section IV.D, eq. 27-28), in task space.

001 eq. 27 commands joint torques

    tau = J^T [[Omega, 0], [0, I]] K_p dx + J^T [[R_h, 0], [0, R_h]] w - D qdot + tau_g + tau_f,
    Omega = R_h Sigma R_h^T                                               (001 eq. 28)

that is, the task-space wrench at the tcp

    F = [[Omega, 0], [0, I]] K_p dx + blockdiag(R_h, R_h) w - D xdot

(gravity and friction compensation are the robot's business). Sigma selects the hole-frame
axes whose position is regulated; the push axis is left to the feed-forward perturbation w
(given in the hole frame), and K_p is low so that w can move the peg and the peg stays
compliant. The paper pushes along its x and takes Sigma = diag(0, 1, 1); the hole frame here
(DESIGN 3) inserts along -z, so the default is Sigma = diag(1, 1, 0). Orientation is always
regulated (the identity block).

A Robot takes this as an impedance command in the hole frame: since Omega K_p = R_h (Sigma K_p)
R_h^T, a stiffness diagonal in the hole frame with entries Sigma k_p is exactly eq. 27's first
term, and the wrench w in the hole frame is its second.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import Pose, quat_conj, quat_mul, quat_to_rotvec


@dataclass(frozen=True)
class ImpedanceCommand:
    """The arguments of `Robot.command_wrench`: wrench + K (target - tcp) - D twist in `frame`."""

    wrench: np.ndarray
    target: Pose
    stiffness: np.ndarray
    damping: np.ndarray
    frame: Pose


@dataclass(frozen=True)
class HybridForcePosition:
    position_gain: float  # k_p on the selected axes, N/m (low: 001 wants compliance)
    rotation_gain: float  # on all three rotations, N m/rad
    damping: float  # N s/m on the translations
    rotation_damping: float  # N m s/rad
    selection: tuple[float, float, float] = (1.0, 1.0, 0.0)  # Sigma, in the hole frame

    def omega(self, hole_rotation: np.ndarray) -> np.ndarray:
        """001 eq. 28: Omega = R_h Sigma R_h^T, the selection matrix seen in world."""
        return hole_rotation @ np.diag(self.selection) @ hole_rotation.T

    def stiffness(self) -> np.ndarray:
        """The diagonal of K_p [[Sigma, 0], [0, I]] in the hole frame."""
        return np.array([*(self.position_gain * np.asarray(self.selection)), *[self.rotation_gain] * 3])

    def damping_diagonal(self) -> np.ndarray:
        return np.array([self.damping] * 3 + [self.rotation_damping] * 3)

    def task_wrench(self, hole: Pose, target: Pose, tcp: Pose, twist: np.ndarray, w: np.ndarray) -> np.ndarray:
        """001 eq. 27 as a world wrench at the tcp: [[Omega, 0], [0, I]] K_p dx + blockdiag(R_h,
        R_h) w - D xdot, with dx = (target position - tcp position, rotation vector of target *
        tcp^-1) and D diagonal in the hole frame. `Robot.command_wrench(**command(...))` applies
        the same wrench; this form is for checking and for robots that take a raw wrench."""
        r_h = hole.rotation
        dx = target.position - tcp.position
        drot = quat_to_rotvec(quat_mul(target.quaternion, quat_conj(tcp.quaternion)))
        d_world = r_h @ np.diag(self.damping_diagonal()[:3]) @ r_h.T
        dr_world = r_h @ np.diag(self.damping_diagonal()[3:]) @ r_h.T
        force = self.position_gain * self.omega(r_h) @ dx + r_h @ w[:3] - d_world @ twist[:3]
        torque = self.rotation_gain * drot + r_h @ w[3:] - dr_world @ twist[3:]
        return np.concatenate([force, torque])

    def command(self, hole: Pose, target: Pose, w: np.ndarray) -> ImpedanceCommand:
        """The impedance command for `Robot.command_wrench` that realises eq. 27: the
        perturbation wrench w (hole frame) fed forward, position held at `target` on the axes
        Sigma selects and in orientation."""
        return ImpedanceCommand(
            wrench=np.asarray(w, float),
            target=target,
            stiffness=self.stiffness(),
            damping=self.damping_diagonal(),
            frame=hole,
        )
