"""A compiled cell's ids: the indices into MjModel/MjData arrays that an episode's parts use,
resolved once per cell from the builders' handles (the spec elements they created, whose `id`
MuJoCo fills in at compile). Nothing in `sim` looks an element up by name; the copies of the
model that episodes take share these ids. `site_pose` reads a site's frame by its id.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from pegbt.core.pose import Pose
from pegbt.sim.hand_driver import HandIds
from pegbt.sim.ur5e import JointArmHandles

if TYPE_CHECKING:
    from pegbt.sim.floating_effector import ArmHandles
    from pegbt.sim.hand_model import HandHandles
    from pegbt.sim.holder import HolderHandles
    from pegbt.sim.world import CellHandles


def _frozen(values: ArrayLike, dtype: type = int) -> np.ndarray:
    """A read-only array of ids (int, also when empty), or of `dtype` values."""
    array: np.ndarray = np.array(values, dtype=dtype)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class FloatingIds:
    """The floating end effector's (`sim.embodiment`)."""

    setpoint: int  # mocap index of the servos' setpoint
    ee_qpos: int  # the end effector's three slides then its ball joint: 7 qpos from here
    ee_dof: int  # and 6 dofs
    servo: np.ndarray  # actuators, in `sim.embodiment.AXES` order
    drive: np.ndarray
    servo_act: np.ndarray  # the servos' activations


@dataclass(frozen=True, eq=False)
class JointArmIds:
    """A jointed arm's (`sim.ur5e`), its joints in order."""

    base: int  # body
    flange: int  # body
    qpos: np.ndarray  # each joint's qpos address
    dofs: np.ndarray  # and dof
    motors: np.ndarray  # actuators


@dataclass(frozen=True, eq=False)
class HolderIds:
    """The arm holding the fixture (`sim.holder`)."""

    arm: JointArmIds
    grasp: int  # site at its flange, or its hand's grasp frame
    free_qpos: int  # the fixture's free joint: 7 qpos
    free_dof: int  # and 6 dofs
    weld: int  # the equality between the flange and the fixture (-1: its hand holds it)
    hand: HandIds | None = None  # embodiment.holder_grip hand: the second hand, on its flange


@dataclass(frozen=True, eq=False)
class Ids:
    tcp: int  # site: the `tcp` frame
    wrist: int  # site: the force/torque sensor's frame
    hole: int  # site: the target hole's `hole` frame
    peg: int  # body
    fixture: int  # body
    peg_geoms: np.ndarray  # the peg's geoms
    force: int  # sensordata address of the wrist force (3 values)
    torque: int  # and torque
    arm: FloatingIds | JointArmIds  # the embodiment's own
    holder: HolderIds | None = None  # dual_ur5e: the arm holding the fixture
    peg_tip: int = -1  # site: the peg's own tip frame (the truth); `tcp` itself on a rigid grasp
    payload: int = -1  # body: what the wrist sensor carries, its subtree's weight compensated
    peg_qpos: int = -1  # a free peg's joint: 7 qpos from here (-1: fixed to the flange)
    peg_dof: int = -1  # and 6 dofs
    hand: HandIds | None = None
    cameras: np.ndarray = field(default_factory=lambda: _frozen([]))  # sensors.cameras, in order


def _id(element: mujoco.MjsElement) -> int:
    if element.id < 0:
        raise ValueError(f"{element.name!r} is not in the compiled model")
    return element.id


def _floating_ids(model: mujoco.MjModel, arm: ArmHandles) -> FloatingIds:
    slides, ball = [_id(j) for j in arm.slides], _id(arm.ball)
    qpos = [int(model.jnt_qposadr[j]) for j in (*slides, ball)]
    if qpos != [qpos[0], qpos[0] + 1, qpos[0] + 2, qpos[0] + 3]:
        raise ValueError(f"the end effector's joints are not consecutive in qpos: {qpos}")
    servo = [_id(a) for a in arm.servos]
    return FloatingIds(
        setpoint=int(model.body_mocapid[_id(arm.setpoint)]),
        ee_qpos=qpos[0],
        ee_dof=int(model.jnt_dofadr[slides[0]]),
        servo=_frozen(servo),
        drive=_frozen([_id(a) for a in arm.drives]),
        servo_act=_frozen([int(model.actuator_actadr[i]) for i in servo]),
    )


def joint_arm_ids(model: mujoco.MjModel, arm: JointArmHandles) -> JointArmIds:
    joints = [_id(j) for j in arm.joints]
    return JointArmIds(
        base=_id(arm.base),
        flange=_id(arm.flange),
        qpos=_frozen([int(model.jnt_qposadr[j]) for j in joints]),
        dofs=_frozen([int(model.jnt_dofadr[j]) for j in joints]),
        motors=_frozen([_id(a) for a in arm.motors]),
    )


def resolve_ids(model: mujoco.MjModel, handles: CellHandles) -> Ids:
    """The ids of `handles` in `model`, compiled from their spec just now."""
    tool, peg = handles.tool, handles.tool.peg
    peg_body = _id(peg.body)
    free = peg.body.first_joint() if tool.hand is not None else None
    arm = handles.arm
    return Ids(
        tcp=_id(tool.tcp),
        wrist=_id(tool.wrist),
        hole=_id(handles.fixture.holes[0]),
        peg=peg_body,
        fixture=_id(handles.fixture.body),
        peg_geoms=_frozen(list(np.flatnonzero(model.geom_bodyid == peg_body))),
        force=int(model.sensor_adr[_id(tool.force)]),
        torque=int(model.sensor_adr[_id(tool.torque)]),
        arm=joint_arm_ids(model, arm) if isinstance(arm, JointArmHandles) else _floating_ids(model, arm),
        holder=None if handles.holder is None else _holder_ids(model, handles.holder, _id(handles.fixture.free)),
        peg_tip=_id(peg.tcp),
        payload=_id(tool.payload),
        peg_qpos=-1 if free is None else int(model.jnt_qposadr[_id(free)]),
        peg_dof=-1 if free is None else int(model.jnt_dofadr[_id(free)]),
        hand=None if tool.hand is None else _hand_ids(model, tool.hand),
        cameras=_frozen([_id(c) for c in handles.cameras]),
    )


def _holder_ids(model: mujoco.MjModel, holder: HolderHandles, free: int) -> HolderIds:
    """`free`: the fixture's free joint, which the holder carries."""
    return HolderIds(
        arm=joint_arm_ids(model, holder.arm),
        grasp=_id(holder.grasp),
        free_qpos=int(model.jnt_qposadr[free]),
        free_dof=int(model.jnt_dofadr[free]),
        weld=-1 if holder.weld is None else _id(holder.weld),
        hand=None if holder.hand is None else _hand_ids(model, holder.hand),
    )


def _hand_ids(model: mujoco.MjModel, hand: HandHandles) -> HandIds:
    joints = [_id(j) for j in hand.joints]
    return HandIds(
        palm=_id(hand.palm),
        qpos=_frozen([int(model.jnt_qposadr[j]) for j in joints]),
        dofs=_frozen([int(model.jnt_dofadr[j]) for j in joints]),
        links=_frozen([_id(b) for b in hand.links]),
        tips=_frozen([_id(t) for t in hand.tips]),
        tip_geoms=_frozen([_id(g) for g in hand.tip_geoms]),
        motors=_frozen([_id(a) for a in hand.motors]),
        friction=_frozen([float(model.dof_frictionloss[model.jnt_dofadr[j]]) for j in joints], float),
    )


def site_pose(data: mujoco.MjData, site: int) -> Pose:
    """The pose in `world` of the site with id `site`."""
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, data.site_xmat[site])
    return Pose(data.site_xpos[site].copy(), quat)
