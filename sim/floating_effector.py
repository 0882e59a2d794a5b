"""The floating compliant end effector: three slides and a ball joint carrying the peg, driven by
MuJoCo actuators so that nothing runs in Python between two commands (docs/design.md, "The
loop").

Twelve actuators act on the `tcp` site relative to a mocap `setpoint` site (site transmission
with a reference site: the actuator length is the tcp's displacement from the setpoint, in the
setpoint's frame, projected on the gear):

- six `servo` actuators with integrator dynamics: their activation integrates the commanded
  velocity, so the setpoint moves continuously within a period, and they pull the tcp towards it
  (force = kp (act - length) - kv d(length)/dt);
- six `drive` actuators with a direct input: the velocity feed-forward kv * v in twist mode, the
  commanded wrench in wrench mode.

The gears hold the axes of the frame a command names, so stiffness and damping are diagonal in
that frame whatever the setpoint's orientation: sum_k K_k f_k f_k^T = R K R^T.

`add_floating_arm` returns handles, the spec elements it created: the builders (this module,
`sim.fixtures`, `sim.tool`, `sim.hand`, `sim.ur5e`, `sim.holder`, `sim.camera`) alone spell
element names; `sim.handles` turns the handles into ids.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from pegbt.core.pose import Pose, quat_mul, rotvec_to_quat
from pegbt.core.vectors import norm
from pegbt.sim.config import EmbodimentConfig, HandConfig, PegConfig
from pegbt.sim.tool import ToolHandles, mount_hand, mount_peg

if TYPE_CHECKING:
    from pegbt.sim.handles import FloatingIds

AXES = ("x", "y", "z", "rx", "ry", "rz")
_UNIT_GAIN = np.ones(6)  # the drives' gain in wrench mode: the command is the wrench itself
_UNIT_GAIN.setflags(write=False)


@dataclass(frozen=True)
class ArmHandles:
    slides: tuple[mujoco.MjsJoint, ...]  # x, y, z; then the ball: the ee's pose is 7 consecutive qpos
    ball: mujoco.MjsJoint
    setpoint: mujoco.MjsBody  # mocap
    servos: tuple[mujoco.MjsActuator, ...]  # in AXES order
    drives: tuple[mujoco.MjsActuator, ...]


def add_floating_arm(
    spec: mujoco.MjSpec, arm: EmbodimentConfig, peg: PegConfig, hand: HandConfig | None = None
) -> tuple[ArmHandles, ToolHandles]:
    """Add the end-effector body (its frame is the tcp frame) carrying the tool with the wrist
    force/torque sensor (`sim.tool`: the peg, or with `hand` the hand holding a free peg), the
    setpoint mocap body and the actuators, which move the tool's tcp."""
    ee = spec.worldbody.add_body(name="ee")
    ee.gravcomp = 1.0  # the arm's own weight is the arm controller's business, not the sensor's
    slides = tuple(
        ee.add_joint(name=f"ee_slide{i}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))
        for i, axis in enumerate(np.eye(3))
    )
    ball = ee.add_joint(name="ee_ball", type=mujoco.mjtJoint.mjJNT_BALL)
    ee.mass, ee.ipos, ee.inertia = arm.mass, [0, 0, peg.grasp_length], [arm.inertia] * 3
    ee.explicitinertial = True

    setpoint = spec.worldbody.add_body(name="setpoint", mocap=True)
    setpoint_site = setpoint.add_site(name="setpoint", size=[0.001, 0, 0], group=4)
    tool = mount_peg(spec, ee, peg, outward=False) if hand is None else mount_hand(spec, ee, peg, hand)

    servos, drives = [], []
    for k, axis in enumerate(AXES):
        gear = [0.0] * 6
        gear[k] = 1.0
        limit = arm.max_force if k < 3 else arm.max_force / 10
        common = dict(
            trntype=mujoco.mjtTrn.mjTRN_SITE,
            target=tool.tcp.name,
            refsite=setpoint_site.name,
            gear=gear,
            forcelimited=True,
            forcerange=[-limit, limit],
        )
        servos.append(
            spec.add_actuator(
                name=f"servo_{axis}",
                dyntype=mujoco.mjtDyn.mjDYN_INTEGRATOR,
                gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                **common,
            )
        )
        drives.append(
            spec.add_actuator(
                name=f"drive_{axis}",
                gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                **common,
            )
        )
    return ArmHandles(slides, ball, setpoint, tuple(servos), tuple(drives)), tool


class ArmDriver:
    """Turns one arm command into actuator parameters, once per control period, in one
    episode's own model and data."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, ids: FloatingIds, arm: EmbodimentConfig) -> None:
        self.model, self.data, self._ids = model, data, ids
        self.servo, self.drive, self.servo_act, self.mocap = ids.servo, ids.drive, ids.servo_act, ids.setpoint
        lin_k, rot_k = arm.servo_stiffness
        lin_d, rot_d = arm.servo_damping
        self.servo_k = np.array([lin_k] * 3 + [rot_k] * 3)
        self.servo_d = np.array([lin_d] * 3 + [rot_d] * 3)
        for gains in (self.servo_k, self.servo_d):
            gains.setflags(write=False)
        self.axes = np.eye(3)  # the frame the current command names, as world columns
        self.twist_mode = True
        self._servo_gains_set = False  # the model holds the servo gains: a twist needs not set them again
        self._gear = np.zeros((6, 6))  # one set of gears: linear axes, then angular, as columns of `axes`

    def setpoint(self) -> Pose:
        return Pose(self.data.mocap_pos[self.mocap].copy(), self.data.mocap_quat[self.mocap].copy())

    def _place(self, pose: Pose, axes: np.ndarray) -> None:
        """Put the setpoint at `pose` and the gears along `axes` seen from the setpoint."""
        self.data.mocap_pos[self.mocap] = pose.position
        self.data.mocap_quat[self.mocap] = pose.quaternion
        local = pose.rotation.T @ axes
        gear = self._gear  # servo and drive k act along axis k: linear for k < 3, angular after
        gear[:3, :3] = local.T
        gear[3:, 3:] = local.T
        self.model.actuator_gear[self.servo] = gear
        self.model.actuator_gear[self.drive] = gear
        self.axes = axes

    def _set_servo_gains(self) -> None:
        """The gains of twist mode and of the start servo, set only when a wrench command has
        changed them (four indexed writes into the model, every tick of a twist otherwise)."""
        if not self._servo_gains_set:
            self._set_gains(self.servo_k, self.servo_d, self.servo_d)
            self._servo_gains_set = True

    def _set_gains(self, kp: np.ndarray, kv: np.ndarray, drive_gain: np.ndarray) -> None:
        self._servo_gains_set = False
        m = self.model
        m.actuator_gainprm[self.servo, 0] = kp
        m.actuator_biasprm[self.servo, 1] = -kp
        m.actuator_biasprm[self.servo, 2] = -kv
        m.actuator_gainprm[self.drive, 0] = drive_gain

    def fold_setpoint(self) -> Pose:
        """Move the setpoint to where the integrated twist has taken it and clear the
        integrators: what the servos tracked at the end of the period is the new setpoint,
        which is returned."""
        act = self.data.act[self.servo_act]
        if not act.any():
            return self.setpoint()
        old = self.setpoint()
        position = old.position + self.axes @ act[:3]
        quat = quat_mul(rotvec_to_quat(self.axes @ act[3:]), old.quaternion)
        quat = quat / norm(quat)
        self.data.mocap_pos[self.mocap] = position
        self.data.mocap_quat[self.mocap] = quat
        self.data.act[self.servo_act] = 0.0
        return Pose(position, quat)

    def turn_setpoint(self, turn: np.ndarray) -> None:
        """Turn the setpoint by the quaternion `turn` in its own frame, with the tcp it tracks
        (`SimArm.turn_tool`), the gears following so that commands keep their frame."""
        pose = self.fold_setpoint() if self.twist_mode else self.setpoint()
        self._place(Pose(pose.position, quat_mul(pose.quaternion, turn)), self.axes)

    def place(self, pose: Pose) -> None:
        """Teleport the end effector (at rest) to `pose` and servo it there."""
        d = self.data
        q, v = self._ids.ee_qpos, self._ids.ee_dof  # the three slides, then the ball joint
        d.qpos[q : q + 3] = pose.position
        d.qpos[q + 3 : q + 7] = pose.quaternion / np.linalg.norm(pose.quaternion)
        d.qvel[v : v + 6] = 0.0
        self.servo_to(pose)

    def servo_to(self, pose: Pose) -> None:
        """Servo to a fixed pose (the start of an episode)."""
        self.data.act[self.servo_act] = 0.0
        self._place(pose, np.eye(3))
        self._set_servo_gains()
        self.data.ctrl[self.servo] = 0.0
        self.data.ctrl[self.drive] = 0.0
        self.twist_mode = True

    def command_twist(self, twist: np.ndarray, axes: np.ndarray, tcp: Pose) -> None:
        """speedL: the setpoint moves at `twist` (components along `axes`); the stiff servo
        tracks it with velocity feed-forward. Leaving wrench mode starts from the current pose."""
        start = self.fold_setpoint() if self.twist_mode else tcp
        self._place(start, axes)
        self._set_servo_gains()
        self.data.ctrl[self.servo] = twist
        self.data.ctrl[self.drive] = twist
        self.twist_mode = True

    def command_wrench(
        self, wrench: np.ndarray, target: Pose, stiffness: np.ndarray, damping: np.ndarray, axes: np.ndarray
    ) -> None:
        """Cartesian impedance: wrench + K (target - tcp) - D twist, K and D diagonal in `axes`."""
        self.data.act[self.servo_act] = 0.0
        self._place(target, axes)
        self._set_gains(np.asarray(stiffness, float), np.asarray(damping, float), _UNIT_GAIN)
        self.data.ctrl[self.servo] = 0.0
        self.data.ctrl[self.drive] = wrench
        self.twist_mode = False
