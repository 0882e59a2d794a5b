"""The Archimedean spiral of blind hole search (the conventional search 000 sec. 1 and 004's
references name; the spiral perturbation of 001 eq. 22 traces the same curve as a wrench)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ArchimedeanSpiral:
    """r(theta) = pitch * theta / (2 pi), travelled at a constant path speed.

    The arc length from the centre is s(theta) = pitch/(4 pi) (theta sqrt(1 + theta^2) +
    asinh theta), which for theta >> 1 is pitch theta^2 / (4 pi); inverting that gives
    theta(t) = sqrt(4 pi v t / pitch), exact enough beyond the first turn."""

    pitch: float  # m between turns: below the capture range of the hole so that none is missed
    speed: float  # m/s along the path
    max_radius: float  # m: where the search gives up

    def angle(self, t: float) -> float:
        return math.sqrt(4.0 * math.pi * self.speed * max(t, 0.0) / self.pitch)

    def radius(self, t: float) -> float:
        return self.pitch * self.angle(t) / (2.0 * math.pi)

    def offset(self, t: float) -> np.ndarray:
        """Lateral offset (x, y) in the search plane at time t since the search began."""
        theta = self.angle(t)
        r = self.pitch * theta / (2.0 * math.pi)
        return np.array([r * math.cos(theta), r * math.sin(theta)])

    def velocity(self, t: float, dt: float) -> np.ndarray:
        """The path's mean lateral velocity over the next `dt`: what a velocity command issued at
        t must be for the tip to be on the path at t + dt."""
        return (self.offset(t + dt) - self.offset(t)) / dt

    def exhausted(self, t: float) -> bool:
        return self.radius(t) > self.max_radius

    def duration(self) -> float:
        """Time to reach max_radius: t = pitch theta_max^2 / (4 pi v)."""
        theta = 2.0 * math.pi * self.max_radius / self.pitch
        return self.pitch * theta * theta / (4.0 * math.pi * self.speed)
