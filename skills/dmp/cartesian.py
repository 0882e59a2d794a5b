"""Cartesian DMPs of a tool pose on one phase (003 sec. 3.1) and their transfer to a new part pose
(003 eq. 10-11).

Orientation is encoded one of two ways:
- `components` (003's choice): each quaternion component is one more DMP of eq. 3-4 on the same
  phase; the integrated quaternion is renormalised before use (003 sec. 3.1, sec. 3.3);
- `quaternion`: the exact unit-quaternion DMP of Ude et al. (2014) / Pastor et al. (2011),
      tau d eta/dt = alpha_z (beta_z 2 log(g * conj(q)) - eta) + f(x)
      tau dq/dt    = 1/2 eta * q
  which stays on the unit sphere by construction (003 found the two differ negligibly).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Literal

import numpy as np

from pegbt.core.pose import Pose, quat_conj, quat_mul, quat_to_rotvec, rotvec_to_quat
from pegbt.skills.dmp.dmp import ALPHA_Z, BETA_Z, DMP, DMPState, Phase, Stopping, derivatives, regress, time_scale

Orientation = Literal["components", "quaternion"]
ORIENTATIONS: tuple[Orientation, ...] = ("components", "quaternion")


def continuous(quaternions: np.ndarray) -> np.ndarray:
    """The same rotations with signs chosen so that neighbours lie on one hemisphere: q and -q are
    one rotation, but a DMP on the components must not see a jump between them."""
    q = np.array(quaternions, float)
    for i in range(1, len(q)):
        if q[i] @ q[i - 1] < 0.0:
            q[i] = -q[i]
    return q


def rotation_between(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """2 log(target * conj(current)): the rotation vector taking `current` onto `target`."""
    return quat_to_rotvec(quat_mul(target, quat_conj(current)))


@dataclass
class QuaternionDMP:
    """The exact orientation DMP (Ude et al. 2014) on a phase shared with the position's."""

    phase: Phase
    weights: np.ndarray  # (N, 3)
    start: np.ndarray
    goal: np.ndarray

    @classmethod
    def fit(cls, phase: Phase, times: np.ndarray, quaternions: np.ndarray) -> QuaternionDMP:
        q = continuous(quaternions)
        tau, goal = phase.tau, q[-1]
        # angular velocity from successive samples, eta = tau omega, and the forcing the law asks for
        steps = np.array([rotation_between(b, a) for a, b in itertools.pairwise(q)])
        omega = np.vstack([steps / np.diff(times)[:, None], np.zeros((1, 3))])
        eta = tau * omega
        eta_rate, _ = derivatives(times, eta)
        pull = np.array([rotation_between(goal, qi) for qi in q])
        forcing = tau * eta_rate - ALPHA_Z * (BETA_Z * pull - eta)
        return cls(phase, regress(phase.features(phase.at(times - times[0])), forcing), q[0].copy(), goal.copy())

    def step(self, q: np.ndarray, eta: np.ndarray, goal: np.ndarray, x: float, dt: float, slow: float):
        """One semi-implicit Euler step at phase x, `slow` dividing tau (1 as 003 eq. 15 has it; `time_scale`)."""
        tau = self.phase.tau
        forcing = (self.phase.features(x) @ self.weights)[0]
        eta = eta + dt * (ALPHA_Z * (BETA_Z * rotation_between(goal, q) - eta) + forcing) / (tau * slow)
        return quat_mul(rotvec_to_quat(dt * eta / (tau * slow)), q), eta


@dataclass
class CartesianDMP:
    """Position and orientation of a pose trajectory as DMPs on one phase (003 sec. 3.1)."""

    position: DMP  # 3 dof, or 7 with the quaternion components (`components`)
    orientation: QuaternionDMP | None  # the exact quaternion DMP, or None for `components`

    @classmethod
    def fit(
        cls,
        times: np.ndarray,
        positions: np.ndarray,
        quaternions: np.ndarray,
        kernels: int = 40,
        orientation: Orientation = "components",
    ) -> CartesianDMP:
        """Weights by regression (003 eq. 17), goal = the last recorded pose."""
        times = np.asarray(times, float) - float(times[0])
        q = continuous(quaternions)
        if orientation == "components":
            return cls(DMP.fit(times, np.hstack([positions, q]), kernels), None)
        position = DMP.fit(times, positions, kernels)
        return cls(position, QuaternionDMP.fit(position.phase, times, q))

    @property
    def phase(self) -> Phase:
        return self.position.phase

    @property
    def goal(self) -> Pose:
        g = self.position.goal
        return Pose(g[:3].copy(), _unit(self.orientation.goal if self.orientation else g[3:]))

    def rollout(self, start: Pose) -> CartesianState:
        """Integration from `start` (in the demonstration's frame) to the learnt goal."""
        q0 = _hemisphere(start.quaternion, self.orientation.start if self.orientation else self.position.start[3:])
        if self.orientation is None:
            return CartesianState(self, self.position.rollout(np.concatenate([start.position, q0])), q0, np.zeros(3))
        return CartesianState(self, self.position.rollout(start.position), q0, np.zeros(3))


def _unit(q: np.ndarray) -> np.ndarray:
    return np.asarray(q, float) / np.linalg.norm(q)


def _hemisphere(q: np.ndarray, reference: np.ndarray) -> np.ndarray:
    q = np.asarray(q, float)
    return -q if q @ reference < 0.0 else q.copy()


@dataclass
class CartesianState:
    """One integration of a CartesianDMP: a pose per control period, one phase for all of it."""

    dmp: CartesianDMP
    state: DMPState  # position (and quaternion components); owns the phase x
    quaternion: np.ndarray  # the exact DMP's q (unused with `components`)
    eta: np.ndarray

    @property
    def x(self) -> float:
        return self.state.x

    def step(self, dt: float, error: float = 0.0, stopping_gain: float = 0.0, stopping: Stopping = "phase") -> Pose:
        """The next pose (003 eq. 3-5, the phase slowed by eq. 15; `stopping` as `DMPState.step`);
        a quaternion from components is renormalised (003 sec. 3.1)."""
        x = self.state.x
        y = self.state.step(dt, error, stopping_gain, stopping=stopping)
        if self.dmp.orientation is None:
            return Pose(y[:3], _unit(y[3:]))
        slow = time_scale(error, stopping_gain, stopping)
        goal = self.dmp.orientation.goal
        self.quaternion, self.eta = self.dmp.orientation.step(self.quaternion, self.eta, goal, x, dt, slow)
        self.quaternion = _unit(self.quaternion)
        return Pose(y, self.quaternion.copy())


@dataclass(frozen=True)
class Displacement:
    """The workpiece displacement (Delta t_w, Delta q_w) from the part pose of the demonstration
    to a new one (003 eq. 10-11):

        p~ = Delta q_w * p * conj(Delta q_w) + Delta t_w                 (003 eq. 10)
        q~ = Delta q_w * q                                                (003 eq. 11)
    """

    translation: np.ndarray
    rotation: np.ndarray  # unit quaternion

    @classmethod
    def between(cls, demonstrated: Pose, new: Pose) -> Displacement:
        rotation = quat_mul(new.quaternion, quat_conj(demonstrated.quaternion))
        moved = Pose(np.zeros(3), rotation).transform_point(demonstrated.position)
        return cls(new.position - moved, rotation)

    def apply(self, pose: Pose) -> Pose:
        turn = Pose(self.translation, self.rotation)
        return Pose(turn.transform_point(pose.position), quat_mul(self.rotation, pose.quaternion))

    def inverse(self) -> Displacement:
        back = Pose(self.translation, self.rotation).inverse()
        return Displacement(back.position, back.quaternion)
