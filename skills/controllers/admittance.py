"""Velocity-based admittance control (004 eq. 8-9): the one controller of the lock insertion's
Contact, Align, Fit, Insertion and Complete states, which differ only in M_d, B_d and F_d
(004 Table 3)."""

from __future__ import annotations

import numpy as np

from pegbt.core.vectors import vector6


class Admittance:
    """Per-axis velocity admittance, 6 axes [x, y, z, rx, ry, rz] of one frame.

    004 eq. 8, the admittance law:  F_d - F = M_d (dV_d/dt - dV/dt) + B_d (V_d - V)
    004 eq. 9, discretised with a backward difference over the control period T:

        V^k = V_d^k - (T (F_d^k - F^k) + M_d (V_d^{k-1} - V^{k-1})) / (M_d + T B_d)

    F is the measured wrench the environment exerts on the peg and F_d the one wanted, so with
    V_d = 0 a free peg moves at -(F_d - F) / B_d in steady state: F_d,z = 10 N drives the tip
    along -z of the tcp (towards the surface) until the surface pushes back with 10 N. V^{k-1}
    is the controller's previous output: the velocity the robot was told to track (speedL).
    """

    def __init__(self, inertia: np.ndarray, damping: np.ndarray, period: float) -> None:
        self.period = float(period)
        self.inertia = np.zeros(6)
        self.damping = np.zeros(6)
        self.set_gains(inertia, damping)
        self.velocity = np.zeros(6)  # V^{k-1}
        self.desired_velocity = np.zeros(6)  # V_d^{k-1}

    def set_gains(self, inertia: np.ndarray, damping: np.ndarray) -> None:
        """Change M_d and B_d (a state switch, 004 Table 3) keeping the velocity: the motion
        stays continuous across states."""
        inertia, damping = vector6(inertia, "inertia"), vector6(damping, "damping")
        if np.any(inertia < 0) or np.any(damping < 0) or np.any(inertia + self.period * damping <= 0):
            raise ValueError("M_d and B_d must be non-negative with M_d + T B_d > 0 on every axis")
        self.inertia, self.damping = inertia, damping

    def reset(self, velocity: np.ndarray | None = None) -> None:
        self.velocity = np.zeros(6) if velocity is None else np.asarray(velocity, float).copy()
        self.desired_velocity = np.zeros(6)

    def step(self, measured: np.ndarray, desired: np.ndarray, desired_velocity: np.ndarray | None = None) -> np.ndarray:
        """One period of 004 eq. 9: the velocity command V^k from F^k (`measured`), F_d^k
        (`desired`) and V_d^k (`desired_velocity`, zero unless given)."""
        v_d = np.zeros(6) if desired_velocity is None else np.asarray(desired_velocity, float)
        error = np.asarray(desired, float) - np.asarray(measured, float)
        m, b, t = self.inertia, self.damping, self.period
        velocity = v_d - (t * error + m * (self.desired_velocity - self.velocity)) / (m + t * b)
        self.velocity, self.desired_velocity = velocity, v_d.copy()
        return velocity.copy()

    @staticmethod
    def steady_velocity(error: np.ndarray, damping: np.ndarray) -> np.ndarray:
        """The fixed point of eq. 9 for a constant force error with V_d = 0: -(F_d - F) / B_d."""
        return -np.asarray(error, float) / np.asarray(damping, float)
