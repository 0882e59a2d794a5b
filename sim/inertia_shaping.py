"""Operational-space inertia shaping: a jointed arm rendering the floating end effector's mass
and inertia at its tcp, from the wrist force/torque measurement, so that a tree tuned on the
floating effector meets the same dynamics on the arm (issue 17).

The arm's tcp obeys Lambda(q) x'' = F + f_ext (Khatib 1987, the operational-space formulation;
Lambda = (J M^-1 J^T)^-1, the Coriolis term left out as in `sim.joint_arm`), f_ext the wrench
the environment exerts on the tool. Commanding

    F = Lambda M_d^-1 F_imp + (Lambda M_d^-1 - I) f_ext

turns it into M_d x'' = F_imp + f_ext: the impedance law's wrench F_imp (`sim.joint_arm`) acting
on the desired inertia M_d (Siciliano et al. 2009, sec. 9.3, impedance control with force
measurement, u = B y + n + J^T h_e with y = J^-1 M_d^-1 (... - h_e); Ott 2008, "Cartesian
Impedance Control of Redundant and Flexible-Joint Robots", sec. 3.2). Ott writes the last term
with (I - Lambda M_d^-1) and the wrench the robot exerts; here f_ext is the one it receives.

M_d is the floating end effector's: `embodiment.mass` and `inertia` at its centre, the peg's
grasp length above the tcp, with the tool's own body added (it rides on both), as a spatial
inertia about the tcp, constant in the tcp frame.

The measured wrench is one physics step old (MuJoCo computes the force sensor with the
constraint forces, after the controls), and MuJoCo's contacts answer a control within the same
step: fed back raw, a push of (Lambda M_d^-1 - I) times the last contact wrench is met by a
contact wrench that much smaller, and with Lambda M_d^-1 near 5 (7-13 kg against 2 kg) the
loop alternates and grows. The feedback therefore uses a filtered wrench,

    f <- f + M_d Lambda^-1 (f_meas - f),

the gain that settles that loop in one step (the filtered wrench then equals the contact's
wrench with the shaping on); forces slower than about Lambda M_d^-1 steps (5 ms in translation)
are shaped, faster ones meet the arm's own inertia.
"""

from __future__ import annotations

import mujoco
import numpy as np

from pegbt.sim.config import CellConfig

SINGULAR_DAMPING = 0.01  # 1/kg: where Lambda's damped inverse departs from Lambda (DLS's lambda)


def spatial_inertia(mass: float, com: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """The 6x6 inertia of a rigid body about a point, for twists [v; w] of that point and
    wrenches [f; moment about it]: `com` its centre from the point, `inertia` (3x3) about the
    centre, all in one frame."""
    c = np.array([[0.0, -com[2], com[1]], [com[2], 0.0, -com[0]], [-com[1], com[0], 0.0]])
    result = np.zeros((6, 6))
    result[:3, :3] = mass * np.eye(3)
    result[:3, 3:] = -mass * c
    result[3:, :3] = mass * c
    result[3:, 3:] = inertia - mass * c @ c
    return result


class InertiaShaping:
    """One arm's shaping in one episode: call `wrench` every physics step with the impedance
    wrench, after the Jacobian of the step is computed."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        cell: CellConfig,
        tcp: int,
        wrist: int,
        payload: int,
        sensors: tuple[int, int],
        refresh_every: int,
        subtree: bool,
    ) -> None:
        """`tcp`, `wrist`: sites (the tcp and the force/torque sensor's); `payload`: the body the
        sensor carries, with its subtree if `subtree` (a hand's palm and fingers, as
        `sim.sensors.SimWristSensor` counts it); `sensors`: the sensordata addresses of its force
        and torque; `refresh_every`: physics steps between two updates of Lambda (a period)."""
        self.model, self.data = model, data
        self._config, self._grasp_length = cell.embodiment, cell.peg.grasp_length
        self._tcp, self._payload = tcp, payload
        self._desired_local: np.ndarray | None = None  # M_d in the tcp frame, from the first step's kinematics
        self._desired_inv_local = np.eye(6)
        self._tcp_rot = data.site_xmat[tcp].reshape(3, 3)
        self._tcp_pos = data.site_xpos[tcp]
        self._force = data.sensordata[sensors[0] : sensors[0] + 3]
        self._torque = data.sensordata[sensors[1] : sensors[1] + 3]
        self._wrist_rot = data.site_xmat[wrist].reshape(3, 3)
        self._wrist_pos = data.site_xpos[wrist]
        self._payload_mass = float(model.body_subtreemass[payload] if subtree else model.body_mass[payload])
        self._payload_com = data.subtree_com[payload] if subtree else data.xipos[payload]
        self._gravity = model.opt.gravity
        self._solved = np.zeros((6, model.nv))
        self._rot6 = np.zeros((6, 6))
        self._inverse, self._factor = np.zeros((6, 6)), np.zeros((6, 6))
        self._filter_gain, self._desired_inv = np.zeros((6, 6)), np.zeros((6, 6))
        self._refresh_every = refresh_every
        self._steps_to_refresh = 0
        self._measured, self._out = np.zeros(6), np.zeros(6)
        self.filtered = np.zeros(6)  # the environment's wrench on the tool, world, about the tcp

    def _desired(self) -> np.ndarray:
        """M_d about the tcp in the tcp frame: the floating effector, its centre `grasp_length`
        up the tcp's z as `sim.embodiment.add_floating_arm` puts it, and the tool (the payload
        body's own inertia about the centre of what the sensor carries)."""
        m, d, tcp, payload = self.model, self.data, self._tcp, self._payload
        rot = d.site_xmat[tcp].reshape(3, 3)
        centre = np.array([0.0, 0.0, self._grasp_length])
        desired = spatial_inertia(self._config.mass, centre, self._config.inertia * np.eye(3))
        body_rot = rot.T @ d.ximat[payload].reshape(3, 3)  # the tool's principal axes in the tcp frame
        inertia = body_rot @ np.diag(m.body_inertia[payload]) @ body_rot.T
        com = rot.T @ (self._payload_com - d.site_xpos[tcp])  # a hand's fingers: their mass at their centre
        return desired + spatial_inertia(self._payload_mass, com, inertia)

    def reset(self) -> None:
        """Forget the filtered wrench (the arm was placed anew)."""
        self.filtered[:] = 0.0
        self._steps_to_refresh = 0

    def measured(self) -> np.ndarray:
        """The environment's wrench on the tool as the wrist sensor read it at the last step,
        world, about the tcp: minus the reading, less the tool's weight (as `sim.sensors`
        takes it out, 004 eq. 1-2)."""
        weight = self._payload_mass * self._gravity
        fx, fy, fz = (-(self._wrist_rot @ self._force) - weight).tolist()
        tx, ty, tz = (-(self._wrist_rot @ self._torque)).tolist()
        wx, wy, wz = weight.tolist()
        # the weight's moment about the sensor, then the force's from the sensor to the tcp
        cx, cy, cz = (self._payload_com - self._wrist_pos).tolist()
        rx, ry, rz = (self._wrist_pos - self._tcp_pos).tolist()
        out = self._measured
        out[:] = (
            fx,
            fy,
            fz,
            tx - (cy * wz - cz * wy) + (ry * fz - rz * fy),
            ty - (cz * wx - cx * wz) + (rz * fx - rx * fz),
            tz - (cx * wy - cy * wx) + (rx * fy - ry * fx),
        )
        return out

    def _refresh(self, jac: np.ndarray) -> None:
        """Lambda^-1, the factor of its damped inverse and M_d in world, from this step's
        configuration (once per control period: the arm moves under a millimetre in one)."""
        if self._desired_local is None:
            self._desired_local = self._desired()
            self._desired_inv_local = np.linalg.inv(self._desired_local)
        mujoco.mj_solveM(self.model, self.data, self._solved, jac)  # M^-1 J^T, as rows
        inverse = np.matmul(jac, self._solved.T, out=self._inverse)  # Lambda^-1 = J M^-1 J^T
        rot6 = self._rot6
        rot6[:3, :3] = rot6[3:, 3:] = self._tcp_rot
        self._filter_gain = rot6 @ self._desired_local @ rot6.T @ inverse  # M_d Lambda^-1
        self._desired_inv = rot6 @ self._desired_inv_local @ rot6.T
        # Lambda, damped as least squares damps an inverse (Lambda^-1 (Lambda^-2 + l^2 I)^-1):
        # it falls to zero at a singularity instead of growing without bound, and differs from
        # Lambda by under 2 % where the arm works (Lambda^-1's eigenvalues 0.07-10)
        square = np.matmul(inverse, inverse, out=self._factor)
        square.flat[::7] += SINGULAR_DAMPING**2
        mujoco.mju_cholFactor(square, 0.0)

    def wrench(self, impedance: np.ndarray, jac: np.ndarray) -> np.ndarray:
        """The wrench to command at the tcp (world) for the impedance law's `impedance`, with
        `jac` the tcp's 6 x nv Jacobian at this step."""
        if self._steps_to_refresh == 0:
            self._refresh(jac)
            self._steps_to_refresh = self._refresh_every
        self._steps_to_refresh -= 1
        # the filter that settles the delayed loop through the contacts in one step
        self.filtered += self._filter_gain @ (self.measured() - self.filtered)
        out = self._out
        mujoco.mju_cholSolve(out, self._factor, self._inverse @ (self._desired_inv @ (impedance + self.filtered)))
        return out - self.filtered
