"""The judge of an insertion episode (the `Task` contract of `pegbt.trees.engine.cell_contract`, structurally):
termination on a physics fault, the verdict on the tree's outcome against the true insertion,
metrics, and the privileged ground truth that tests, data generators and benchmarks may read
and skills never see (docs/design.md, "The task and judge")."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from pegbt.core.pose import Pose
from pegbt.core.verdict import Outcome, Verdict
from pegbt.sim.config import CellConfig
from pegbt.sim.fixtures import peg_reach
from pegbt.sim.handles import Ids, site_pose
from pegbt.sim.physics import Physics


class InsertionTask:
    """Success is the peg at least `success.depth` into the target hole with the axes within
    `success.angle` of each other."""

    def __init__(
        self, model: mujoco.MjModel, data: mujoco.MjData, ids: Ids, physics: Physics, config: CellConfig
    ) -> None:
        self._model, self._data, self._ids, self._physics = model, data, ids, physics
        self._config = config

    def should_terminate_episode(self) -> str | None:
        return self._physics.fault

    def judge(self, tree_status: Outcome) -> Verdict:
        """Success when the tree succeeded and the peg is truly in; when the tree did not
        succeed the reason is left to the runner (the tree's own)."""
        if tree_status != Outcome.SUCCESS:
            return Verdict(False)
        if self.inserted():
            return Verdict(True)
        s = self._config.success
        return Verdict(
            False,
            f"task: not inserted (true depth {self.insertion_depth() * 1e3:.2f} mm of {s.depth * 1e3:g} mm, "
            f"axes {math.degrees(self.axis_angle()):.1f} deg apart)",
        )

    def metrics(self) -> dict[str, Any]:
        return {"depth": self.insertion_depth(), "axis_angle": self.axis_angle()}

    # --- ground truth ---------------------------------------------------------------------

    def true_hole_pose(self) -> Pose:
        return site_pose(self._data, self._ids.hole)

    def insertion_depth(self) -> float:
        """How far (m) the peg tip is below the hole's entry, along the hole axis."""
        d, ids = self._data, self._ids
        axis = d.site_xmat[ids.hole].reshape(3, 3)[:, 2]
        return float(-axis @ (d.site_xpos[ids.peg_tip] - d.site_xpos[ids.hole]))

    def axis_angle(self) -> float:
        """Angle (rad) between the peg axis and the hole axis."""
        d, ids = self._data, self._ids
        peg = d.site_xmat[ids.peg_tip].reshape(3, 3)[:, 2]
        hole = d.site_xmat[ids.hole].reshape(3, 3)[:, 2]
        return float(np.arccos(np.clip(peg @ hole, -1.0, 1.0)))

    def peg_tip_pose(self) -> Pose:
        """The peg's own tip frame in world (on a hand cell the tcp is only where the grasp
        puts it)."""
        return site_pose(self._data, self._ids.peg_tip)

    def peg_in_hand(self) -> Pose | None:
        """The peg's tip frame in the palm's frame, on a hand cell (None otherwise): how far the
        peg has slipped or turned in the grasp."""
        ids = self._ids
        if ids.hand is None:
            return None
        d = self._data
        palm = Pose(d.xpos[ids.hand.palm].copy(), d.xquat[ids.hand.palm].copy())
        return site_pose(d, ids.peg_tip).relative_to(palm)

    def part_in_hand(self) -> Pose | None:
        """The hole frame in the holding hand's palm frame, where a second hand holds the part
        (`embodiment.holder_grip: hand`; None otherwise): how far the part has slipped or turned
        in that grasp."""
        holder = self._ids.holder
        if holder is None or holder.hand is None:
            return None
        d = self._data
        palm = Pose(d.xpos[holder.hand.palm].copy(), d.xquat[holder.hand.palm].copy())
        return self.true_hole_pose().relative_to(palm)

    def inserted(self) -> bool:
        s = self._config.success
        return self.insertion_depth() >= s.depth and self.axis_angle() <= s.angle

    def tip_in_mouth(self) -> bool:
        """000's three-point contact as ground truth (sec. 2.1): the lowest point of the tip
        face's rim below the hole entry and inside the bore, and the peg touching the fixture."""
        d, ids = self._data, self._ids
        hole, tcp = self.true_hole_pose(), site_pose(d, ids.peg_tip)
        axis = tcp.z_axis
        down = -hole.z_axis - (-hole.z_axis @ axis) * axis  # towards the lowest rim point, in the tip face
        size = float(np.linalg.norm(down))
        lowest = tcp.position + (self._config.peg.size / 2 * down / size if size > 1e-12 else 0.0)
        local = hole.rotation.T @ (lowest - hole.position)
        inside = float(np.hypot(local[0], local[1])) < self._config.target_hole.size / 2
        peg = set(ids.peg_geoms.tolist())
        touching = any({d.contact[i].geom1, d.contact[i].geom2} & peg for i in range(d.ncon))
        return local[2] < 0.0 and inside and touching

    def peg_reach(self) -> float:
        """`sim.fixtures.peg_reach` of this cell's peg: for placing a tilted peg clear of a face."""
        return peg_reach(self._config.peg)

    def contact_wrench_from_contacts(self) -> np.ndarray:
        """Sum of the contact forces on the peg, in tcp about the tip, from MuJoCo's contact
        list: the ground truth the wrist reading is checked against."""
        d, m, ids = self._data, self._model, self._ids
        tcp = site_pose(d, ids.peg_tip)
        force, torque = np.zeros(3), np.zeros(3)
        local = np.empty(6)
        for i in range(d.ncon):
            c = d.contact[i]
            on_peg = c.geom2 in ids.peg_geoms
            if not (on_peg or c.geom1 in ids.peg_geoms):
                continue
            mujoco.mj_contactForce(m, d, i, local)
            frame = c.frame.reshape(3, 3)  # rows are the contact axes; force acts on geom2
            f = frame.T @ local[:3] * (1.0 if on_peg else -1.0)
            force += f
            torque += np.cross(c.pos - tcp.position, f)
        rot = tcp.rotation.T
        return np.concatenate([rot @ force, rot @ torque])
