"""Perturbation wrenches of paper 001 (section IV.B-C): feed-forward wrenches whose time-varying
direction breaks static friction so that the contact reaction forces guide the peg in.

Every pattern is the general form (001 eq. 16-18)

    w_i(t) = a_i sin(b_i t + c_i) + d_i,   i = 1..6,   w = diag(a) vsin(t b + c) + d,

with w = [f_x, f_y, f_z, tau_x, tau_y, tau_z] in the task frame. Here the task frame is the hole
frame of docs/design.md, "Frames, units, signs" (+z out of the hole), so the push of eq. 19 points along -z: the paper's
d_3 = f_push becomes d_3 = -f_push. The spiral (eq. 22) has a time-varying amplitude; sums of
patterns (eq. 23-26) are `PerturbationSum`s, built with `+`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pegbt.core.vectors import vector6

_ZERO6 = np.zeros(6)


class Perturbation:
    """A wrench pattern w(t) in the task frame; patterns compose by addition (001 eq. 23-26)."""

    def wrench(self, t: float) -> np.ndarray:
        raise NotImplementedError

    def __add__(self, other: Perturbation) -> PerturbationSum:
        return PerturbationSum((*_terms(self), *_terms(other)))


def _terms(pattern: Perturbation) -> tuple[Perturbation, ...]:
    return pattern.terms if isinstance(pattern, PerturbationSum) else (pattern,)


@dataclass(frozen=True, eq=False)
class SinePerturbation(Perturbation):
    """001 eq. 17-18: w = diag(a) vsin(t b + c) + d, each coefficient a 6-vector
    (a, d in N and N m; b in rad/s; c in rad)."""

    a: np.ndarray = field(default_factory=lambda: _ZERO6.copy())
    b: np.ndarray = field(default_factory=lambda: _ZERO6.copy())
    c: np.ndarray = field(default_factory=lambda: _ZERO6.copy())
    d: np.ndarray = field(default_factory=lambda: _ZERO6.copy())

    def __post_init__(self) -> None:
        for name in ("a", "b", "c", "d"):
            object.__setattr__(self, name, vector6(getattr(self, name), f"perturbation coefficient {name}"))

    def amplitude(self, t: float) -> np.ndarray:
        """The vector a; the spiral overrides it with its time-varying amplitude."""
        return self.a

    def wrench(self, t: float) -> np.ndarray:
        return self.amplitude(t) * np.sin(t * self.b + self.c) + self.d


@dataclass(frozen=True, eq=False)
class SpiralPerturbation(SinePerturbation):
    """001 eq. 22: a = [f(t), f(t), 0, 0, 0, 0], b = [v, v, 0, ...], c = [0, pi/2, 0, ...],
    d = 0, with f(t) = alpha sin(v_amplitude t) + beta. The paper uses v_amplitude = v_spiral;
    a slower v_amplitude sweeps the force radius in and out between beta - alpha and
    beta + alpha while the direction turns, so the peg covers an annulus, not one closed curve."""

    alpha: float = 0.0  # N: variation of the spiral force
    beta: float = 0.0  # N: mean spiral force
    v_amplitude: float = 0.0  # rad/s

    def amplitude(self, t: float) -> np.ndarray:
        f = self.alpha * math.sin(self.v_amplitude * t) + self.beta
        return np.array([f, f, 0.0, 0.0, 0.0, 0.0])


@dataclass(frozen=True)
class PerturbationSum(Perturbation):
    terms: tuple[Perturbation, ...]

    def wrench(self, t: float) -> np.ndarray:
        return np.sum([term.wrench(t) for term in self.terms], axis=0) if self.terms else _ZERO6.copy()


def push(f_push: float) -> SinePerturbation:
    """001 eq. 19: a = b = c = 0, d = [0, 0, f_push, 0, 0, 0] (along -z of the hole frame here)."""
    return SinePerturbation(d=np.array([0.0, 0.0, -f_push, 0.0, 0.0, 0.0]))


def rub(f_rub: float, v_rub: float) -> SinePerturbation:
    """001 eq. 20: a torque about z, a = [0, 0, 0, 0, 0, f_rub], b = [0, 0, 0, 0, 0, v_rub]."""
    return SinePerturbation(a=np.array([0.0] * 5 + [f_rub]), b=np.array([0.0] * 5 + [v_rub]))


def wiggle(f_wiggle: float, v_wiggle: float) -> SinePerturbation:
    """001 eq. 21: torques about x and y in quadrature, a = f_wiggle, b = v_wiggle on both,
    c = [0, 0, 0, 0, pi/2, 0]: the tilt torque turns round the axis."""
    return SinePerturbation(
        a=np.array([0.0, 0.0, 0.0, f_wiggle, f_wiggle, 0.0]),
        b=np.array([0.0, 0.0, 0.0, v_wiggle, v_wiggle, 0.0]),
        c=np.array([0.0, 0.0, 0.0, 0.0, math.pi / 2, 0.0]),
    )


def spiral(alpha: float, beta: float, v_spiral: float, v_amplitude: float | None = None) -> SpiralPerturbation:
    """001 eq. 22, with f(t) = alpha sin(v_amplitude t) + beta (v_amplitude defaults to v_spiral,
    as in the paper)."""
    return SpiralPerturbation(
        b=np.array([v_spiral, v_spiral, 0.0, 0.0, 0.0, 0.0]),
        c=np.array([0.0, math.pi / 2, 0.0, 0.0, 0.0, 0.0]),
        alpha=alpha,
        beta=beta,
        v_amplitude=v_spiral if v_amplitude is None else v_amplitude,
    )
