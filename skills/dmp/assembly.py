"""000's movement primitives of a tilted insertion (sec. 3.2.1) on the DMP core: the tip position
by DMPs (000 eq. 10-14), the tilt c by an unconstrained DMP (eq. 20-21) and b by a DC-DMP, a DMP
of the exogenous state xi_b under the moving constraint pi/2 - c <= b <= pi/2 + c (eq. 15-26):

    b(xi) = b_delta(c) tanh(xi) + b_0(c),  b_delta = c, b_0 = pi/2       (000 eq. 15, 23)
    xi_b = arctanh(b_delta^-1 (b - b_0))                                  (000 eq. 16, 22)
    tau d varsigma/dt = K (g - xi) - D varsigma + (g - xi_0) f(s)         (000 eq. 24)

with a from constraint 2 on the side the start lies (000 sec. 3.2.1), so that a generalisation,
however far it strays, never leaves the feasible assembly-angles. All five (x, y, z, c, xi_b)
share one phase, as 003's Cartesian DMPs do (`pegbt.skills.dmp.dmp.DMP`).

Every quantity is in the hole frame (000 sec. 4: movements are generated there). A demonstration
covers one quadrant of it (000 sec. 4.1); a start in another quadrant is mirrored into the
demonstration's by the hole's symmetry (`Mirror`), generalised there and mirrored back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import quat_conj, quat_mul, quat_to_matrix
from pegbt.skills.assembly_angle import HALF_PI, AssemblyAngle
from pegbt.skills.dmp.demonstration import Demonstration
from pegbt.skills.dmp.dmp import DMP, DMPState, Stopping

C_FLOOR = math.radians(0.5)  # below this tilt the lean direction, and so xi_b, is noise: it is held
XI_LIMIT = 1.0 - 1e-6  # |tanh xi| stays below 1: a b on the bound itself has no finite xi
# eq. 10's (g - x_0) f(s), per dof (x, y, z, c, xi_b): the angles stretch as eq. 10 writes it;
# the positions do not. x and y: the goal is built from the contact so that g - x_0 across the
# axis is the chosen demonstration's own lateral offset from its goal, whose sub-millimetre size
# makes the ratio ill-conditioned (over the shipped 50 demonstrations it ranges -0.33 to 1.46, a
# near-zero demonstrated amplitude over a residual in-bore offset). z: applied as written, it
# stretches the demonstrated depth profile (the slow descent while the peg turns) by the ratio of
# the new start's depth to the demonstrated one, which from starts outside the demonstrations'
# 30-40 deg jams the peg: 50 deg, development seeds 0-7, 4/8 inserted with z scaled, 8/8 without
# (issue 28; docs/design.md). Unscaled, the positions replay the demonstrated shape.
SCALED = np.array([False, False, False, True, True])


def exogenous(b: float, c: float) -> float:
    """xi_b of eq. 22-23 for a b within pi/2 +- c (clipped onto the open interval)."""
    ratio = (b - HALF_PI) / max(c, C_FLOOR)
    return math.atanh(max(-XI_LIMIT, min(XI_LIMIT, ratio)))


def constrained(xi: float, c: float) -> float:
    """b of eq. 15 with the moving bounds of eq. 23: always within pi/2 +- c."""
    return HALF_PI + max(c, 0.0) * math.tanh(xi)


@dataclass(frozen=True)
class Mirror:
    """Reflections of the hole's x and/or y axis (signs +-1): the round hole looks the same, so a
    movement in one quadrant, mirrored, is one in another."""

    x: float = 1.0
    y: float = 1.0

    @classmethod
    def onto(cls, axis: np.ndarray, demonstrated: np.ndarray) -> Mirror:
        """The mirror taking the lean of `axis` to the side `demonstrated` leans to."""
        sx = 1.0 if axis[0] * demonstrated[0] >= 0.0 else -1.0
        sy = 1.0 if axis[1] * demonstrated[1] >= 0.0 else -1.0
        return cls(sx, sy)

    def __call__(self, vector: np.ndarray) -> np.ndarray:
        """Mirror a position or a direction (its own inverse)."""
        v = np.array(vector, float)
        v[0] *= self.x
        v[1] *= self.y
        return v


def demonstrated_states(positions: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """(T, 5) rows (x, y, z, c, xi_b) of a demonstration given as tip positions and unit peg
    axes in the hole frame; xi_b is held where c is below `C_FLOOR` (upright, its lean is noise)."""
    rows: list[list[float]] = []
    xi = 0.0
    for position, axis in zip(positions, axes, strict=True):
        angle = AssemblyAngle.of_axis(axis)
        if angle.c >= C_FLOOR or not rows:
            xi = exogenous(angle.b, angle.c)
        rows.append([*position, angle.c, xi])
    return np.array(rows)


def in_hole_frame(demo: Demonstration) -> tuple[np.ndarray, np.ndarray]:
    """The tip positions and tcp orientations (unit quaternions) of a demonstration in the hole
    frame it was recorded against (000 sec. 3.1: movement in the hole frame)."""
    hole = demo.part_pose
    positions = (demo.positions - hole.position) @ hole.rotation
    back = quat_conj(hole.quaternion)
    return positions, np.array([quat_mul(back, q) for q in demo.quaternions])


@dataclass
class AssemblyDMP:
    """The position DMPs, c's DMP and b's DC-DMP of one demonstration, on one phase."""

    dmp: DMP  # 5 dof: x, y, z, c, xi_b
    side: float  # the sign of cos a along the demonstration (its side of the hole's yz plane)
    lean: np.ndarray  # its starting axis, which `Mirror.onto` mirrors a new start towards

    @classmethod
    def of_demonstration(cls, demo: Demonstration, kernels: int = 40) -> AssemblyDMP:
        positions, quaternions = in_hole_frame(demo)
        return cls.fit(demo.times, positions, np.array([quat_to_matrix(q)[:, 2] for q in quaternions]), kernels)

    @classmethod
    def fit(cls, times: np.ndarray, positions: np.ndarray, axes: np.ndarray, kernels: int = 40) -> AssemblyDMP:
        """Weights by regression (003 eq. 17) on the states of `demonstrated_states`."""
        states = demonstrated_states(positions, axes)
        side = 1.0 if axes[0][0] >= 0.0 else -1.0
        return cls(DMP.fit(np.asarray(times, float) - times[0], states, kernels), side, np.array(axes[0], float))

    def rollout(self, position: np.ndarray, angle: AssemblyAngle, goal: np.ndarray) -> AssemblyState:
        """An integration from the tip `position` and `angle` (already mirrored into the
        demonstration's quadrant) to the tip position `goal`, c to the demonstration's final tilt
        and xi_b to its final value shifted by the start's difference (the demonstrated change of
        lean kept)."""
        g = self.dmp.goal
        xi0 = exogenous(angle.b, angle.c)
        start = np.array([*position, angle.c, xi0])
        target = np.array([*goal, g[3], xi0 + g[4] - self.dmp.start[4]])
        return AssemblyState(self, self.dmp.rollout(start, target, SCALED))


@dataclass
class AssemblyState:
    """One generalisation: position and assembly-angle per control period on one phase."""

    primitive: AssemblyDMP
    state: DMPState

    @property
    def x(self) -> float:
        return self.state.x

    @property
    def position(self) -> np.ndarray:
        return self.state.y[:3].copy()

    @property
    def angle(self) -> AssemblyAngle:
        """c from its DMP (clipped at upright: c is an arccos), b from the DC-DMP's xi_b within
        its bounds (eq. 15, 23), a from constraint 2 on the demonstration's side."""
        c = min(max(float(self.state.y[3]), 0.0), HALF_PI)
        return AssemblyAngle.of_bc(constrained(float(self.state.y[4]), c), c, self.primitive.side)

    def step(
        self,
        dt: float,
        force: np.ndarray | None = None,
        torque: float = 0.0,
        error: float = 0.0,
        stopping_gain: float = 0.0,
        stopping: Stopping = "phase",
    ) -> tuple[np.ndarray, AssemblyAngle]:
        """Advance one period with 000's feedback terms F_ext on the position (eq. 35) and T_ext
        on c (eq. 37), the phase slowed by the error (eq. 38)."""
        coupling = np.zeros(5)
        if force is not None:
            coupling[:3] = force
        coupling[3] = torque
        self.state.step(dt, error, stopping_gain, coupling, stopping)
        return self.position, self.angle
