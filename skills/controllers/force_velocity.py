"""Hybrid velocity/force control with selection matrices (003 section 4, eq. 19-23).

The exception strategies of 003 move the peg over the plate at a prescribed velocity in some
degrees of freedom while keeping a prescribed contact force in the others. One resolved-rate law
does both:

    v_r = S_v v_v + K_F S_F (F_m - F_d)                          (003 eq. 19)
    y   = y_r + integral of v_r dt                                (003 eq. 20)

S_v = diag(sigma) selects the velocity-controlled dofs and S_F = I - S_v the force-controlled
ones (003 eq. 21: a dof is never both). K_F is a diagonal force gain (an admittance: velocity per
newton), F_m the measured wrench and F_d the force offset: the wrench the environment should
exert on the tool in contact. Out of contact F_m = 0 and the tool moves at -K_F F_d, so the
same law approaches a surface and then presses on it with F_d (003 eq. 22-23 for the height:
z_k = z_0 + sum_i dt k_F (F_z,i - F_d)).

Sign convention: F_m is the wrench the environment exerts on the peg (pegbt.skills.capabilities.WristSensor), so a push
down onto a surface reads +z, and a positive F_d,z presses down. Plain numpy, no robot: the
leaves in pegbt.skills.leaves.pressing express F_m and v_v in their task frame and
send v_r as a twist in that frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pegbt.core.vectors import clip_norm, vector6


@dataclass(frozen=True)
class HybridForceVelocity:
    """003 eq. 19-21 with diagonal selection and gain matrices, in one task frame."""

    selection: np.ndarray  # sigma (eq. 21): 1 = velocity-controlled dof, 0 = force-controlled
    force_gain: np.ndarray  # diag K_F: m/(N s) on the forces, rad/(N m s) on the torques
    desired_wrench: np.ndarray  # F_d: the contact wrench to keep on the force-controlled dofs
    max_force_speed: float = np.inf  # clip of the linear force-controlled speed (free-space approach)

    def __post_init__(self) -> None:
        selection = vector6(self.selection, "selection")
        if not np.all((selection == 0.0) | (selection == 1.0)):
            raise ValueError("selection entries are 0 (force-controlled) or 1 (velocity-controlled)")
        if np.any(vector6(self.force_gain, "force_gain") < 0.0):
            raise ValueError("force gains are admittances and cannot be negative")
        object.__setattr__(self, "selection", selection)
        object.__setattr__(self, "force_gain", vector6(self.force_gain, "force_gain"))
        object.__setattr__(self, "desired_wrench", vector6(self.desired_wrench, "desired_wrench"))

    @classmethod
    def pressing(
        cls,
        force: float,
        gain: float,
        rot_gain: float = 0.0,
        max_force_speed: float = np.inf,
    ) -> HybridForceVelocity:
        """Follow a surface normal to z with contact force `force` while x and y follow the
        desired velocity. rot_gain = 0 keeps the rotations velocity-controlled (003 eq. 22:
        S_v = diag(1, 1, 0, 1, 1, 1), K_F = diag(0, 0, k_F, 0, 0, 0)); rot_gain > 0 makes them
        force-controlled towards zero torque as well, so the peg tilts to where the surface
        pushes it (003's sigma with compliant rotations)."""
        compliant = 0.0 if rot_gain > 0.0 else 1.0
        return cls(
            selection=np.array([1.0, 1.0, 0.0, compliant, compliant, compliant]),
            force_gain=np.array([0.0, 0.0, gain] + [rot_gain] * 3),
            desired_wrench=np.array([0.0, 0.0, force, 0.0, 0.0, 0.0]),
            max_force_speed=max_force_speed,
        )

    @property
    def force_selection(self) -> np.ndarray:
        """diag S_F = I - S_v (003 eq. 21)."""
        return 1.0 - self.selection

    def velocity(self, desired_velocity: Sequence[float] | np.ndarray, measured_wrench: np.ndarray) -> np.ndarray:
        """v_r (003 eq. 19) from v_v and F_m, both in the task frame."""
        v_v = vector6(desired_velocity, "desired_velocity")
        f_m = vector6(measured_wrench, "measured_wrench")
        force_part = self.force_gain * self.force_selection * (f_m - self.desired_wrench)
        force_part[:3] = clip_norm(force_part[:3], self.max_force_speed)
        return self.selection * v_v + force_part

    @staticmethod
    def integrate(position: np.ndarray, velocity: np.ndarray, dt: float) -> np.ndarray:
        """One step of y = y_r + integral v_r dt (003 eq. 20, eq. 23 for z alone). A
        velocity-controlled robot (speedL) performs this integration in its servo."""
        return np.asarray(position, float) + dt * np.asarray(velocity, float)
