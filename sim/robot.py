"""The simulated robot: what a skill may read and command (the `skills.robot.Robot` protocol,
implemented structurally). It reads the sensors of its episode and never exposes true state."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from core.pose import Pose

if TYPE_CHECKING:
    from sim.episode import MujocoEpisode


class SimRobot:
    def __init__(self, episode: MujocoEpisode) -> None:
        self._episode = episode
        self.control_period = episode.control_period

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
        ep.arm.command_twist(np.asarray(twist, float), ep.frame_axes(frame), ep.tcp_pose())

    def command_wrench(
        self,
        wrench: np.ndarray,
        target: Pose,
        stiffness: np.ndarray,
        damping: np.ndarray,
        frame: str | Pose = "world",
    ) -> None:
        ep = self._episode
        ep.arm.command_wrench(np.asarray(wrench, float), target, stiffness, damping, ep.frame_axes(frame))
