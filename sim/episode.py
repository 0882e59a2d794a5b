"""One seeded episode of a MuJoCo cell (the `Episode` contract of `pegbt.trees.cell`,
structurally): it composes the parts, each with one job, over its own copy of the cell's model
and its own data, so that episodes of one cell may advance side by side.

- `sim.randomise`: the seeded world and start pose;
- `sim.physics`: stepping one control period at a time and the fault monitor;
- `sim.arm`, `sim.sensors`, `sim.perception`: the capabilities `arm`, `wrist`, `perception`;
- `sim.task`: the judge and the ground truth.
"""

from __future__ import annotations

import copy
import math

import mujoco
import numpy as np

from pegbt.core.pose import Pose
from pegbt.sim.arm import SimArm
from pegbt.sim.config import CellConfig
from pegbt.sim.embodiments import make_driver
from pegbt.sim.handles import Ids
from pegbt.sim.holder import Holder
from pegbt.sim.joint_arm import JointArmDriver
from pegbt.sim.perception import SimHoleEstimate, perceive
from pegbt.sim.physics import FAULTS, Physics, SimClock
from pegbt.sim.randomise import randomise_world, start_pose, streams
from pegbt.sim.sensors import SimWristSensor
from pegbt.sim.task import InsertionTask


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
        perception = SimHoleEstimate(
            perceive(config.perception, hole, rng["perception"]), self.task.true_hole_pose if follows else None
        )
        if config.random.start_from == "perceived":
            hole = perception.perceived_hole_pose()
        self.set_tcp_pose(start_pose(config, hole, rng["peg"]))
        self._wrist = SimWristSensor(self.model, self.data, ids, config, rng["sensor"])
        self._arm = SimArm(self.model, self.data, ids, self._driver, config)
        self.capabilities = {"arm": self._arm, "wrist": self._wrist, "perception": perception}

    def advance(self) -> None:
        """Apply the latest command for one control period, unless a fault has stopped the
        physics, and take the wrist sensor's sample if one is due."""
        if self.physics.fault is not None:
            return
        self.physics.step()
        self._wrist.update()

    def close(self) -> None:
        """Nothing to release: the episode's model and data go with it."""

    # --- setting up episodes and tests -----------------------------------------------------

    def set_tcp_pose(self, pose: Pose) -> None:
        """Teleport the peg (at rest) and servo it there."""
        self._driver.place(pose)
        mujoco.mj_forward(self.model, self.data)
        if self._arm is not None:  # none yet while the episode is being made
            self._arm.forget_pose()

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
