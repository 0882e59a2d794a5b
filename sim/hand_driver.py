"""The `hand` capability of a MuJoCo episode (`pegbt.skills.capabilities.Hand`, structurally):
the finger joints' state, the fingertips in the palm frame, their Jacobians from `mj_jacSite`,
the fingers' gravity torques from their links' centre-of-mass Jacobians, and the torque motors.
What a real hand's driver knows from its own model, nothing of the held object."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True, eq=False)
class HandIds:
    palm: int  # body: the palm frame
    qpos: np.ndarray  # the finger joints' qpos addresses, finger by finger
    dofs: np.ndarray  # and their dof addresses
    links: np.ndarray  # the finger bodies
    tips: np.ndarray  # fingertip sites
    tip_geoms: np.ndarray
    motors: np.ndarray  # actuators, in joint order
    friction: np.ndarray  # each joint's frictionloss, as built


class SimHand:
    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, ids: HandIds) -> None:
        self._model, self._data, self._ids = model, data, ids
        self.fingers = len(ids.tips)
        self.joints_per_finger = len(ids.dofs) // self.fingers
        self.joint_friction = ids.friction
        self.fingertip_radius = float(model.geom_size[ids.tip_geoms[0], 0])
        self._jac = np.zeros((3, model.nv))
        self._mass = np.outer(model.body_mass[ids.links], -model.opt.gravity)  # each link's weight, world

    def _palm(self) -> tuple[np.ndarray, np.ndarray]:
        d = self._data
        return d.xpos[self._ids.palm], d.xmat[self._ids.palm].reshape(3, 3)

    def joint_positions(self) -> np.ndarray:
        return self._data.qpos[self._ids.qpos].copy()

    def joint_velocities(self) -> np.ndarray:
        return self._data.qvel[self._ids.dofs].copy()

    def fingertip_positions(self) -> np.ndarray:
        origin, rot = self._palm()
        return (self._data.site_xpos[self._ids.tips] - origin) @ rot

    def fingertip_jacobians(self) -> np.ndarray:
        m, d, ids = self._model, self._data, self._ids
        rot = self._palm()[1]
        out = np.empty((self.fingers, 3, self.joints_per_finger))
        n = self.joints_per_finger
        for f, site in enumerate(ids.tips):
            mujoco.mj_jacSite(m, d, self._jac, None, int(site))
            out[f] = rot.T @ self._jac[:, ids.dofs[f * n : (f + 1) * n]]
        return out

    def gravity_torques(self) -> np.ndarray:
        """sum over links of J_com^T (m g) taken back: the torques that hold each link's weight."""
        m, d, ids = self._model, self._data, self._ids
        tau = np.zeros(len(ids.dofs))
        for link, weight in zip(ids.links, self._mass, strict=True):
            mujoco.mj_jacBodyCom(m, d, self._jac, None, int(link))
            tau += self._jac[:, ids.dofs].T @ weight
        return tau

    def command_joint_torques(self, torques: np.ndarray) -> None:
        self._data.ctrl[self._ids.motors] = torques
