"""The second arm of a `dual_ur5e` cell: a UR5e gripping the fixture by its side (a weld between
its flange and the part, as a closed grasp holds) that keeps the part where it was placed under
task-space position control with a medium gain, 001 eq. 15 with no feed-forward force,
tau = J^T k_p dp + tau_g (500 <= k_p <= 1000, 001 section IV: the arm holding the hole regulates
its position against the perturbation wrenches). A damping term is added, as a torque-controlled
arm needs one; the law is the peg arm's Cartesian impedance (`sim.joint_arm`) with a fixed
target, so the two arms share one controller. The part is free (`sim.fixtures.add_fixture`,
`held`): whatever pushes it, the peg's perturbation patterns included, pushes the holding arm.

With `embodiment.holder_grip: hand` no weld: a second hand of 001's (`sim.tool.mount_fingers`,
its names prefixed `left_`) sits on the holder's flange pointing up, open round the part's
handle while the part rests on its stand (`sim.fixtures.add_part_stand`); the tree grasps the
handle with it and lifts the part by moving the holder's eq. 15 target (`hold_at`), the part
carried by the fingers alone, its weight included (001 Fig. 1: the left hand grasps and lifts
the part with the hole)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_mul
from pegbt.sim import ur5e
from pegbt.sim.config import CellConfig, FixtureConfig
from pegbt.sim.fixtures import FixtureHandles, add_part_stand, part_thickness
from pegbt.sim.hand_model import HandHandles
from pegbt.sim.handles import HolderIds, site_pose
from pegbt.sim.joint_arm import JointArmDriver
from pegbt.sim.tool import mount_fingers
from pegbt.sim.ur5e import JointArmHandles, add_ur5e

WELD_SOLREF = (0.005, 1.0)  # s, damping ratio: a firm grasp
# The flange's axes in the fixture frame: +z (out of the flange) into the part's +x side face,
# +x up the hole axis.
_GRASP_AXES = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
HANDLE_GAP = 0.0005  # m: the palm rests this far under the handle's end, so a push bears on it
HAND_PREFIX = "left_"  # 001's holding hand is its left
# The holding hand's grasp frame in world: +z down to the palm below it (the flange points up)
_HAND_UP = np.array([0.0, 1.0, 0.0, 0.0])


@dataclass(frozen=True)
class HolderHandles:
    arm: JointArmHandles
    grasp: mujoco.MjsSite  # at the flange, its frame; or the hand's grasp frame
    weld: mujoco.MjsEquality | None  # None: the hand holds the part
    hand: HandHandles | None = None
    stand: tuple[mujoco.MjsGeom, ...] = ()  # where a hand-held part starts


def hand_grasp_length(cell: CellConfig) -> float:
    """From the holding hand's grasp frame (the handle's root, on the part's underside) down
    to its flange: the handle, the gap, the palm."""
    assert cell.hand is not None
    return cell.fixture.handle_length + HANDLE_GAP + cell.hand.palm_thickness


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
    if arm.holder_has_hand:
        assert cell.hand is not None  # the cell file refuses holder_grip hand without one
        fingers, grasp = mount_fingers(spec, handles.flange, hand_grasp_length(cell), cell.hand, True, HAND_PREFIX)
        fixture.body.gravcomp = 0.0  # the part rests on its stand by its weight, and the fingers carry it
        return HolderHandles(handles, grasp, None, fingers, add_part_stand(spec, cell.fixture))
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
    """The holding arm in one episode: placed on the part where the world's draw put it (with a
    hand: on the part's handle, the part on its stand), then holding that pose. It is the
    `holding_arm` capability (`pegbt.skills.capabilities.HoldingArm`)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, ids: HolderIds, cell: CellConfig) -> None:
        self.model, self.data, self._ids, self._cell = model, data, ids, cell
        if ids.hand is None:
            wrist = np.array([0.0, 0.0, -ur5e.D[5]])  # behind the flange
        else:  # up the grasp frame's +z to the flange, then the wrist
            wrist = np.array([0.0, 0.0, hand_grasp_length(cell) + ur5e.D[5]])
        self.driver = JointArmDriver(model, data, ids.grasp, ids.arm, cell.embodiment, wrist, name="holder")
        self._grasp = grasp_in_fixture(cell.fixture)
        (lin_k, rot_k), (lin_d, rot_d) = cell.embodiment.holder_stiffness, cell.embodiment.holder_damping
        self._stiffness = np.array([lin_k] * 3 + [rot_k] * 3)
        self._damping = np.array([lin_d] * 3 + [rot_d] * 3)
        self._target: Pose | None = None

    def place(self, fixture: int) -> None:
        """Put the free part (body `fixture`) at rest where the model's body pose says (the
        episode's draw; with a hand, `stand_drop` lower, on its stand), the holder's flange on
        its grasp, and weld them as they are (with a hand: the fingers open round the handle)."""
        m, d, ids = self.model, self.data, self._ids
        part = Pose(m.body_pos[fixture].copy(), m.body_quat[fixture].copy())
        if ids.hand is not None:
            part = Pose(part.position - np.array([0.0, 0.0, self._cell.fixture.stand_drop]), part.quaternion)
        d.qpos[ids.free_qpos : ids.free_qpos + 3] = part.position
        d.qpos[ids.free_qpos + 3 : ids.free_qpos + 7] = part.quaternion
        d.qvel[ids.free_dof : ids.free_dof + 6] = 0.0
        if ids.hand is not None:
            self._place_hand(part)
            return
        target = part.compose(self._grasp)
        self.driver.place(target)  # leaves the kinematics at the solution
        flange = site_pose(d, ids.grasp)
        relative = flange.inverse().compose(Pose(d.xpos[fixture].copy(), d.xquat[fixture].copy()))
        m.eq_data[ids.weld, :3] = 0.0  # anchor at the part's origin
        m.eq_data[ids.weld, 3:6] = relative.position  # the part in the flange frame
        m.eq_data[ids.weld, 6:10] = relative.quaternion
        m.eq_data[ids.weld, 10] = 1.0  # torque scale
        self.hold_at(target)

    def _place_hand(self, part: Pose) -> None:
        """The hand under the part, its grasp frame on the handle's root on the part's axis, its
        square palm square to the world (the stand's rails), fingers open at their rest."""
        hand, ids, d = self._cell.hand, self._ids.hand, self.data
        assert hand is not None and ids is not None
        root = part.transform_point(np.array([0.0, 0.0, -part_thickness(self._cell.fixture)]))
        per_finger = len(ids.qpos) // len(ids.tips)
        for finger in range(len(ids.tips)):
            d.qpos[ids.qpos[finger * per_finger : (finger + 1) * per_finger]] = [0.0, *hand.rest_flexion]
        self.model.geom_friction[ids.tip_geoms, 0] = hand.tip_friction  # randomise_world set every geom's
        target = Pose(root, _HAND_UP.copy())
        self.driver.place(target)
        self.hold_at(target)

    # --- the holding_arm capability ---------------------------------------------------------

    def tcp_pose(self) -> Pose:
        """Where the holder's grasp is (the flange, or its hand's grasp frame), world."""
        return site_pose(self.data, self._ids.grasp)

    def hold_at(self, target: Pose) -> None:
        """001 eq. 15 with no feed-forward force: tau = J^T k_p (x_d - x) + tau_g, the damping
        and rotational gain added, towards `target` until the next command."""
        self._target = target
        self.driver.command_wrench(np.zeros(6), target, self._stiffness, self._damping, np.eye(3))

    def held_target(self) -> Pose:
        """The pose the holder regulates to now."""
        assert self._target is not None  # set by `place`
        return self._target

    def turn_tool(self, angle: float) -> None:
        """The hand measured the held part turning in its grasp by `angle` about the grasp
        frame's z (001 eq. 11): the grasp frame turns with it, the eq. 15 target too."""
        turn = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), angle)
        site = self._ids.grasp
        self.model.site_quat[site] = quat_mul(self.model.site_quat[site], turn)
        self.model.site_sameframe[site] = 0  # MuJoCo skips site_quat for a site compiled on its body's frame
        self.driver.turn_setpoint(turn)
        target = self.held_target()
        self._target = Pose(target.position, quat_mul(target.quaternion, turn))
        mujoco.mj_kinematics(self.model, self.data)
