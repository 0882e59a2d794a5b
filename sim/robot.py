"""The simulated robot: what a skill may read and command (the `skills.robot.Robot` protocol,
implemented structurally). It reads the sensors of its episode and never exposes true state."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from pegbt.core.pose import Pose
from pegbt.sim.wrist import WristLimit

if TYPE_CHECKING:
    from pegbt.sim.episode import MujocoEpisode


class SimRobot:
    def __init__(self, episode: MujocoEpisode) -> None:
        self._episode = episode
        self.control_period = episode.control_period
        self.wrist_range = episode.config.embodiment.wrist_range
        self._wrist = WristLimit(episode.tcp_pose().quaternion, self.wrist_range)

    @property
    def time(self) -> float:
        return self._episode.time

    def wrench(self) -> np.ndarray:
        return self._episode.measured_wrench()

    def tcp_pose(self) -> Pose:
        return self._episode.tcp_pose()

    def tcp_twist(self) -> np.ndarray:
        return self._episode.tcp_twist()

    def perceived_hole_pose(self) -> Pose:
        return self._episode.perceived_hole

    def insertion_depth(self) -> float:
        return self._episode.insertion_depth()

    def inserted(self) -> bool:
        return self._episode.inserted()

    def command_twist(self, twist: np.ndarray, frame: str | Pose = "world") -> None:
        ep = self._episode
        axes, tcp = ep.frame_axes(frame), ep.tcp_pose()
        twist = np.asarray(twist, float).copy()
        twist[3:] = self._wrist.clip_angular(tcp.quaternion, twist[3:], axes)
        ep.arm.command_twist(twist, axes, tcp)

    def command_wrench(
        self,
        wrench: np.ndarray,
        target: Pose,
        stiffness: np.ndarray,
        damping: np.ndarray,
        frame: str | Pose = "world",
    ) -> None:
        ep = self._episode
        axes = ep.frame_axes(frame)
        wrench = np.asarray(wrench, float).copy()
        wrench[3:] = self._wrist.clip_angular(ep.tcp_pose().quaternion, wrench[3:], axes)
        ep.arm.command_wrench(wrench, self._wrist.clip_target(target), stiffness, damping, axes)
