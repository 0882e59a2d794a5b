"""Where a tool meets an arm, in one place: the peg on an arm's flange, or a hand holding a free
peg, with the wrist force/torque sensor between flange and tool. Every embodiment mounts its
tool through here: the floating end effector's body is its flange; a UR5e's flange is the body
after its wrist-3 joint, +z out of the flange."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.core.pose import quat_from_axis_angle
from pegbt.sim.config import HandConfig, PegConfig
from pegbt.sim.fixtures import PegHandles, add_free_peg, add_peg
from pegbt.sim.hand_model import HandHandles, add_hand


@dataclass(frozen=True)
class ToolHandles:
    peg: PegHandles
    force: mujoco.MjsSensor  # the wrist force/torque sensor, at `wrist`
    torque: mujoco.MjsSensor
    tcp: mujoco.MjsSite  # what the arm moves: the peg's tip, or a hand's grasp frame
    wrist: mujoco.MjsSite  # the sensor's site: the peg's wrist, or the hand's flange
    payload: mujoco.MjsBody  # what the sensor carries: the peg, or the palm with its fingers
    hand: HandHandles | None = None


def add_wrist_sensor(spec: mujoco.MjSpec, wrist: mujoco.MjsSite) -> tuple[mujoco.MjsSensor, mujoco.MjsSensor]:
    site = mujoco.mjtObj.mjOBJ_SITE
    force = spec.add_sensor(name="wrist_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=site, objname=wrist.name)
    torque = spec.add_sensor(name="wrist_torque", type=mujoco.mjtSensor.mjSENS_TORQUE, objtype=site, objname=wrist.name)
    return force, torque


def mount_peg(spec: mujoco.MjSpec, flange: mujoco.MjsBody, peg: PegConfig, outward: bool) -> ToolHandles:
    """The peg (`sim.fixtures.add_peg`) gripped at its grasp, with the wrist sensor at the
    flange. `outward`: the flange's +z points out of the flange, so the peg hangs along it, tip
    first, its own +z (tcp) back towards the flange; else the flange frame is the tcp frame."""
    handles = add_peg(spec, flange, peg)
    if outward:
        handles.body.pos = [0.0, 0.0, peg.grasp_length]
        handles.body.quat = quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), math.pi).tolist()
    return ToolHandles(handles, *add_wrist_sensor(spec, handles.wrist), handles.tcp, handles.wrist, handles.body)


def mount_hand(
    spec: mujoco.MjSpec, flange: mujoco.MjsBody, peg: PegConfig, hand: HandConfig, outward: bool = False
) -> ToolHandles:
    """001's hand (`sim.hand.add_hand`) on a flange, its palm `peg.grasp` above the tcp; the
    tcp is the grasp frame, where the grasp puts the peg's tip (docs/design.md, "Decisions"),
    and the peg a free body the fingers hold. The sensor sits at the hand's flange and carries
    the palm with its fingers. `outward`: see `mount_fingers`."""
    fingers, grasp = mount_fingers(spec, flange, peg.grasp_length, hand, outward)
    free = add_free_peg(spec, peg)
    return ToolHandles(free, *add_wrist_sensor(spec, fingers.flange), grasp, fingers.flange, fingers.palm, fingers)


def mount_fingers(
    spec: mujoco.MjSpec, flange: mujoco.MjsBody, grasp_length: float, hand: HandConfig, outward: bool, prefix: str = ""
) -> tuple[HandHandles, mujoco.MjsSite]:
    """The hand on a flange and its `grasp` site, `grasp_length` below the palm: what the
    fingers close round (the peg's tip, a part's handle). `outward`: the flange's +z points out
    of the flange (a UR5e's), so the grasp frame sits `grasp_length` out along it, turned to face
    back, as `mount_peg` hangs the peg; else the flange frame is the tcp frame (the floating end
    effector's). `prefix` names a second hand's elements apart (001's holding arm: `left_`)."""
    carrier = flange
    if outward:  # a massless body fixed to the flange: the grasp frame, its +z back at the flange
        carrier = flange.add_body(name=f"{prefix}grasp_frame", pos=[0.0, 0.0, grasp_length])
        carrier.quat = quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), math.pi).tolist()
    fingers = add_hand(spec, carrier, hand, [0.0, 0.0, grasp_length], prefix)
    return fingers, carrier.add_site(name=f"{prefix}grasp", size=[0.002, 0, 0])
