"""The second arm of a `dual_ur5e` cell: a UR5e gripping the fixture by its side (a weld between
its flange and the part, as a closed grasp holds) that keeps the part where it was placed under
task-space position control with a medium gain, 001 eq. 15 with no feed-forward force,
tau = J^T k_p dp + tau_g (500 <= k_p <= 1000, 001 section IV: the arm holding the hole regulates
its position against the perturbation wrenches). A damping term is added, as a torque-controlled
arm needs one; the law is the peg arm's Cartesian impedance (`sim.joint_arm`) with a fixed
target, so the two arms share one controller. The part is free (`sim.fixtures.add_fixture`,
`held`): whatever pushes it, the peg's perturbation patterns included, pushes the holding arm."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.core.pose import Pose
from pegbt.sim import ur5e
from pegbt.sim.config import CellConfig, FixtureConfig
from pegbt.sim.fixtures import FixtureHandles
from pegbt.sim.handles import HolderIds, site_pose
from pegbt.sim.joint_arm import JointArmDriver
from pegbt.sim.ur5e import JointArmHandles, add_ur5e

WELD_SOLREF = (0.005, 1.0)  # s, damping ratio: a firm grasp
# The flange's axes in the fixture frame: +z (out of the flange) into the part's +x side face,
# +x up the hole axis.
_GRASP_AXES = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])


@dataclass(frozen=True)
class HolderHandles:
    arm: JointArmHandles
    grasp: mujoco.MjsSite  # at the flange, its frame
    weld: mujoco.MjsEquality


def grasp_in_fixture(fixture: FixtureConfig) -> Pose:
    """Where the holder's flange grips the part, in the fixture frame: the middle of its +x
    side face."""
    thickness = max(h.depth for h in fixture.holes) + fixture.floor
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, _GRASP_AXES.ravel())
    return Pose(np.array([fixture.size_x / 2, 0.0, -thickness / 2]), quat)


def add_holder(spec: mujoco.MjSpec, cell: CellConfig, fixture: FixtureHandles) -> HolderHandles:
    arm = cell.embodiment
    handles = add_ur5e(spec, "holder_", np.asarray(arm.holder_base), arm.holder_base_yaw)
    grasp = handles.flange.add_site(name="holder_grasp", size=[0.003, 0, 0])
    weld = spec.add_equality(
        name="holder_weld",
        type=mujoco.mjtEq.mjEQ_WELD,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        name1=handles.flange.name,
        name2=fixture.body.name,
        solref=list(WELD_SOLREF),
    )
    return HolderHandles(handles, grasp, weld)


class Holder:
    """The holding arm in one episode: placed on the part where the world's draw put it, then
    holding that pose."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, ids: HolderIds, cell: CellConfig) -> None:
        self.model, self.data, self._ids = model, data, ids
        wrist = np.array([0.0, 0.0, -ur5e.D[5]])  # behind the flange
        self.driver = JointArmDriver(model, data, ids.grasp, ids.arm, cell.embodiment, wrist, name="holder")
        self._grasp = grasp_in_fixture(cell.fixture)
        (lin_k, rot_k), (lin_d, rot_d) = cell.embodiment.holder_stiffness, cell.embodiment.holder_damping
        self._stiffness = np.array([lin_k] * 3 + [rot_k] * 3)
        self._damping = np.array([lin_d] * 3 + [rot_d] * 3)

    def place(self, fixture: int) -> None:
        """Put the free part (body `fixture`) at rest where the model's body pose says (the
        episode's draw), the holder's flange on its grasp, and weld them as they are."""
        m, d, ids = self.model, self.data, self._ids
        part = Pose(m.body_pos[fixture].copy(), m.body_quat[fixture].copy())
        d.qpos[ids.free_qpos : ids.free_qpos + 3] = part.position
        d.qpos[ids.free_qpos + 3 : ids.free_qpos + 7] = part.quaternion
        d.qvel[ids.free_dof : ids.free_dof + 6] = 0.0
        target = part.compose(self._grasp)
        self.driver.place(target)  # leaves the kinematics at the solution
        flange = site_pose(d, ids.grasp)
        relative = flange.inverse().compose(Pose(d.xpos[fixture].copy(), d.xquat[fixture].copy()))
        m.eq_data[ids.weld, :3] = 0.0  # anchor at the part's origin
        m.eq_data[ids.weld, 3:6] = relative.position  # the part in the flange frame
        m.eq_data[ids.weld, 6:10] = relative.quaternion
        m.eq_data[ids.weld, 10] = 1.0  # torque scale
        self.driver.command_wrench(np.zeros(6), target, self._stiffness, self._damping, np.eye(3))
