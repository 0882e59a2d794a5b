"""A UR5e arm built procedurally with MjSpec from its published kinematics: six hinges on the
standard Denavit-Hartenberg chain, torque motors with the joints' torque limits, MuJoCo's gravity
compensation routed through the motors (the robot controller's gravity feed-forward, within the
motors' limits), and a `flange` body where a tool mounts (`sim.tool`).

Sources: Universal Robots, "DH parameters for calculations of kinematics and dynamics" (the UR5e
row: d, a, alpha, link masses and centres of mass); the UR5e datasheet (joint ranges +-360 deg,
torques 150 N m for the base, shoulder and elbow, 28 N m for the wrists). The elbow is limited
to +-180 deg, where the real forearm meets the upper arm. The link inertias are approximate: a
uniform cylinder per link, of the link's length along its DH offset and the housing's radius.
The reflected rotor inertia of the harmonic drives is approximated by one armature per joint.

Like `sim.fixtures` and `sim.embodiment`, this module spells the names of the elements it
creates; `sim.handles` turns its handles into ids.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.core.pose import quat_from_axis_angle

JOINTS = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")
D = (0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996)  # m, along z_{i-1}
A = (0.0, -0.425, -0.3922, 0.0, 0.0, 0.0)  # m, along x_i
ALPHA = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)  # rad, about x_i
MASS = (3.761, 8.058, 2.846, 1.37, 1.3, 0.365)  # kg
COM = (  # m, in DH frame i
    (0.0, -0.02561, 0.00193),
    (0.2125, 0.0, 0.11336),
    (0.15, 0.0, 0.0265),
    (0.0, -0.0018, 0.01634),
    (0.0, 0.0018, 0.01634),
    (0.0, 0.0, -0.001159),
)
RADIUS = (0.06, 0.06, 0.045, 0.045, 0.045, 0.04)  # m, the link housings, for the inertias and the visuals
RANGE = ((-2 * math.pi, 2 * math.pi),) * 2 + ((-math.pi, math.pi),) + ((-2 * math.pi, 2 * math.pi),) * 3
TORQUE = (150.0, 150.0, 150.0, 28.0, 28.0, 28.0)  # N m
ARMATURE = 0.1  # kg m^2: a rotor's inertia times the square of a ~100:1 reduction, roughly
JOINT_DAMPING = 0.5  # N m s/rad: the drives' viscous friction, small
# Shoulder above the base, elbow up, forearm level, wrist down: the tool points at the table.
HOME = (0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0)
# The seeds of the start's inverse kinematics, in turn: the tool down, then the tool level, then
# the tool up (a holding hand under the part, `sim.holder`).
HOMES = (
    HOME,
    (0.0, -math.pi / 2, math.pi / 2, 0.0, math.pi / 2, 0.0),
    (0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, math.pi / 2, 0.0),
)
LINK_RGBA = (0.55, 0.6, 0.7, 1.0)


@dataclass(frozen=True)
class JointArmHandles:
    """One arm's elements: its joints and motors in JOINTS order, its base and its flange."""

    base: mujoco.MjsBody
    joints: tuple[mujoco.MjsJoint, ...]
    motors: tuple[mujoco.MjsActuator, ...]
    flange: mujoco.MjsBody  # +z out of the tool flange; a tool is a child of it


def _dh_quat(alpha: float) -> list[float]:
    return quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), alpha).tolist()


def _link_inertia(mass: float, radius: float, length: float) -> list[float]:
    """A uniform cylinder along x (the long links lie along their DH `a`), as a diagonal."""
    axial = mass * radius**2 / 2
    across = mass * (3 * radius**2 + length**2) / 12
    return [axial, across, across]


def add_ur5e(spec: mujoco.MjSpec, prefix: str, base_position: np.ndarray, base_yaw: float) -> JointArmHandles:
    """A UR5e whose base frame (DH frame 0: z up the base joint) sits at `base_position`, turned
    by `base_yaw` about the vertical. Link i is a body whose frame is DH frame i-1 turned by
    joint i; its child sits at (a_i, 0, d_i), turned by alpha_i about x: the standard DH
    transform Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)."""
    base_quat = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), base_yaw).tolist()
    base = spec.worldbody.add_body(name=f"{prefix}base", pos=list(base_position), quat=base_quat)
    base.add_geom(
        name=f"{prefix}base_geom",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.075, 0.04, 0],
        pos=[0, 0, 0.04],
        rgba=list(LINK_RGBA),
        contype=0,
        conaffinity=0,
    )
    parent, pos, quat = base, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
    joints, motors = [], []
    for i, name in enumerate(JOINTS):
        link = parent.add_body(name=f"{prefix}{name}_link", pos=pos, quat=quat)
        link.gravcomp = 1.0
        joints.append(
            link.add_joint(
                name=f"{prefix}{name}",
                type=mujoco.mjtJoint.mjJNT_HINGE,
                axis=[0, 0, 1],
                range=list(RANGE[i]),
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                armature=ARMATURE,
                damping=JOINT_DAMPING,
                actgravcomp=True,
            )
        )
        offset = np.array([A[i], 0.0, D[i]])
        child_quat = _dh_quat(ALPHA[i])
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, np.array(child_quat))
        link.mass = MASS[i]
        link.ipos = (offset + rot.reshape(3, 3) @ np.array(COM[i])).tolist()
        link.inertia = _link_inertia(MASS[i], RADIUS[i], max(abs(A[i]), abs(D[i]), 2 * RADIUS[i]))
        link.explicitinertial = True
        link.add_geom(
            name=f"{prefix}{name}_geom",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=[0.0, 0.0, 0.0, *offset.tolist()] if np.linalg.norm(offset) > 0 else [0, 0, -0.02, 0, 0, 0.02],
            size=[RADIUS[i] * 0.8, 0, 0],
            rgba=list(LINK_RGBA),
            contype=0,
            conaffinity=0,
        )
        motors.append(
            spec.add_actuator(
                name=f"{prefix}{name}_motor",
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
                target=f"{prefix}{name}",
                ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
                ctrlrange=[-TORQUE[i], TORQUE[i]],
                forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE,
                forcerange=[-TORQUE[i], TORQUE[i]],
            )
        )
        parent, pos, quat = link, offset.tolist(), child_quat
    flange = parent.add_body(name=f"{prefix}flange", pos=pos, quat=quat)
    return JointArmHandles(base, tuple(joints), tuple(motors), flange)
