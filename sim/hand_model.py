"""A four-finger torque-controlled hand, built procedurally with MjSpec (001 sec. V.A: four
4-DoF torque-controllable fingers), and added to whatever body carries it: the floating end
effector or a UR5e's flange, through `sim.tool.mount_hand` (`add_hand(spec, parent, hand)`).

The palm frame has +z along the held peg's axis away from its tip (as `tcp`), so the fingers
hang along -z from the palm's underside. The fingers sit evenly round the palm's axis; each has
an abduction hinge about its radial direction (the tip moves sideways, round the held peg: what
an in-hand rotation about the peg axis needs) and three flexion hinges about the tangential
direction (the tip moves in and down). Every joint has limits, viscous damping and Coulomb
friction (a real finger's gearing), and a torque motor. Fingertips are spheres with condim 6
(sliding, torsional and rolling friction) so that a pinch of four points holds the peg's weight
and a turn about its axis.

Like `sim.embodiment` and `sim.fixtures`, this is the only module that spells its elements'
names; `sim.handles` turns the handles into ids.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.sim.config import HandConfig

FINGERS = ("thumb", "index", "middle", "ring")
PALM_RGBA = (0.25, 0.27, 0.3, 1.0)
LINK_RGBA = (0.35, 0.37, 0.42, 1.0)
TIP_RGBA = (0.1, 0.1, 0.1, 1.0)


@dataclass(frozen=True)
class HandHandles:
    palm: mujoco.MjsBody
    flange: mujoco.MjsSite  # where the hand meets its carrier: the wrist force/torque sensor's site
    joints: tuple[mujoco.MjsJoint, ...]  # finger by finger, 4 each: abduction, then 3 flexions
    links: tuple[mujoco.MjsBody, ...]  # the finger bodies, for the gravity compensation
    tips: tuple[mujoco.MjsSite, ...]  # one per finger, at the fingertip sphere's centre
    tip_geoms: tuple[mujoco.MjsGeom, ...]
    motors: tuple[mujoco.MjsActuator, ...]  # one per joint, in `joints` order


def finger_bases(hand: HandConfig) -> list[np.ndarray]:
    """The fingers' base positions on the palm's underside (palm frame), evenly round its
    axis, the thumb first on -x, opposite the peg's key tab."""
    return [
        np.array([hand.base_radius * math.cos(a), hand.base_radius * math.sin(a), -hand.palm_thickness])
        for a in (math.pi / 4 + k * math.tau / len(FINGERS) for k in range(len(FINGERS)))
    ]


def add_hand(
    spec: mujoco.MjSpec, parent: mujoco.MjsBody, hand: HandConfig, pos: list[float], prefix: str = ""
) -> HandHandles:
    """Add the palm as a child of `parent` at `pos` (the palm frame's axes are the parent's),
    its four fingers, their motors and the flange site; every name begins with `prefix`, so
    that two hands (001's two arms) live in one model."""
    spec.compiler.degree = False  # the limits below are radians (MjSpec's default is degrees)
    palm = parent.add_body(name=f"{prefix}palm", pos=pos)
    palm.gravcomp = 1.0  # the carrier's controller holds the palm; the fingers' weight is eq. 12's tau_g
    half = hand.base_radius + 0.01
    palm.add_geom(
        name=f"{prefix}palm",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half, half, hand.palm_thickness / 2],
        pos=[0, 0, -hand.palm_thickness / 2],
        mass=hand.palm_mass,
        rgba=list(PALM_RGBA),
    )
    flange = palm.add_site(name=f"{prefix}flange", size=[0.004, 0, 0])
    joints, links, tips, tip_geoms, motors = [], [], [], [], []
    lengths = hand.link_lengths
    link_mass = hand.finger_mass / (len(lengths) + 1)  # the abduction link, the three phalanges
    for finger, base in zip(FINGERS, finger_bases(hand), strict=True):
        name = prefix + finger
        radial = np.array([base[0], base[1], 0.0]) / hand.base_radius
        tangential = np.cross([0.0, 0.0, 1.0], radial)
        body = palm.add_body(name=f"{name}_base", pos=base.tolist())
        joints.append(_joint(body, f"{name}_abduction", radial, hand.abduction_range, hand))
        _link(body, f"{name}_knuckle", np.zeros(3), hand, link_mass, radius=hand.link_radius)
        links.append(body)
        for k, length in enumerate(lengths):
            # flexing a finger that hangs along -z swings its tip inwards, towards the axis
            joints.append(_joint(body, f"{name}_flex{k}", tangential, hand.flexion_range, hand))
            _link(body, f"{name}_link{k}", np.array([0.0, 0.0, -length]), hand, link_mass, radius=hand.link_radius)
            if k < len(lengths) - 1:
                body = body.add_body(name=f"{name}_phalanx{k + 1}", pos=[0, 0, -length])
                links.append(body)
        end = [0.0, 0.0, -lengths[-1]]
        tip_geoms.append(
            body.add_geom(
                name=f"{name}_tip",
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[hand.tip_radius, 0, 0],
                pos=end,
                mass=link_mass / 4,
                condim=6,
                friction=[hand.tip_friction, hand.tip_torsional_friction, hand.tip_rolling_friction],
                priority=1,  # the fingertip's rubber sets the contact's friction, not the peg's
                rgba=list(TIP_RGBA),
            )
        )
        tips.append(body.add_site(name=f"{name}_tip", pos=end, size=[0.002, 0, 0]))
    for joint in joints:
        motors.append(
            spec.add_actuator(
                name=f"{joint.name}_motor",
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
                target=joint.name,
                gear=[1, 0, 0, 0, 0, 0],
                ctrllimited=True,
                ctrlrange=[-hand.max_torque, hand.max_torque],
            )
        )
    return HandHandles(palm, flange, tuple(joints), tuple(links), tuple(tips), tuple(tip_geoms), tuple(motors))


def _joint(
    body: mujoco.MjsBody, name: str, axis: np.ndarray, limits: tuple[float, float], hand: HandConfig
) -> mujoco.MjsJoint:
    return body.add_joint(
        name=name,
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=axis.tolist(),
        limited=True,
        range=list(limits),  # radians: `add_hand` sets the spec's compiler to radians
        damping=hand.joint_damping,
        frictionloss=hand.joint_friction,
        armature=hand.armature,
    )


def _link(
    body: mujoco.MjsBody, name: str, end: np.ndarray, hand: HandConfig, mass: float, radius: float
) -> mujoco.MjsGeom:
    """A capsule from the body's origin to `end` (a sphere where they meet), carrying `mass`."""
    if not end.any():
        return body.add_geom(
            name=name, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0], mass=mass, rgba=list(LINK_RGBA)
        )
    return body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0, 0, 0, *end.tolist()],
        size=[radius, 0, 0],
        mass=mass,
        rgba=list(LINK_RGBA),
    )
