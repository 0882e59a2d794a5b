"""What a skill may ask of a cell, one protocol per capability (docs/design.md, "Capability
protocols"). A leaf declares the capabilities it needs by name (`Skill.needs`); a cell, or a
real-robot backend (ur_rtde, franky, ROS 2), provides the ones it has, structurally: nothing here
is inherited. `pegbt validate --cell` and `pegbt run` refuse a tree whose leaves need what the
cell lacks, before anything ticks.

Conventions (docs/design.md, "Frames, units, signs"): SI units; poses in `world` unless named
otherwise; 6-vectors are [linear(3), angular(3)]; the `tcp` frame sits at the peg tip with +z
along the peg away from the tip; the `hole` frame has its origin at the hole's entry centre with
+z out of the hole, so insertion moves along -z.

None of these reads the simulator's truth: success and ground truth belong to the episode's task
(`pegbt.trees.engine.cell_contract.Task`), which skills never see.
"""

from __future__ import annotations

from typing import Literal, Protocol, runtime_checkable

import numpy as np

from pegbt.core.capability_names import Capability
from pegbt.core.filtering import WrenchFilterSpec
from pegbt.core.pose import Pose
from pegbt.core.rgbd import RGBDFrame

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
class CartesianArm(Protocol):
    """An arm commanded at its tool centre point, one command per control period."""

    @property
    def control_period(self) -> float:
        """Seconds between two ticks; one command per tick."""
        ...

    @property
    def wrist_range(self) -> float:
        """Largest turn (rad) the wrist can give the peg about its own axis, either way, from
        its orientation at the start of the episode; commands beyond it are clipped."""
        ...

    def tcp_pose(self) -> Pose:
        """Pose of the `tcp` frame in `world`."""
        ...

    def tcp_twist(self) -> np.ndarray:
        """Twist [v (m/s), w (rad/s)] of the `tcp` frame, in `world`."""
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

    def hold(self) -> None:
        """Stop: hold the current pose until the next command. Every leaf that commands motion
        calls it when it stops, so that a halted leaf never leaves its last command running."""
        ...

    def turn_tool(self, angle: float) -> None:
        """The tool frame turned by `angle` (rad) about its own z against the flange: a tool-offset
        change (a robot controller's set-TCP), as when the fingers measured the held object
        turning in the grasp (001 eq. 11). Nothing moves; poses and readings are of the turned
        frame from now on."""
        ...


class ArmView:
    """An arm that passes everything on to another: the base of the views that change what a
    command does on its way (a leaf's own view, a residual policy's)."""

    __slots__ = ("_arm",)

    def __init__(self, arm: CartesianArm) -> None:
        self._arm = arm

    @property
    def control_period(self) -> float:
        return self._arm.control_period

    @property
    def wrist_range(self) -> float:
        return self._arm.wrist_range

    def tcp_pose(self) -> Pose:
        return self._arm.tcp_pose()

    def tcp_twist(self) -> np.ndarray:
        return self._arm.tcp_twist()

    def turn_tool(self, angle: float) -> None:
        self._arm.turn_tool(angle)


@runtime_checkable
class WristSensor(Protocol):
    """A wrist force/torque sensor between the arm's flange and the peg. A cell hands over its
    readings raw; the filter it declares (`filtering`) is the skills' (`pegbt.skills.filters`),
    which the runner puts between it and the leaves."""

    def wrench(self) -> np.ndarray:
        """Latest reading: the wrench (N, N m) the environment exerts on the peg, in `tcp`,
        gravity-compensated (004 eq. 1-2), with the sensor's bias, noise and sample rate."""
        ...

    @property
    def sampled_at(self) -> float:
        """When the latest reading was taken (the cell's clock): a filter takes each sample once."""
        ...

    @property
    def filtering(self) -> WrenchFilterSpec | None:
        """The filter the cell declares for these readings (None: none, or applied already)."""
        ...

    def zero(self) -> None:
        """Take the present reading as zero (tare), as one zeroes a real sensor out of contact."""
        ...


@runtime_checkable
class HoleEstimate(Protocol):
    """Perception of the hole: where vision places it, error included."""

    def perceived_hole_pose(self) -> Pose:
        """The hole's `hole` frame in `world` as the vision system reports it."""
        ...


class LocatedHole:
    """The hole estimate a localising leaf provides (`LocateHole`, 002 sec. 2) on a cell that has
    none of its own (`sensors.perception.kind: camera`): the pose it located, from then on."""

    __slots__ = ("_pose",)

    def __init__(self, pose: Pose) -> None:
        pose = Pose(pose.position.copy(), pose.quaternion.copy())
        for array in (pose.position, pose.quaternion):
            array.setflags(write=False)
        self._pose = pose

    def perceived_hole_pose(self) -> Pose:
        return self._pose


@runtime_checkable
class Camera(Protocol):
    """An RGB-D camera; rendering is costly, so a frame is taken only when a leaf asks."""

    def frame(self) -> RGBDFrame: ...


@runtime_checkable
class Hand(Protocol):
    """A torque-controlled multi-finger hand (001 sec. II-III)."""

    def joint_positions(self) -> np.ndarray:
        """Finger joint angles (rad), finger by finger."""
        ...

    def fingertip_positions(self) -> np.ndarray:
        """(fingers, 3) fingertip positions in the hand's palm frame (m)."""
        ...

    def command_joint_torques(self, torques: np.ndarray) -> None:
        """Joint torques (N m) until the next command."""
        ...

    # What a torque-controlled hand's driver knows from its kinematic and dynamic model, for
    # 001's control laws (eq. 12-15: J, tau_g, tau_f):

    @property
    def fingertip_radius(self) -> float:
        """The round fingertips' radius (m): they roll on what they hold."""
        ...

    @property
    def joint_friction(self) -> np.ndarray:
        """Each joint's Coulomb friction (N m), as calibrated: what tau_f compensates."""
        ...

    def joint_velocities(self) -> np.ndarray:
        """Finger joint velocities (rad/s), finger by finger."""
        ...

    def fingertip_jacobians(self) -> np.ndarray:
        """(fingers, 3, joints per finger): each fingertip's translational Jacobian in the palm
        frame."""
        ...

    def gravity_torques(self) -> np.ndarray:
        """The joint torques that hold the fingers' own weight in their present posture."""
        ...


@runtime_checkable
class HoldingArm(Protocol):
    """The arm that holds the part with the hole as a compliant fixture (001 sec. IV: task-space
    position control with a medium gain, eq. 15)."""

    def tcp_pose(self) -> Pose:
        """Where it grips the part (its grasp frame), world."""
        ...

    def held_target(self) -> Pose:
        """The pose its eq. 15 law regulates the grasp frame to now."""
        ...

    def hold_at(self, target: Pose) -> None:
        """Regulate the grasp frame to `target` under eq. 15 until the next command."""
        ...

    def turn_tool(self, angle: float) -> None:
        """The grasp frame turned by `angle` about its z (its hand measured the held part turning,
        001 eq. 11): the eq. 15 target turns with it, nothing moves."""
        ...


CAPABILITIES: dict[Capability, tuple[type, str]] = {
    Capability.ARM: (CartesianArm, "a Cartesian arm"),
    Capability.WRIST: (WristSensor, "a wrist force/torque sensor"),
    Capability.PERCEPTION: (HoleEstimate, "a hole estimate (perception)"),
    Capability.CAMERA: (Camera, "an RGB-D camera"),
    Capability.HAND: (Hand, "a dexterous hand"),
    Capability.HOLDING_ARM: (HoldingArm, "an arm holding the part (001 eq. 15)"),
    Capability.LEFT_HAND: (Hand, "a second hand, on the holding arm"),
}
"""Capability name -> (protocol, what it is, in words for diagnostics)."""
