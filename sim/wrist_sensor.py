"""The wrist force/torque sensor as a skill sees it (docs/design.md, "Frames, units, signs"):
gravity compensation (004 eq. 1-2), moved to the tcp, with the cell's bias, noise and sample
rate; `SimWristSensor` is the `wrist` capability. Its readings are raw, as a real sensor's: the
filter the cell declares is the skills' (`pegbt.skills.filters`)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pegbt.core.filtering import WrenchFilterSpec
from pegbt.core.vectors import cross3
from pegbt.sim.config import CellConfig, ForceSensorConfig
from pegbt.sim.handles import Ids


def contact_wrench(
    sensor_force: np.ndarray,
    sensor_torque: np.ndarray,
    sensor_rot: np.ndarray,
    sensor_pos: np.ndarray,
    payload_mass: float,
    payload_com: np.ndarray,
    gravity: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The wrench the environment exerts on the payload, in the sensor frame, about the sensor.

    MuJoCo's force/torque sensor reads what the parent (the arm) exerts on the child (the peg),
    so at rest the environment's share is minus the reading minus the peg's weight. This is
    004 eq. 1-2 with the zero offsets F_0, T_0 handled by the noise model: the weight is
    rotated into the sensor frame (^f_w R g_w) and its moment taken about the sensor through
    the centre of mass (the R_p cross-product matrix).
    """
    weight = sensor_rot.T @ (payload_mass * gravity)
    lever = sensor_rot.T @ (payload_com - sensor_pos)
    force = -sensor_force - weight
    torque = -sensor_torque - cross3(lever, weight)
    return force, torque


def to_tcp(
    force: np.ndarray, torque: np.ndarray, sensor_in_tcp: np.ndarray, sensor_rot_in_tcp: np.ndarray
) -> np.ndarray:
    """Re-express a wrench given in the sensor frame about the sensor origin in the tcp frame
    about the tcp origin."""
    f = sensor_rot_in_tcp @ force
    t = sensor_rot_in_tcp @ torque + cross3(sensor_in_tcp, f)
    return np.concatenate([f, t])


class ForceSensor:
    """Samples the true contact wrench at the sensor's rate and adds bias and Gaussian noise in
    the sensor frame, as a real transducer would; a filter is the skills' (`filtering`)."""

    def __init__(self, config: ForceSensorConfig, rng: np.random.Generator) -> None:
        self.config = config
        self.rng = rng
        self.period = 1.0 / config.rate
        self.std = np.array([config.noise[0]] * 3 + [config.noise[1]] * 3)
        # A zeroed sensor keeps no offset; otherwise the drift (F_0, T_0 of 004) stays in.
        self.bias = np.zeros(6) if config.compensate_bias else np.asarray(config.bias, float)
        self.next_sample = 0.0
        self.sampled_at = -math.inf  # none yet
        self.value = np.zeros(6)

    def due(self, time: float) -> bool:
        """A sample is due at `time`."""
        return time + 1e-12 >= self.next_sample

    def update(self, time: float, true_wrench_sensor: np.ndarray) -> bool:
        """Take a sample if one is due at `time`; returns whether the reading changed."""
        if not self.due(time):
            return False
        self.next_sample = (math.floor(time / self.period + 1e-9) + 1) * self.period
        self.value = true_wrench_sensor + self.bias + self.std * self.rng.standard_normal(6)
        self.sampled_at = time
        return True


class SimWristSensor:
    """The WristSensor capability of a MuJoCo episode: MuJoCo's force/torque reading at the
    wrist site, compensated for the peg's weight, through the `ForceSensor` model, in `tcp`."""

    def __init__(
        self, model: mujoco.MjModel, data: mujoco.MjData, ids: Ids, config: CellConfig, rng: np.random.Generator
    ) -> None:
        self._model, self._data, self._ids = model, data, ids
        self._sensor = ForceSensor(config.force_sensor, rng)
        self._flange = np.array([0.0, 0.0, config.peg.grasp_length])  # the wrist site in tcp
        self._flange_rot = np.eye(3)  # and its axes, those of tcp
        # a hand's palm carries its fingers: its subtree is the payload (a held peg's weight is
        # the environment's, as a real wrist sensor feels it until tared)
        held = ids.hand is not None
        self._payload_mass = float(model.body_subtreemass[ids.payload] if held else model.body_mass[ids.peg])
        # views into the data and model, which MuJoCo never reallocates: read every period
        # without building them again (issue 11)
        self._force = data.sensordata[ids.force : ids.force + 3]
        self._torque = data.sensordata[ids.torque : ids.torque + 3]
        self._wrist_rot = data.site_xmat[ids.wrist].reshape(3, 3)
        self._wrist_pos = data.site_xpos[ids.wrist]
        self._payload_com = data.subtree_com[ids.payload] if held else data.xipos[ids.peg]
        self._gravity = model.opt.gravity
        self._reading = np.zeros(6)
        self._tare = np.zeros(6)
        ft = config.force_sensor
        self.filtering = (
            None if ft.filter == "none" else WrenchFilterSpec(ft.filter, ft.window, ft.noise, ft.process_noise)
        )
        self.update()

    @property
    def sampled_at(self) -> float:
        return self._sensor.sampled_at

    def update(self) -> None:
        """Sample if a sample is due at the data's time; the episode calls it after each period."""
        time = float(self._data.time)
        if not self._sensor.due(time):  # the sensor's rate may be below the control rate
            return
        force, torque = contact_wrench(
            self._force,
            self._torque,
            self._wrist_rot,
            self._wrist_pos,
            self._payload_mass,
            self._payload_com,
            self._gravity,
        )
        if self._sensor.update(time, np.concatenate([force, torque])):
            v = self._sensor.value
            self._reading = to_tcp(v[:3], v[3:], self._flange, self._flange_rot)

    def wrench(self) -> np.ndarray:
        return self._reading - self._tare

    def turn_tcp(self, angle: float) -> None:
        """The tcp turned by `angle` about its z axis against the flange (a hand's in-hand
        rotation): readings are expressed in the turned frame from now on."""
        c, s = math.cos(angle), math.sin(angle)
        self._flange_rot = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ self._flange_rot

    def zero(self) -> None:
        self._tare = self._reading.copy()
