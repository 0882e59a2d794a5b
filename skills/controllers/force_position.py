"""Hybrid force-position control of paper 001 (section IV.D, eq. 27-28), in task space.

001 eq. 27 commands joint torques

    tau = J^T [[Omega, 0], [0, I]] K_p dx + J^T [[R_h, 0], [0, R_h]] w - D qdot + tau_g + tau_f,
    Omega = R_h Sigma R_h^T                                               (001 eq. 28)

that is, the task-space wrench at the tcp

    F = [[Omega, 0], [0, I]] K_p dx + blockdiag(R_h, R_h) w - D xdot

(gravity and friction compensation are the robot's business). One departure, declared: 001's
damping -D qdot is in joint space; here it is -D xdot, a Cartesian damping diagonal in the hole
frame, since the arms take task-space impedance commands (the joint-torque arm of
`sim.joint_arm` maps it through J^T); the two agree only where J^T D_x J equals D. Sigma selects the hole-frame
axes whose position is regulated; the push axis is left to the feed-forward perturbation w
(given in the hole frame), and K_p is low so that w can move the peg and the peg stays
compliant. The paper pushes along its x and takes Sigma = diag(0, 1, 1); the hole frame here
(docs/design.md, "Frames, units, signs") inserts along -z, so the default is
Sigma = diag(1, 1, 0). Orientation is always regulated (the identity block).

A Cartesian arm takes this as an impedance command in the hole frame: since Omega K_p = R_h
(Sigma K_p) R_h^T for K_p diagonal there, a stiffness diagonal in the hole frame with entries
Sigma k_p is exactly eq. 27's first term, and the wrench w in the hole frame is its second.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import Pose, orientation_error
from pegbt.core.vectors import vector6


@dataclass(frozen=True)
class ImpedanceCommand:
    """The arguments of `CartesianArm.command_wrench`: wrench + K (target - tcp) - D twist in `frame`."""

    wrench: np.ndarray
    target: Pose
    stiffness: np.ndarray
    damping: np.ndarray
    frame: Pose


@dataclass(frozen=True)
class HybridForcePosition:
    """001 eq. 27-28 with K_p and D diagonal in the hole frame (6-vectors [x, y, z, rx, ry, rz]);
    K_p's linear part is low (001 wants compliance) and masked by Sigma."""

    stiffness: np.ndarray  # K_p: N/m on the translations, N m/rad on the rotations
    damping: np.ndarray  # D: N s/m, N m s/rad
    selection: tuple[float, float, float] = (1.0, 1.0, 0.0)  # Sigma, in the hole frame

    def __post_init__(self) -> None:
        object.__setattr__(self, "stiffness", vector6(self.stiffness, "stiffness"))
        object.__setattr__(self, "damping", vector6(self.damping, "damping"))

    def omega(self, hole_rotation: np.ndarray) -> np.ndarray:
        """001 eq. 28: Omega = R_h Sigma R_h^T, the selection matrix seen in world."""
        return hole_rotation @ np.diag(self.selection) @ hole_rotation.T

    def selected_stiffness(self) -> np.ndarray:
        """The diagonal of [[Sigma, 0], [0, I]] K_p in the hole frame."""
        return self.stiffness * np.array([*self.selection, 1.0, 1.0, 1.0])

    def task_wrench(self, hole: Pose, target: Pose, tcp: Pose, twist: np.ndarray, w: np.ndarray) -> np.ndarray:
        """001 eq. 27 as a world wrench at the tcp: [[Omega, 0], [0, I]] K_p dx + blockdiag(R_h,
        R_h) w - D xdot, with dx = (target position - tcp position, rotation vector of target *
        tcp^-1) and K_p, D diagonal in the hole frame. `CartesianArm.command_wrench` with
        `command(...)` applies the same wrench; this form is for checking and for robots that
        take a raw wrench."""
        r_h = hole.rotation

        def world(diagonal: np.ndarray) -> np.ndarray:
            return r_h @ np.diag(diagonal) @ r_h.T

        k, d = self.selected_stiffness(), self.damping
        dx = target.position - tcp.position
        drot = orientation_error(target.quaternion, tcp.quaternion)
        force = world(k[:3]) @ dx + r_h @ w[:3] - world(d[:3]) @ twist[:3]
        torque = world(k[3:]) @ drot + r_h @ w[3:] - world(d[3:]) @ twist[3:]
        return np.concatenate([force, torque])

    def command(self, hole: Pose, target: Pose, w: np.ndarray) -> ImpedanceCommand:
        """The impedance command for `CartesianArm.command_wrench` that realises eq. 27: the
        perturbation wrench w (hole frame) fed forward, position held at `target` on the axes
        Sigma selects and in orientation."""
        return ImpedanceCommand(
            wrench=np.asarray(w, float),
            target=target,
            stiffness=self.selected_stiffness(),
            damping=self.damping,
            frame=hole,
        )
