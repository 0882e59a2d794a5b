"""Where a tool meets an arm, in one place: the peg on an arm's flange, and the wrist
force/torque sensor between them. Every embodiment mounts its tool through here: the floating
end effector's body is its flange; a UR5e's flange is the body after its wrist-3 joint, +z out of
the flange. A hand would mount as another tool on the same flange (its palm a child body, the
sensor at the palm's base)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.core.pose import quat_from_axis_angle
from pegbt.sim.config import PegConfig
from pegbt.sim.fixtures import PegHandles, add_peg


@dataclass(frozen=True)
class ToolHandles:
    peg: PegHandles
    force: mujoco.MjsSensor  # the wrist force/torque sensor, at the peg's wrist site
    torque: mujoco.MjsSensor


def add_wrist_sensor(spec: mujoco.MjSpec, peg: PegHandles) -> tuple[mujoco.MjsSensor, mujoco.MjsSensor]:
    site, wrist = mujoco.mjtObj.mjOBJ_SITE, peg.wrist.name
    force = spec.add_sensor(name="wrist_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=site, objname=wrist)
    torque = spec.add_sensor(name="wrist_torque", type=mujoco.mjtSensor.mjSENS_TORQUE, objtype=site, objname=wrist)
    return force, torque


def mount_peg(spec: mujoco.MjSpec, flange: mujoco.MjsBody, peg: PegConfig, outward: bool) -> ToolHandles:
    """The peg (`sim.fixtures.add_peg`) gripped at its grasp, with the wrist sensor at the
    flange. `outward`: the flange's +z points out of the flange, so the peg hangs along it, tip
    first, its own +z (tcp) back towards the flange; else the flange frame is the tcp frame."""
    handles = add_peg(spec, flange, peg)
    if outward:
        handles.body.pos = [0.0, 0.0, peg.grasp_length]
        handles.body.quat = quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), math.pi).tolist()
    return ToolHandles(handles, *add_wrist_sensor(spec, handles))
