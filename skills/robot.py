"""What a skill may ask of a robot (DESIGN section 1).

`sim` implements this structurally; a real-robot backend (ur_rtde, ROS 2) can implement it
without touching a skill. Conventions (DESIGN section 3): SI units; poses in `world` unless
named otherwise; 6-vectors are [linear(3), angular(3)]; the `tcp` frame sits at the peg tip with
+z along the peg away from the tip; the `hole` frame has its origin at the hole's entry centre
with +z out of the hole, so insertion moves along -z.
"""

from __future__ import annotations

from typing import Literal, Protocol, runtime_checkable

import numpy as np

from pegbt.core.pose import Pose

Frame = Literal["world", "tcp"] | Pose
"""The frame a command is expressed in: `world`, `tcp`, or any frame given by its world pose
(pass the perceived hole pose to command in the hole frame)."""


@runtime_checkable
class Clock(Protocol):
    @property
    def time(self) -> float:
        """Simulation (or robot) time in s since the episode began."""
        ...


@runtime_checkable
class Robot(Clock, Protocol):
    @property
    def control_period(self) -> float:
        """Seconds between two ticks; one command per tick."""
        ...

    @property
    def wrist_range(self) -> float:
        """Largest turn (rad) the wrist can give the peg about its own axis, either way, from
        its orientation at the start of the episode; commands beyond it are clipped."""
        ...

    def wrench(self) -> np.ndarray:
        """Latest wrist reading: the wrench (N, N m) the environment exerts on the peg, in `tcp`,
        gravity-compensated (004 eq. 1-2), with the cell's bias, noise, sample rate and filter."""
        ...

    def tcp_pose(self) -> Pose:
        """Pose of the `tcp` frame in `world`."""
        ...

    def tcp_twist(self) -> np.ndarray:
        """Twist [v (m/s), w (rad/s)] of the `tcp` frame, in `world`."""
        ...

    def perceived_hole_pose(self) -> Pose:
        """The hole's `hole` frame in `world` as the vision system reports it (with its error)."""
        ...

    def insertion_depth(self) -> float:
        """Depth (m) of the peg tip below the hole entry along the hole axis; negative above."""
        ...

    def inserted(self) -> bool:
        """Depth reached and peg and hole axes aligned within the cell's tolerances."""
        ...

    def command_twist(self, twist: np.ndarray, frame: Frame = "world") -> None:
        """Velocity control (a UR's speedL): track this twist of `tcp` until the next command."""
        ...

    def command_wrench(
        self,
        wrench: np.ndarray,
        target: Pose,
        stiffness: np.ndarray,
        damping: np.ndarray,
        frame: Frame = "world",
    ) -> None:
        """Torque control with Cartesian impedance: apply
        wrench + K (target - tcp) - D twist at `tcp`, with K, D diagonal in `frame`."""
        ...
