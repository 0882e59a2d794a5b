"""Paper 001 section III in numpy: advanced blind grasping for N fingers (eq. 1-6), the in-hand
rotation's additional forces and angle (eq. 7-11), and the four hand control laws (eq. 12-15)
that turn fingertip forces into joint torques through each finger's Jacobian.

Every vector is in one frame, the palm's (`Hand.fingertip_positions`); fingertip arrays are
(fingers, 3), Jacobians (fingers, 3, joints per finger), joint vectors finger by finger.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pegbt.skills.capabilities import Hand


def blind_grasp_forces(tips: np.ndarray, grasp_force: float) -> np.ndarray:
    """The fingertip forces f_i of advanced blind grasping: each the sum of components towards
    the other fingertips (001 eq. 3), f_ij = alpha (p_j - p_i) / 2 (eq. 4-5), alpha making the
    magnitudes sum to the net grasping force (eq. 6). They satisfy the force and moment
    equilibrium (eq. 1-2) whatever the object's shape: no geometry is needed, hence "blind"."""
    n = len(tips)
    # eq. 3 and 5: sum over j != i of (p_j - p_i) / 2 = (sum_j p_j - n p_i) / 2
    unscaled = (tips.sum(axis=0) - n * tips) / 2.0
    total = float(np.linalg.norm(unscaled, axis=1).sum())
    if total == 0.0:
        return np.zeros_like(tips)
    alpha = grasp_force / total  # eq. 6
    return alpha * unscaled  # eq. 4


def object_centre(tips: np.ndarray) -> np.ndarray:
    """The temporal object centre p_c, the fingertips' mean (001 eq. 8)."""
    return tips.mean(axis=0)


def lever_arms(tips: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """h_i, from the rotation axis through p_c to each fingertip, perpendicular to it (001
    eq. 10). The paper prints a plus before the axial component; the perpendicular part of
    p_i - p_c needs it taken away, so here it is a minus."""
    relative = tips - object_centre(tips)
    return relative - np.outer(relative @ axis, axis) / float(axis @ axis)


def rotation_forces(tips: np.ndarray, axis: np.ndarray, angle_error: float, gain: float) -> np.ndarray:
    """The additional fingertip forces f'_i = k_r (theta_d - theta) (z_c x h_i) (001 eq. 9):
    they sum to zero (the h_i do), so the force equilibrium holds, while their moment about the
    axis turns the object."""
    return gain * angle_error * np.cross(axis, lever_arms(tips, axis))


def within_friction(tangential: np.ndarray, grasp: np.ndarray, ratio: float) -> np.ndarray:
    """Each fingertip's tangential force scaled down, where it must be, to `ratio` times its
    grasp force: a gain that turns a large error fast would otherwise leave the friction cone and
    slide the fingertips over the object instead of turning it."""
    limit = ratio * np.linalg.norm(grasp, axis=1)
    size = np.linalg.norm(tangential, axis=1)
    scale = np.where(size > limit, limit / np.maximum(size, 1e-12), 1.0)
    return tangential * scale[:, None]


def rotation_angle(start_lever: np.ndarray, lever: np.ndarray, axis: np.ndarray) -> float:
    """The object's turn about the axis from the angle between the initial h_1* and the present
    h_1 (001 eq. 11), signed by the right-hand rule about `axis` (eq. 11's arccos alone has no
    sign; a turn past zero would read as one the other way)."""
    cos = float(start_lever @ lever) / (float(np.linalg.norm(start_lever)) * float(np.linalg.norm(lever)))
    angle = math.acos(min(1.0, max(-1.0, cos)))
    return angle if float(axis @ np.cross(start_lever, lever)) >= 0.0 else -angle


def object_turn(fingertip_turn: float, lever: np.ndarray, tip_radius: float) -> float:
    """The object's turn when round fingertips of `tip_radius` roll on it while their centres
    turn by `fingertip_turn` at distance |h| from the axis: |h| / (|h| - r) times as much (the
    object's radius at the contacts is |h| - r). 001 eq. 11 takes h_1's turn for the object's,
    which holds for point fingertips; rolling 6 mm tips on the 10 mm keyhole peg turn it 1.6x."""
    reach = float(np.linalg.norm(lever))
    return fingertip_turn * reach / max(reach - tip_radius, 1e-6)


@dataclass(frozen=True)
class FingerGains:
    """k_p of the shaping and secure-grasping laws (001 eq. 12, 15), N/m at each fingertip, and
    the velocity (rad/s) below which the friction compensation fades (a sign function would
    chatter at rest)."""

    stiffness: float
    friction_speed: float = 0.05


def joint_torques(hand: Hand, forces: np.ndarray, gains: FingerGains) -> np.ndarray:
    """tau = J^T f + tau_g + tau_f per finger (001 eq. 12-15 share this form; they differ in
    f): `forces` (fingers, 3) in the palm frame, tau_g the hand's gravity torques for its
    posture, tau_f its joint friction in the direction each joint moves."""
    jac = hand.fingertip_jacobians()
    tau = np.einsum("fij,fi->fj", jac, forces).ravel()
    friction = hand.joint_friction * np.tanh(hand.joint_velocities() / gains.friction_speed)
    return tau + hand.gravity_torques() + friction


def shaping_forces(tips: np.ndarray, targets: np.ndarray, gains: FingerGains) -> np.ndarray:
    """k_p (p_d - p), the position term of shaping (001 eq. 12) and secure grasping (eq. 15)."""
    return gains.stiffness * (targets - tips)
