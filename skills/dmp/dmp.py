"""Discrete DMPs with one phase for all degrees of freedom (003 eq. 3-7, Ijspeert et al. 2013),
numpy only, so that every paper's primitive (003's Cartesian DMPs, 000's DC-DMPs) shares them:

    tau dz/dt = alpha_z (beta_z (g - y) - z) + f(x)                 (003 eq. 3)
    tau dy/dt = z                                                    (003 eq. 4)
    tau dx/dt = -alpha_x x                                           (003 eq. 5)
    tau dx/dt = -alpha_x x / (1 + alpha_e e)                         (003 eq. 15, 000 eq. 38)
    f(x) = sum_i w_i Psi_i(x) x / sum_i Psi_i(x)                     (003 eq. 6)
    Psi_i(x) = exp(-h_i (x - c_i)^2)                                 (003 eq. 7)

The weights come from the demonstration by linear least squares over its samples (003 eq. 17,
Ude et al. 2010); the goal g is the last sample. The same regression on the same kernels, without
the factor x, learns any signal as a function of the phase (`PhaseFunction`: 003's F_d(x), M_d(x)).

Phase stopping (`STOPPING`): the papers replace only the phase equation (003 eq. 15, 000 eq. 38),
so eq. 3-4 run at their own pace while x waits: y settles where the attractor balances the
forcing term frozen at that phase ("phase", the default). pegbt's earlier form, kept as the named option "time",
divides all of eq. 3-5 by (1 + alpha_e e): the whole movement is time-scaled and halts with the
phase. docs/design.md ("Phase stopping") gives both measured.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, get_args

import numpy as np

ALPHA_Z = 48.0  # 003: alpha_z = 4 beta_z makes eq. 3-4 critically damped
BETA_Z = ALPHA_Z / 4.0
ALPHA_X = 2.0  # the phase at the demonstration's end is exp(-2)
AMPLITUDE_FLOOR = 1e-6  # a demonstrated g - y_0 below this is no amplitude to scale by
RIDGE = 1e-8  # a whisker of regularisation keeps kernels with no sample under them at zero
Stopping = Literal["phase", "time"]  # what the error slows: the phase alone (003 eq. 15) or all of eq. 3-5
STOPPING: tuple[str, ...] = get_args(Stopping)


@dataclass(frozen=True)
class Phase:
    """The canonical system shared by every degree of freedom (003 eq. 5, 15), its kernels
    (eq. 7) and the phase grid x_i of the demonstration's sample times (sec. 3.3)."""

    tau: float  # s: 003 sets tau to the demonstration's duration t_T
    kernels: int = 40
    alpha_x: float = ALPHA_X

    def __post_init__(self) -> None:
        if self.tau <= 0.0 or self.kernels < 2:
            raise ValueError("a phase needs tau > 0 and at least two kernels")

    @property
    def centres(self) -> np.ndarray:
        """c_i = exp(-alpha_x i / (N - 1)): evenly spaced in time along the demonstration."""
        return np.exp(-self.alpha_x * np.arange(self.kernels) / (self.kernels - 1))

    @property
    def widths(self) -> np.ndarray:
        """h_i = 1 / (c_{i+1} - c_i)^2, and h_N = h_{N-1} (003 sec. 3.1)."""
        gaps = np.diff(self.centres)
        return np.append(1.0 / gaps**2, 1.0 / gaps[-1] ** 2)

    def at(self, times: np.ndarray | float) -> np.ndarray:
        """x(t) of the undisturbed phase (003 eq. 5 solved): the grid x_i = exp(-alpha_x t_i / tau)."""
        return np.exp(-self.alpha_x * np.asarray(times, float) / self.tau)

    def rate(self, x: float, error: float = 0.0, stopping_gain: float = 0.0) -> float:
        """dx/dt: 003 eq. 5, slowed by the combined error e with gain alpha_e (eq. 15)."""
        return -self.alpha_x * x / (self.tau * (1.0 + stopping_gain * error))

    def features(self, x: np.ndarray | float, scaled: bool = True) -> np.ndarray:
        """(samples, N) normalised kernels Psi_i(x) / sum Psi(x), times x when `scaled` (eq. 6)."""
        x = np.atleast_1d(np.asarray(x, float))
        psi = np.exp(-self.widths * (x[:, None] - self.centres) ** 2)
        psi /= np.maximum(psi.sum(axis=1, keepdims=True), 1e-300)
        return psi * x[:, None] if scaled else psi


def regress(features: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """(N, dof) weights solving features @ w = targets in the least-squares sense (003 eq. 17)."""
    gram = features.T @ features + RIDGE * np.eye(features.shape[1])
    return np.linalg.solve(gram, features.T @ np.asarray(targets, float).reshape(len(features), -1))


def derivatives(times: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First and second time derivatives of sampled values (central differences)."""
    velocity = np.gradient(values, times, axis=0)
    return velocity, np.gradient(velocity, times, axis=0)


@dataclass
class DMP:
    """Discrete DMPs for `dof` degrees of freedom on one phase (003 eq. 3-7)."""

    phase: Phase
    weights: np.ndarray  # (N, dof)
    start: np.ndarray  # y_0 of the demonstration
    goal: np.ndarray  # g: the last recorded value
    alpha_z: float = ALPHA_Z
    beta_z: float = BETA_Z

    @classmethod
    def fit(cls, times: np.ndarray, values: np.ndarray, kernels: int = 40) -> DMP:
        """The DMP of a demonstration sampled at `times` (from 0): tau = t_T, g = the last sample,
        weights by regression of the forcing term eq. 3 asks for at every sample (eq. 17)."""
        times, values = np.asarray(times, float), np.asarray(values, float).reshape(len(times), -1)
        phase = Phase(float(times[-1] - times[0]), kernels)
        tau, goal = phase.tau, values[-1].copy()
        velocity, acceleration = derivatives(times, values)
        # eq. 3-4 with z = tau dy/dt: f = tau^2 y'' - alpha_z (beta_z (g - y) - tau y')
        forcing = tau**2 * acceleration - ALPHA_Z * (BETA_Z * (goal - values) - tau * velocity)
        weights = regress(phase.features(phase.at(times - times[0])), forcing)
        return cls(phase, weights, values[0].copy(), goal)

    def forcing(self, x: float) -> np.ndarray:
        """f(x), eq. 6."""
        return (self.phase.features(x) @ self.weights)[0]

    def rollout(
        self, start: np.ndarray | None = None, goal: np.ndarray | None = None, scaled: np.ndarray | None = None
    ) -> DMPState:
        """A fresh integration from `start` (default the demonstration's) towards `goal`. The
        degrees of freedom marked in `scaled` take the forcing term times (g - y_0) as 000 eq. 10
        writes it: learnt as the demonstration's, it is stretched by the ratio of the new
        amplitude to the demonstrated one (a dof the demonstration did not move keeps it as is)."""
        y0 = self.start if start is None else np.asarray(start, float)
        g = self.goal if goal is None else np.asarray(goal, float)
        scale = np.ones_like(y0)
        if scaled is not None:
            demonstrated = self.goal - self.start
            moved = np.asarray(scaled, bool) & (np.abs(demonstrated) > AMPLITUDE_FLOOR)
            scale[moved] = (g - y0)[moved] / demonstrated[moved]
        return DMPState(self, y0.copy(), np.zeros_like(y0), 1.0, g.copy(), scale=scale)


@dataclass
class DMPState:
    """One integration of a DMP: y, z and the phase x, stepped one control period at a time."""

    dmp: DMP
    y: np.ndarray
    z: np.ndarray
    x: float
    goal: np.ndarray
    time: float = field(default=0.0)
    scale: np.ndarray | float = 1.0  # the forcing term's amplitude ratio per dof (`DMP.rollout`)

    @property
    def velocity(self) -> np.ndarray:
        return self.z / self.dmp.phase.tau

    def step(
        self,
        dt: float,
        error: float = 0.0,
        stopping_gain: float = 0.0,
        coupling: np.ndarray | float = 0.0,
        stopping: Stopping = "phase",
    ) -> np.ndarray:
        """Advance by dt (semi-implicit Euler). The combined error e slows the phase (003 eq. 15,
        000 eq. 38); with `stopping` "time" it slows eq. 3-4 by the same factor too (pegbt's
        whole-system time scaling, see the module's docstring). `coupling` is an external term
        added to tau dz/dt: 000's sensory feedback F_ext, T_ext (000 eq. 35, 37)."""
        d, tau = self.dmp, self.dmp.phase.tau
        slow = time_scale(error, stopping_gain, stopping)
        drive = d.alpha_z * (d.beta_z * (self.goal - self.y) - self.z) + self.scale * d.forcing(self.x) + coupling
        dz = drive / (tau * slow)
        self.z = self.z + dt * dz
        self.y = self.y + dt * self.z / (tau * slow)
        self.x = self.x + dt * d.phase.rate(self.x, error, stopping_gain)
        self.time += dt
        return self.y.copy()


def time_scale(error: float, stopping_gain: float, stopping: Stopping) -> float:
    """The factor dividing tau in eq. 3-4: 1 as the papers have it ("phase": only eq. 5 becomes
    eq. 15), 1 + alpha_e e under pegbt's "time" scaling."""
    if stopping not in STOPPING:
        raise ValueError(f"phase stopping is one of {', '.join(STOPPING)}, not {stopping!r}")
    return 1.0 + stopping_gain * error if stopping == "time" else 1.0


@dataclass(frozen=True)
class PhaseFunction:
    """A signal learnt as a function of the phase on the DMP's kernels (003 sec. 3.2: F_d(x),
    M_d(x) from the recorded wrench by a linear system like eq. 17)."""

    phase: Phase
    weights: np.ndarray  # (N, dims)

    @classmethod
    def fit(cls, phase: Phase, x: np.ndarray, values: np.ndarray) -> PhaseFunction:
        return cls(phase, regress(phase.features(x, scaled=False), values))

    def __call__(self, x: float) -> np.ndarray:
        return (self.phase.features(x, scaled=False) @ self.weights)[0]


class PhaseSampler:
    """Samples taken on the phase grid x_i, not every control cycle (003 sec. 3.3): the value at
    the first step whose phase reaches x_i, so an execution slowed by phase stopping gives as
    many samples, at the same phases, as the demonstration."""

    def __init__(self, grid: np.ndarray) -> None:
        self.grid = np.asarray(grid, float)
        self.samples: list[np.ndarray] = []

    def offer(self, x: float, value: np.ndarray) -> None:
        """Record `value` for every grid phase that `x` has reached since the last call."""
        while len(self.samples) < len(self.grid) and x <= self.grid[len(self.samples)] + 1e-12:
            self.samples.append(np.array(value, float))

    @property
    def complete(self) -> bool:
        return len(self.samples) == len(self.grid)

    def array(self) -> np.ndarray:
        return np.array(self.samples)
