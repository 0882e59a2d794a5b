"""One seeded episode of a MuJoCo cell (the `Episode` contract of `pegbt.trees.engine.cell_contract`,
structurally): it composes the parts, each with one job, over its own copy of the cell's model
and its own data, so that episodes of one cell may advance side by side.

- `sim.randomise`: the seeded world and start pose;
- `sim.physics`: stepping one control period at a time and the fault monitor;
- `sim.arm`, `sim.sensors`, `sim.perception`, `sim.camera`: the capabilities `arm`, `wrist`,
  `perception`, `camera`;
- `sim.task`: the judge and the ground truth.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import mujoco
import numpy as np

from pegbt.core.capability_names import Capability
from pegbt.core.pose import Pose, quat_from_axis_angle
from pegbt.sim.arm import SimArm
from pegbt.sim.camera import SimCamera
from pegbt.sim.config import CellConfig
from pegbt.sim.embodiments import make_driver
from pegbt.sim.hand_driver import SimHand
from pegbt.sim.handles import Ids
from pegbt.sim.holder import Holder
from pegbt.sim.joint_arm import JointArmDriver
from pegbt.sim.perception import SimHoleEstimate, perceive
from pegbt.sim.physics import FAULTS, Physics, SimClock
from pegbt.sim.randomise import randomise_world, start_pose, streams
from pegbt.sim.task import InsertionTask
from pegbt.sim.wrist_sensor import SimWristSensor


class MujocoEpisode:
    def __init__(self, config: CellConfig, model: mujoco.MjModel, ids: Ids, seed: int) -> None:
        self.config, self.seed, self._ids = config, seed, ids
        self.control_period = config.control_period
        self.time_limit = config.time_limit
        self.model = copy.copy(model)  # a deep copy (0.2 ms): the cell's model never changes
        self.data = mujoco.MjData(self.model)
        self.clock = SimClock(self.data)
        self._driver = make_driver(self.model, self.data, ids, config)
        self.holder = Holder(self.model, self.data, ids.holder, config) if ids.holder is not None else None
        controllers = [self._driver] if isinstance(self._driver, JointArmDriver) else []
        if self.holder is not None:
            controllers.append(self.holder.driver)
        self.physics = Physics(self.model, self.data, config, controllers)
        self.task = InsertionTask(self.model, self.data, ids, self.physics, config)
        rng = streams(seed)
        self._arm: SimArm | None = None

        randomise_world(self.model, ids, config, rng["hole"], rng["friction"])
        if self.holder is not None:
            self.holder.place(ids.fixture)
        mujoco.mj_forward(self.model, self.data)
        hole = self.task.true_hole_pose()
        moves = config.fixture.mount == "compliant" or self.holder is not None
        follows = config.perception.follows_mount and moves
        # drawn on a camera cell too, whose estimate is the one LocateHole provides: seeds stay as they were
        perception = SimHoleEstimate(
            perceive(config.perception, hole, rng["perception"]), self.task.true_hole_pose if follows else None
        )
        if config.random.start_from == "perceived":  # never on a camera cell (the cell file refuses it)
            hole = perception.perceived_hole_pose()
        start = start_pose(config, hole, rng["peg"])
        if ids.hand is not None:
            start = self._stand_peg(start)
        self.set_tcp_pose(start)
        self._wrist = SimWristSensor(self.model, self.data, ids, config, rng["sensor"])
        self._arm = SimArm(self.model, self.data, ids, self._driver, config, self._wrist)
        self.capabilities: dict[str, Any] = {Capability.ARM: self._arm, Capability.WRIST: self._wrist}
        if config.perception.kind != "camera":
            self.capabilities[Capability.PERCEPTION] = perception
        if ids.hand is not None:
            self.capabilities[Capability.HAND] = SimHand(self.model, self.data, ids.hand)
        if self.holder is not None:
            assert ids.holder is not None  # the holder was made from them
            self.capabilities[Capability.HOLDING_ARM] = self.holder
            if ids.holder.hand is not None:
                left = SimHand(self.model, self.data, ids.holder.hand)
                self.capabilities[Capability.LEFT_HAND] = left
        self._cameras = [
            SimCamera(self.model, self.data, int(camera_id), camera, self.clock, rng["camera"])
            for camera_id, camera in zip(ids.cameras, config.cameras, strict=True)
        ]
        if self._cameras:
            self.capabilities[Capability.CAMERA] = self._cameras[0]

    @property
    def cameras(self) -> tuple[SimCamera, ...]:
        """Every camera of the cell, in the cell file's order (the `camera` capability is the first)."""
        return tuple(self._cameras)

    def advance(self) -> None:
        """Apply the latest command for one control period, unless a fault has stopped the
        physics, and take the wrist sensor's sample if one is due."""
        if self.physics.fault is not None:
            return
        self.physics.step()
        self._wrist.update()

    def close(self) -> None:
        """Release the camera's renderer, if a frame was taken; the model and data go with the
        episode."""
        for camera in self._cameras:
            camera.close()

    # --- setting up episodes and tests -----------------------------------------------------

    def set_tcp_pose(self, pose: Pose) -> None:
        """Teleport the tcp (at rest: the peg, or the hand on a hand cell) to `pose` and servo it
        there."""
        self._driver.place(pose)
        mujoco.mj_forward(self.model, self.data)
        if self._arm is not None:  # none yet while the episode is being made
            self._arm.forget_pose()

    def _stand_peg(self, start: Pose) -> Pose:
        """A hand cell's start: the peg upright on the table at the stand, turned about its axis
        as `start` is (001: axial error 0-180 deg), at rest; the hand's grasp frame on it with
        the fingers open at their rest posture. Returns the grasp frame's pose."""
        hand, ids, d = self.config.hand, self._ids, self.data
        assert hand is not None and ids.hand is not None  # a hand cell's
        key = start.rotation[:, 0]
        pose = Pose(np.asarray(hand.peg_stand, float), quat_from_axis_angle([0, 0, 1.0], math.atan2(key[1], key[0])))
        d.qpos[ids.peg_qpos : ids.peg_qpos + 3] = pose.position
        d.qpos[ids.peg_qpos + 3 : ids.peg_qpos + 7] = pose.quaternion
        d.qvel[ids.peg_dof : ids.peg_dof + 6] = 0.0
        per_finger = len(ids.hand.qpos) // len(ids.hand.tips)
        for finger in range(len(ids.hand.tips)):
            joints = ids.hand.qpos[finger * per_finger : (finger + 1) * per_finger]
            d.qpos[joints] = [0.0, *hand.rest_flexion]  # abduction 0, then the flexions
        self.model.geom_friction[ids.hand.tip_geoms, 0] = hand.tip_friction  # randomise_world set every geom's
        return pose

    def inject_fault(self, kind: str) -> None:
        """Break the physics for fault-handling tests: a NaN velocity, a NaN control (MuJoCo
        warns BADCTRL), or the peg teleported deep into the fixture's top face."""
        if kind == "nan":
            self.data.qvel[0] = math.nan
        elif kind == "warning":
            self.data.ctrl[0] = math.nan
        elif kind == "penetration":
            hole = self.task.true_hole_pose()
            radius = self.config.target_hole.size
            inside = hole.transform_point(np.array([radius * 1.2, 0.0, -0.004]))
            self.set_tcp_pose(Pose(inside, hole.quaternion))
        else:
            raise ValueError(f"unknown fault {kind!r}; one of {', '.join(FAULTS)}")
