"""One seeded episode of a MuJoCo cell: draws the randomised world, advances physics one control
period at a time with `mj_step(nstep=k)`, watches for physics faults, and publishes sensors."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_from_tilt, quat_mul
from pegbt.sim.config import CellConfig, Range
from pegbt.sim.embodiment import ArmDriver
from pegbt.sim.perception import perceive
from pegbt.sim.robot import SimRobot
from pegbt.sim.sensors import ForceSensor, contact_wrench, to_tcp
from pegbt.sim.world import fixture_quat

STREAMS = ("peg", "hole", "perception", "friction", "sensor")  # append only: order fixes seeds
WARNINGS = [w for w in mujoco.mjtWarning.__members__.values() if w != mujoco.mjtWarning.mjNWARNING]
FAULTS = ("nan", "warning", "penetration")


def _draw(rng: np.random.Generator, r: Range) -> float:
    return float(rng.uniform(r.low, r.high)) if r.high > r.low else r.low


class MujocoEpisode:
    def __init__(
        self, config: CellConfig, model: mujoco.MjModel, seed: int, is_newest: Callable[[], bool] = lambda: True
    ) -> None:
        self.config = config
        self.model = model
        self.data = mujoco.MjData(model)
        self.seed = seed
        self.is_newest = is_newest
        self.control_period = config.control_period
        self.time_limit = config.time_limit
        self.nstep = max(1, round(config.control_period / config.physics.timestep))
        self.monitor_substeps = False  # step one physics step at a time to see transient depths
        self.max_penetration = 0.0
        self.fault: str | None = None
        streams = dict(
            zip(
                STREAMS,
                (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(len(STREAMS))),
                strict=True,
            )
        )

        m = model
        self.ids = {
            "tcp": m.site("tcp").id,
            "wrist": m.site("wrist").id,
            "hole": m.site("hole0").id,
            "peg": m.body("peg").id,
            "fixture": m.body("fixture").id,
        }
        self.force_adr = m.sensor_adr[m.sensor("wrist_force").id]
        self.torque_adr = m.sensor_adr[m.sensor("wrist_torque").id]
        slide = m.joint("ee_slide0").id
        self.ee_qpos, self.ee_dof = int(m.jnt_qposadr[slide]), int(m.jnt_dofadr[slide])
        self.peg_geoms = np.flatnonzero(m.geom_bodyid == self.ids["peg"])
        self.flange = np.array([0.0, 0.0, config.peg.grasp_length])
        self.payload_mass = float(m.body_mass[self.ids["peg"]])

        self._randomise_world(streams["hole"], streams["friction"])
        self.arm = ArmDriver(m, self.data, config.embodiment)
        mujoco.mj_forward(m, self.data)
        self.hole_pose_at_start = self.true_hole_pose()
        self.perceived_hole = perceive(config.perception, self.hole_pose_at_start, streams["perception"])
        self._place_peg(streams["peg"])
        self.sensor = ForceSensor(config.force_sensor, streams["sensor"])
        self.robot = SimRobot(self)
        self.clock = self.robot
        self._update_sensor()

    # --- setting up ------------------------------------------------------------------------

    def _randomise_world(self, hole_rng: np.random.Generator, friction_rng: np.random.Generator) -> None:
        """The model is shared by a cell's episodes: every field an episode changes is set here."""
        fx, rnd, m = self.config.fixture, self.config.random, self.model
        shift = np.array([_draw(hole_rng, rnd.hole_shift), _draw(hole_rng, rnd.hole_shift), 0.0])
        yaw = fx.yaw + _draw(hole_rng, rnd.hole_yaw)
        tilt = fx.tilt + _draw(hole_rng, rnd.hole_tilt)
        direction = fx.tilt_direction + _draw(hole_rng, rnd.hole_tilt_direction)
        body = self.ids["fixture"]
        m.body_pos[body] = np.asarray(fx.position) + shift
        m.body_quat[body] = fixture_quat(tilt, direction, yaw)
        m.geom_friction[:, 0] = _draw(friction_rng, rnd.friction)
        self.data.qpos[:] = m.qpos0

    def _place_peg(self, rng: np.random.Generator) -> None:
        """Start the peg above the true hole: tip offset radially, its lowest edge raised by the
        drawn height along the hole axis, the peg axis tilted at a random azimuth (000: 20-50
        deg), turned about its own axis."""
        rnd = self.config.random
        hole = self.perceived_hole if rnd.start_from == "perceived" else self.hole_pose_at_start
        offset = _draw(rng, rnd.peg_offset)
        height = _draw(rng, rnd.peg_height)
        tilt = _draw(rng, rnd.peg_tilt)
        axial = _draw(rng, rnd.peg_axial)
        azimuth = float(rng.uniform(0, 2 * math.pi))
        tilt_azimuth = float(rng.uniform(0, 2 * math.pi))
        height += self.peg_reach() * math.sin(tilt)
        local = np.array([offset * math.cos(azimuth), offset * math.sin(azimuth), height])
        quat = quat_mul(
            hole.quaternion, quat_mul(quat_from_tilt(tilt, tilt_azimuth), quat_from_axis_angle([0, 0, 1.0], axial))
        )
        self.set_tcp_pose(Pose(hole.transform_point(local), quat))

    def peg_reach(self) -> float:
        """How far the peg reaches from its own axis (corner or radius, plus a key tab): a peg
        tilted by t needs its tip this times sin t above a face to start clear of it."""
        peg = self.config.peg
        return peg.size / 2 * (1.0 if peg.shape == "round" else math.sqrt(2)) + peg.key_height

    def set_tcp_pose(self, pose: Pose) -> None:
        """Teleport the peg (at rest) and servo it there; for setting up episodes and tests."""
        d = self.data
        q, v = self.ee_qpos, self.ee_dof  # the three slides, then the ball joint
        d.qpos[q : q + 3] = pose.position
        d.qpos[q + 3 : q + 7] = pose.quaternion / np.linalg.norm(pose.quaternion)
        d.qvel[v : v + 6] = 0.0
        self.arm.hold(pose)
        mujoco.mj_forward(self.model, d)

    # --- the runner's side -----------------------------------------------------------------

    @property
    def time(self) -> float:
        return float(self.data.time)

    def advance(self) -> None:
        if not self.is_newest():
            raise RuntimeError("a newer episode of this cell has started: its model settings are not this episode's")
        if self.fault is not None:
            return
        m, d = self.model, self.data
        if self.monitor_substeps:
            for _ in range(self.nstep):
                mujoco.mj_step(m, d)
                self._check_penetration()
        else:
            mujoco.mj_step(m, d, self.nstep)
        self._check_faults()
        self._update_sensor()

    def abort_reason(self) -> str | None:
        return self.fault

    def wrist_force(self) -> float:
        return float(np.linalg.norm(self.measured_wrench()[:3]))

    def sample(self) -> dict[str, Any]:
        return {
            "t": self.time,
            "wrench": self.measured_wrench().tolist(),
            "tcp": self.data.site_xpos[self.ids["tcp"]].tolist(),
            "depth": self.insertion_depth(),
        }

    def close(self) -> None:
        self.data = None  # type: ignore[assignment]

    # --- faults ----------------------------------------------------------------------------

    def _check_penetration(self) -> float:
        d = self.data
        depth = float(-d.contact.dist[: d.ncon].min()) if d.ncon else 0.0
        self.max_penetration = max(self.max_penetration, depth)
        return depth

    def _check_faults(self) -> None:
        d = self.data
        if not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()):
            self.fault = "physics: state is not finite (NaN or inf in qpos/qvel)"
            return
        for w in WARNINGS:
            if d.warning[w].number:
                self.fault = f"physics: MuJoCo warning {w.name.removeprefix('mjWARN_')} (info {d.warning[w].lastinfo})"
                return
        depth = self._check_penetration()
        limit = self.config.physics.penetration_limit
        if depth > limit:
            self.fault = f"physics: penetration {depth * 1e3:.3f} mm beyond the {limit * 1e3:.3f} mm bound"

    def inject_fault(self, kind: str) -> None:
        """Break the physics for fault-handling tests: a NaN velocity, a NaN control (MuJoCo
        warns BADCTRL), or the peg teleported deep into the fixture's top face."""
        if kind == "nan":
            self.data.qvel[0] = math.nan
        elif kind == "warning":
            self.data.ctrl[0] = math.nan
        elif kind == "penetration":
            hole = self.true_hole_pose()
            radius = self.config.target_hole.size
            inside = hole.transform_point(np.array([radius * 1.2, 0.0, -0.004]))
            self.set_tcp_pose(Pose(inside, hole.quaternion))
        else:
            raise ValueError(f"unknown fault {kind!r}; one of {', '.join(FAULTS)}")

    # --- readings (the robot reads these; tests and reports may read the true ones) ---------

    def _site_pose(self, site: str) -> Pose:
        d, i = self.data, self.ids[site]
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, d.site_xmat[i])
        return Pose(d.site_xpos[i].copy(), quat)

    def tcp_pose(self) -> Pose:
        return self._site_pose("tcp")

    def tcp_twist(self) -> np.ndarray:
        vel = np.empty(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_SITE, self.ids["tcp"], vel, 0)
        return np.concatenate([vel[3:], vel[:3]])

    def true_hole_pose(self) -> Pose:
        return self._site_pose("hole")

    def frame_axes(self, frame: str | Pose) -> np.ndarray:
        if isinstance(frame, Pose):
            return frame.rotation
        if frame == "world":
            return np.eye(3)
        if frame == "tcp":
            return self.data.site_xmat[self.ids["tcp"]].reshape(3, 3).copy()
        raise ValueError(f"unknown frame {frame!r}: 'world', 'tcp' or a Pose")

    def insertion_depth(self) -> float:
        d = self.data
        hole = self.ids["hole"]
        axis = d.site_xmat[hole].reshape(3, 3)[:, 2]
        return float(-axis @ (d.site_xpos[self.ids["tcp"]] - d.site_xpos[hole]))

    def axis_angle(self) -> float:
        """Angle (rad) between the peg axis and the hole axis."""
        d = self.data
        peg = d.site_xmat[self.ids["tcp"]].reshape(3, 3)[:, 2]
        hole = d.site_xmat[self.ids["hole"]].reshape(3, 3)[:, 2]
        return float(np.arccos(np.clip(peg @ hole, -1.0, 1.0)))

    def inserted(self) -> bool:
        s = self.config.success
        return self.insertion_depth() >= s.depth and self.axis_angle() <= s.angle

    def _sensor_frame_wrench(self) -> tuple[np.ndarray, np.ndarray]:
        d, m = self.data, self.model
        wrist = self.ids["wrist"]
        return contact_wrench(
            d.sensordata[self.force_adr : self.force_adr + 3],
            d.sensordata[self.torque_adr : self.torque_adr + 3],
            d.site_xmat[wrist].reshape(3, 3),
            d.site_xpos[wrist],
            self.payload_mass,
            d.xipos[self.ids["peg"]],
            m.opt.gravity,
        )

    def _update_sensor(self) -> None:
        force, torque = self._sensor_frame_wrench()
        if self.sensor.update(self.time, np.concatenate([force, torque])):
            v = self.sensor.value
            self._measured = to_tcp(v[:3], v[3:], self.flange, np.eye(3))

    def measured_wrench(self) -> np.ndarray:
        return self._measured.copy()

    def contact_wrench_from_contacts(self) -> np.ndarray:
        """Sum of the contact forces on the peg, in tcp about the tip, from MuJoCo's contact
        list: the ground truth the wrist reading is checked against."""
        d, m = self.data, self.model
        tcp = self.tcp_pose()
        force, torque = np.zeros(3), np.zeros(3)
        local = np.empty(6)
        for i in range(d.ncon):
            c = d.contact[i]
            on_peg = c.geom2 in self.peg_geoms
            if not (on_peg or c.geom1 in self.peg_geoms):
                continue
            mujoco.mj_contactForce(m, d, i, local)
            frame = c.frame.reshape(3, 3)  # rows are the contact axes; force acts on geom2
            f = frame.T @ local[:3] * (1.0 if on_peg else -1.0)
            force += f
            torque += np.cross(c.pos - tcp.position, f)
        rot = tcp.rotation.T
        return np.concatenate([rot @ force, rot @ torque])
