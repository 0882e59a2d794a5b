"""The embodiment a cell names (`embodiment.kind`), in one dispatch: what it adds to the spec
and the driver that turns arm commands into actuation in an episode.

- `floating`: the compliant floating end effector (`sim.embodiment`), on MuJoCo actuators;
- `ur5e`: a UR5e (`sim.ur5e`) under Cartesian impedance recomputed every physics step
  (`sim.joint_arm`), its tcp rendering the floating effector's inertia (`sim.inertia_shaping`,
  unless `embodiment.inertia_shaping: false`);
- `dual_ur5e`: the same, and a second UR5e holding the fixture (`sim.holder`, built by
  `sim.world` with the fixture it holds);
- `dual_arm_hands`: `dual_ur5e` with 001's hand on the first arm's flange (001 Fig. 1: one
  arm holds the hole part, the other's hand the peg).

Every kind mounts its tool through `sim.tool`.
"""

from __future__ import annotations

import mujoco
import numpy as np

from pegbt.sim import ur5e
from pegbt.sim.config import CellConfig
from pegbt.sim.floating_effector import ArmDriver, ArmHandles, add_floating_arm
from pegbt.sim.handles import FloatingIds, Ids
from pegbt.sim.inertia_shaping import InertiaShaping
from pegbt.sim.joint_arm import JointArmDriver
from pegbt.sim.tool import ToolHandles, mount_hand, mount_peg
from pegbt.sim.ur5e import JointArmHandles, add_ur5e


def add_embodiment(spec: mujoco.MjSpec, cell: CellConfig) -> tuple[ArmHandles | JointArmHandles, ToolHandles]:
    """The arm that carries the tool, and the tool with its wrist sensor on the arm's flange: the
    peg, or a hand holding a free peg."""
    arm = cell.embodiment
    if arm.kind == "floating":
        return add_floating_arm(spec, arm, cell.peg, cell.hand)
    handles = add_ur5e(spec, "arm_", np.asarray(arm.base), arm.base_yaw)
    if cell.hand is not None:
        return handles, mount_hand(spec, handles.flange, cell.peg, cell.hand, outward=True)
    return handles, mount_peg(spec, handles.flange, cell.peg, outward=True)


def make_driver(model: mujoco.MjModel, data: mujoco.MjData, ids: Ids, cell: CellConfig) -> ArmDriver | JointArmDriver:
    if isinstance(ids.arm, FloatingIds):
        return ArmDriver(model, data, ids.arm, cell.embodiment)
    wrist = np.array([0.0, 0.0, cell.peg.grasp_length + ur5e.D[5]])  # up the peg to the flange, then the wrist
    shaping = None
    if cell.embodiment.inertia_shaping:
        period = max(1, round(cell.control_period / cell.physics.timestep))
        sensors, hand = (ids.force, ids.torque), ids.hand is not None
        shaping = InertiaShaping(model, data, cell, ids.tcp, ids.wrist, ids.payload, sensors, period, hand)
    return JointArmDriver(model, data, ids.tcp, ids.arm, cell.embodiment, wrist, shaping=shaping)
