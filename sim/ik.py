"""Damped-least-squares inverse kinematics for an arm's start pose (Siciliano, Sciavicco,
Villani, Oriolo, "Robotics: Modelling, Planning and Control", 2009, sec. 3.7: the closed-loop
algorithm of eq. 3.70 with the damped least-squares inverse of eq. 3.59,
J* = J^T (J J^T + k^2 I)^-1, which stays bounded near singularities), on the episode's own
MuJoCo kinematics."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.core.pose import Pose, orientation_error
from pegbt.sim.handles import site_pose

DAMPING = 0.02  # k of eq. 3.59: m; small, since the start poses lie well inside the workspace
MAX_ITERATIONS = 200
POSITION_TOLERANCE = 1e-7  # m
ANGLE_TOLERANCE = 1e-6  # rad


@dataclass(frozen=True)
class IkResult:
    q: np.ndarray
    position_error: float  # m, left at the end
    angle_error: float  # rad
    converged: bool


def solve_ik(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    site: int,
    qpos: np.ndarray,
    dofs: np.ndarray,
    target: Pose,
    seed: np.ndarray,
) -> IkResult:
    """Joint angles (at `qpos` addresses, `dofs` their dofs) that put `site` at `target`,
    starting from `seed` and within the joints' ranges. Writes them into `data.qpos` and leaves
    `data`'s kinematics at them."""
    low, high = model.jnt_range[model.dof_jntid[dofs]].T
    q = np.clip(np.asarray(seed, float), low, high)
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    error = np.zeros(6)
    for _ in range(MAX_ITERATIONS):
        data.qpos[qpos] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        current = site_pose(data, site)
        error[:3] = target.position - current.position
        error[3:] = orientation_error(target.quaternion, current.quaternion)
        if np.linalg.norm(error[:3]) < POSITION_TOLERANCE and np.linalg.norm(error[3:]) < ANGLE_TOLERANCE:
            return IkResult(q, float(np.linalg.norm(error[:3])), float(np.linalg.norm(error[3:])), True)
        mujoco.mj_jacSite(model, data, jacp, jacr, site)
        jac = np.vstack([jacp[:, dofs], jacr[:, dofs]])
        step = jac.T @ np.linalg.solve(jac @ jac.T + DAMPING**2 * np.eye(6), error)  # Siciliano et al. eq. 3.59
        q = np.clip(q + step, low, high)
    return IkResult(q, float(np.linalg.norm(error[:3])), float(np.linalg.norm(error[3:])), False)
