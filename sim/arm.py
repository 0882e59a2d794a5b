"""The `arm` capability of a MuJoCo episode: the CartesianArm protocol over the embodiment's
driver (the floating end effector's `sim.embodiment.ArmDriver` or a UR5e's
`sim.joint_arm.JointArmDriver`), with the wrist's range about the peg axis
(`sim.wrist.WristLimit`). It reads the tcp and commands the driver; `turn_tool` alone also turns
the tcp site in the episode's own model (an in-hand rotation)."""

from __future__ import annotations

import mujoco
import numpy as np

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_mul
from pegbt.sim.config import CellConfig
from pegbt.sim.floating_effector import ArmDriver
from pegbt.sim.handles import Ids, site_pose
from pegbt.sim.joint_arm import JointArmDriver
from pegbt.sim.wrist_range import WristLimit
from pegbt.sim.wrist_sensor import SimWristSensor

Frame = str | Pose  # `world`, `tcp`, or a frame given by its world pose


class SimArm:
    """Commands go to `driver`; the wrist range counts from the tcp's orientation when the arm
    is made, which is the episode's start."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        ids: Ids,
        driver: ArmDriver | JointArmDriver,
        config: CellConfig,
        sensor: SimWristSensor,
    ) -> None:
        self._model, self._data, self._tcp, self._driver = model, data, ids.tcp, driver
        self._sensor = sensor  # between the flange and the tool: its readings turn with the tool frame
        self._pose: Pose | None = None  # the tcp pose at `_pose_time`: leaves ask for it several times a tick
        self._pose_time = 0.0
        self.control_period = config.control_period
        self.wrist_range = config.embodiment.wrist_range
        self._wrist = WristLimit(self.tcp_pose().quaternion, self.wrist_range)
        # the command in force, as given: ("twist" | "wrench", components, their axes as world
        # columns); kept for a recording (pegbt.trees.watching.scene_trace), which converts it to world
        self.last_command: tuple[str, np.ndarray, np.ndarray] | None = None

    def tcp_pose(self) -> Pose:
        """The tcp's pose, read once per physics state: the world moves only when the episode
        steps (which advances the time) or teleports the peg (`forget_pose`). Its arrays are
        read-only, since every caller of this state shares them; the pose also keeps its
        rotation matrix and inverse for them (issue 11)."""
        time = self._data.time
        if self._pose is None or time != self._pose_time:
            pose = site_pose(self._data, self._tcp)
            pose.position.setflags(write=False)
            pose.quaternion.setflags(write=False)
            self._pose, self._pose_time = pose, time
        return self._pose

    def turn_tool(self, angle: float) -> None:
        """The tcp (a hand's grasp frame) turned by `angle` about its own z axis against the
        flange: the held peg turned in the hand. The site turns in the episode's own model, the
        servos' setpoint with it (so nothing moves), the wrist's range keeps counting the
        flange's turn, and the wrist sensor reads in the turned frame."""
        turn = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), angle)
        self._model.site_quat[self._tcp] = quat_mul(self._model.site_quat[self._tcp], turn)
        self._model.site_sameframe[self._tcp] = 0  # MuJoCo skips site_quat for a site compiled on its body's frame
        self._driver.turn_setpoint(turn)
        self._wrist.start = quat_mul(self._wrist.start, turn)
        mujoco.mj_kinematics(self._model, self._data)
        self.forget_pose()
        self._sensor.turn_tcp(angle)

    def forget_pose(self) -> None:
        """The peg was moved without a step (a teleport): read the tcp afresh."""
        self._pose = None

    def tcp_twist(self) -> np.ndarray:
        vel = np.empty(6)
        mujoco.mj_objectVelocity(self._model, self._data, mujoco.mjtObj.mjOBJ_SITE, self._tcp, vel, 0)
        return np.concatenate([vel[3:], vel[:3]])

    def _axes(self, frame: Frame) -> np.ndarray:
        """The axes of `frame` as world columns."""
        if isinstance(frame, Pose):
            return frame.rotation
        if frame == "world":
            return np.eye(3)
        if frame == "tcp":
            return self._data.site_xmat[self._tcp].reshape(3, 3).copy()
        raise ValueError(f"unknown frame {frame!r}: 'world', 'tcp' or a Pose")

    def command_twist(self, twist: np.ndarray, frame: Frame = "world") -> None:
        axes, tcp = self._axes(frame), self.tcp_pose()
        twist = np.asarray(twist, float).copy()
        twist[3:] = self._wrist.clip_angular(tcp.quaternion, twist[3:], axes)
        self._driver.command_twist(twist, axes, tcp)
        self.last_command = ("twist", twist, axes)

    def command_wrench(
        self,
        wrench: np.ndarray,
        target: Pose,
        stiffness: np.ndarray,
        damping: np.ndarray,
        frame: Frame = "world",
    ) -> None:
        axes = self._axes(frame)
        wrench = np.asarray(wrench, float).copy()
        wrench[3:] = self._wrist.clip_angular(self.tcp_pose().quaternion, wrench[3:], axes)
        self._driver.command_wrench(wrench, self._wrist.clip_target(target), stiffness, damping, axes)
        self.last_command = ("wrench", wrench, axes)

    def hold(self) -> None:
        """Stop: track a zero twist in `world`, from where the servos' setpoint is after a twist
        command, from the present pose after a wrench command."""
        self.command_twist(np.zeros(6))
