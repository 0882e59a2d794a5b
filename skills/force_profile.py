"""000's force/torque profiles (sec. 3.2.2-3.2.3): the concise form {F_z, F_p, F_p-a, T_p} of the
wrench against the DMP phase, one RBF network per demonstration, and their weighting for a new
task by prediction accuracy R and task similarity D; with the per-dimension locally weighted
regression of 000's references [22, 24] as the baseline 000 Fig. 12-13 compares with.

    F_p = F_x + F_y (the force across the peg, in the tcp x-y plane),  F_z = F_z     (000 eq. 27)
    F_p-a = arccos(F_p . Base / (|F_p| |Base|))                                        (000 eq. 28)
    T_p = sqrt(T_x^2 + T_y^2)                                                          (000 eq. 29)
    r_j = (sum_i mse_i - mse_j) / sum_i mse_i,  R_j = r_j / sum_n r_n                  (000 eq. 30)
    d(x_s, x_j) = sqrt(sum_u ((x_su - x_ju) / s_u)^2)                                  (000 eq. 31)
    d_j = 1 - d(x_s, x_j) / sum_j d(x_s, x_j),  D_j = d_j / sum_j d_j                  (000 eq. 32)
    metric = mu D + (1 - mu) R                                                         (000 eq. 33)

Base is the plane through the peg axis and the hole axis; in the tcp x-y plane it is the
direction of the hole axis' projection. The wrench is pegbt's (the environment's on the peg, in
tcp about the tip). R is each network's accuracy at predicting the other demonstrations (how
representative its profile is); 000 leaves open on which data mse_j is taken. Numpy only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import quat_to_matrix

DIMENSIONS = ("F_z", "F_p", "F_p-a", "T_p")


def base_direction(tcp_in_hole: np.ndarray) -> np.ndarray:
    """The unit direction of Base in the tcp x-y plane (tcp coordinates) for a tcp orientation
    given in the hole frame; +x of tcp where the peg is upright and Base is undefined."""
    up = quat_to_matrix(tcp_in_hole).T @ np.array([0.0, 0.0, 1.0])  # the hole axis in tcp
    across = np.array([up[0], up[1], 0.0])
    size = float(np.linalg.norm(across))
    return across / size if size > 1e-9 else np.array([1.0, 0.0, 0.0])


def concise(wrench: np.ndarray, tcp_in_hole: np.ndarray) -> np.ndarray:
    """{F_z, F_p, F_p-a, T_p} of one wrench (eq. 27-29)."""
    force, torque = np.asarray(wrench[:3], float), np.asarray(wrench[3:], float)
    across = np.array([force[0], force[1], 0.0])
    size = float(np.linalg.norm(across))
    cos = float(across @ base_direction(tcp_in_hole)) / size if size > 1e-12 else 1.0
    return np.array([force[2], size, math.acos(max(-1.0, min(1.0, cos))), math.hypot(torque[0], torque[1])])


def profile(wrenches: np.ndarray, tcp_in_hole: np.ndarray) -> np.ndarray:
    """(T, 4) profile of a recorded wrench (T, 6) along tcp orientations in the hole frame (T, 4)."""
    return np.array([concise(w, q) for w, q in zip(wrenches, tcp_in_hole, strict=True)])


def cartesian_force(desired: np.ndarray, tcp_in_hole: np.ndarray, measured: np.ndarray) -> np.ndarray:
    """The force in tcp that {F_z, F_p, F_p-a} stand for (000 sec. 3.2.4: transformed back to
    Cartesian). F_p-a is unsigned, so F_p is put on the side of Base the measured force is on."""
    base = base_direction(tcp_in_hole)
    side = np.array([-base[1], base[0], 0.0])
    sign = 1.0 if float(np.asarray(measured[:3], float) @ side) >= 0.0 else -1.0
    across = desired[1] * (math.cos(desired[2]) * base + sign * math.sin(desired[2]) * side)
    return across + np.array([0.0, 0.0, desired[0]])


@dataclass(frozen=True)
class RBFNetwork:
    """One hidden layer of Gaussian units on the phase s, a linear output (000 Fig. 8); units are
    added, each where the error is largest, until the error goal is met (000 sec. 4.1: 'the
    number of units increases until the output error reaches the specified performance')."""

    centres: np.ndarray  # (K,)
    width: float
    weights: np.ndarray  # (K + 1, dims): units, then the bias
    scale: np.ndarray  # (dims,) output std: the goal is relative to each dimension's spread

    @classmethod
    def fit(
        cls, s: np.ndarray, targets: np.ndarray, goal: float = 0.02, max_units: int = 40, width: float = 0.04
    ) -> RBFNetwork:
        s, targets = np.asarray(s, float), np.asarray(targets, float)
        scale = np.maximum(targets.std(axis=0), 1e-9)
        centres: list[float] = []
        net = cls(np.array(centres), width, np.vstack([np.zeros((0, targets.shape[1])), targets.mean(axis=0)]), scale)
        while len(centres) < max_units:
            error = ((net(s) - targets) / scale) ** 2
            if error.mean() <= goal:
                break
            centres.append(float(s[int(np.argmax(error.sum(axis=1)))]))
            design = _design(s, np.array(centres), width)
            weights = np.linalg.lstsq(design, targets, rcond=None)[0]
            net = cls(np.array(centres), width, weights, scale)
        return net

    def __call__(self, s: np.ndarray | float) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, float))
        return _design(s, self.centres, self.width) @ self.weights

    def mse(self, s: np.ndarray, targets: np.ndarray) -> float:
        """Mean squared error, each dimension in units of its own spread."""
        return float((((self(s) - targets) / self.scale) ** 2).mean())


def _design(s: np.ndarray, centres: np.ndarray, width: float) -> np.ndarray:
    units = np.exp(-((s[:, None] - centres[None, :]) ** 2) / (2 * width**2))
    return np.hstack([units, np.ones((len(s), 1))])


@dataclass(frozen=True)
class ProfileDemonstration:
    """One demonstration's profile on its phase grid, with its task parameters."""

    s: np.ndarray  # (T,) phase of each sample
    values: np.ndarray  # (T, 4) {F_z, F_p, F_p-a, T_p}
    task: np.ndarray  # (U,) task parameters


def similarity(query: np.ndarray, tasks: np.ndarray) -> np.ndarray:
    """D of eq. 31-32 for every demonstration."""
    spread = np.maximum(tasks.std(axis=0), 1e-12)
    distance = np.sqrt((((np.asarray(query, float) - tasks) / spread) ** 2).sum(axis=1))
    total = float(distance.sum())
    closeness = 1.0 - distance / total if total > 0.0 else np.ones(len(tasks))
    return closeness / closeness.sum()


def accuracy(mse: np.ndarray) -> np.ndarray:
    """R of eq. 30 from each network's mse."""
    total = float(mse.sum())
    r = (total - mse) / total if total > 0.0 else np.ones(len(mse))
    return r / r.sum()


@dataclass(frozen=True)
class ProfileModel:
    """000's generalisation of the profile: one network per demonstration, weighted (eq. 30-33)."""

    networks: tuple[RBFNetwork, ...]
    tasks: np.ndarray  # (N, U)
    mse: np.ndarray  # (N,) each network's error on the other demonstrations
    mu: float = 0.7  # eq. 33: the share of task similarity against accuracy

    @classmethod
    def fit(cls, demonstrations: Sequence[ProfileDemonstration], mu: float = 0.7) -> ProfileModel:
        networks = tuple(RBFNetwork.fit(d.s, d.values) for d in demonstrations)
        mse = np.array(
            [
                np.mean([net.mse(d.s, d.values) for k, d in enumerate(demonstrations) if k != j] or [0.0])
                for j, net in enumerate(networks)
            ]
        )
        return cls(networks, np.array([d.task for d in demonstrations]), mse, mu)

    def weights(self, query: np.ndarray) -> np.ndarray:
        """metric of eq. 33: the weight of each demonstration's network for the task `query`."""
        return self.mu * similarity(query, self.tasks) + (1.0 - self.mu) * accuracy(self.mse)

    def predict(self, s: np.ndarray | float, weights: np.ndarray) -> np.ndarray:
        """The weighted networks' profile at phase(s) s, (len(s), 4)."""
        profile = sum(w * net(s) for w, net in zip(weights, self.networks, strict=True))
        assert isinstance(profile, np.ndarray)  # not sum()'s 0: a model has a network per demonstration
        return profile


@dataclass(frozen=True)
class LocallyWeightedProfile:
    """The baseline of 000's references [22, 24]: each dimension of the profile a linear
    combination of Gaussian kernels on the phase, its weights by least squares over all
    demonstrations, each weighted by a kernel on the task parameters around the query."""

    demonstrations: tuple[ProfileDemonstration, ...]
    kernels: int = 30
    bandwidth: float = 1.0  # in standard deviations of the task parameters

    def predict(self, s: np.ndarray, query: np.ndarray) -> np.ndarray:
        tasks = np.array([d.task for d in self.demonstrations])
        spread = np.maximum(tasks.std(axis=0), 1e-12)
        distance2 = (((np.asarray(query, float) - tasks) / spread) ** 2).sum(axis=1)
        task_weight = np.exp(-distance2 / (2 * self.bandwidth**2))
        centres = np.exp(-2.0 * np.linspace(0.0, 1.0, self.kernels))  # the DMP phase's span, exp(-2) to 1
        width = float(np.abs(np.diff(centres)).min())
        design = np.vstack([_design(d.s, centres, width) for d in self.demonstrations])
        y = np.vstack([d.values for d in self.demonstrations])
        w = np.concatenate([np.full(len(d.s), k) for d, k in zip(self.demonstrations, task_weight, strict=True)])
        gram = (design * w[:, None]).T @ design + 1e-8 * np.eye(design.shape[1])
        coefficients = np.linalg.solve(gram, (design * w[:, None]).T @ y)  # one column per dimension
        return _design(np.atleast_1d(np.asarray(s, float)), centres, width) @ coefficients
