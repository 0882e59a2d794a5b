"""A torque-controlled arm (`sim.ur5e`) behind the same driver interface as the floating end
effector (`sim.embodiment.ArmDriver`), so that `sim.arm.SimArm` serves the CartesianArm protocol
over either. Commands arrive once per control period; the torques are recomputed at every
physics step (`before_step`, called by `sim.physics` between `mj_step1` and `mj_step2`, so each
uses the state of its own step).

The law is Cartesian impedance on the tcp with gravity compensation (Siciliano, Sciavicco,
Villani, Oriolo, "Robotics: Modelling, Planning and Control", 2009, sec. 8.6.1, eq. 8.110, the
operational-space PD with gravity compensation, u = g(q) + J^T K_P x~ - J^T K_D J q', with a
desired velocity and a feed-forward wrench added as in sec. 9.3's impedance control):

    tau = J^T (f_ff + K e + D (v_d - v)),   e = [x_d - x, rotvec(R_d R^T)],   v = J q'

with K, D diagonal in the frame the command names, and g(q) from MuJoCo's gravity compensation,
routed through the motors (`sim.ur5e`). In twist mode (speedL) the setpoint x_d moves at v_d
within the period and K, D are the twist servo's, as on the floating arm; in wrench mode x_d is
the target and v_d = 0. The Coriolis term is left out: the trees move slowly.

With `shaping` (`sim.inertia_shaping`, the peg arm by default) the wrench above acts on the
floating end effector's inertia instead of the arm's: tau = J^T (Lambda M_d^-1 (F + f) - f),
f the wrist's filtered reading; the holder runs the plain law.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pegbt.core.pose import Pose
from pegbt.sim import arm_limits, ur5e
from pegbt.sim.config import EmbodimentConfig
from pegbt.sim.handles import JointArmIds, site_pose
from pegbt.sim.ik import solve_ik
from pegbt.sim.inertia_shaping import InertiaShaping

_NO_WRENCH = np.zeros(6)
_NO_WRENCH.setflags(write=False)


class JointArmDriver:
    """One episode's arm controller, in its own model and data."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        site: int,
        arm: JointArmIds,
        config: EmbodimentConfig,
        wrist_in_site: np.ndarray,
        name: str = "arm",
        shaping: InertiaShaping | None = None,
    ) -> None:
        """`site`: the frame it is commanded at (the tcp); `wrist_in_site`: the wrist-2 centre
        in that frame, for the reach; `name`: how its faults begin; `shaping`: the inertia the
        tcp renders (`sim.inertia_shaping`), None for the arm's own."""
        self.model, self.data, self._tcp, self._arm = model, data, site, arm
        self._shaping = shaping
        first, count = int(arm.dofs[0]), len(arm.dofs)
        if list(arm.dofs) != list(range(first, first + count)) or list(arm.motors) != list(
            range(int(arm.motors[0]), int(arm.motors[0]) + count)
        ):
            raise ValueError(f"the arm's dofs {list(arm.dofs)} or motors {list(arm.motors)} are not consecutive")
        dofs, motors = slice(first, first + count), slice(int(arm.motors[0]), int(arm.motors[0]) + count)
        # views into arrays MuJoCo fills in place and never reallocates: every step reads them
        # without indexing anew (the step's Python cost is the point, see docs/design.md)
        self._full_jac = np.zeros((6, model.nv))
        self._jacp, self._jacr = self._full_jac[:3], self._full_jac[3:]
        self.jac = self._full_jac[:, dofs]  # the tcp's Jacobian at the last step
        self._qvel, self._ctrl = data.qvel[dofs], data.ctrl[motors]
        self._site_pos, self._site_mat = data.site_xpos[site], data.site_xmat[site]
        self._site_rot = self._site_mat.reshape(3, 3)
        self._rows = np.zeros((2, 6))  # the pose error and the twist, world
        self._quat, self._error_local = np.empty(4), np.empty(3)
        self._h = float(model.opt.timestep)
        lin_k, rot_k = config.servo_stiffness
        lin_d, rot_d = config.servo_damping
        self._servo_k = np.array([lin_k] * 3 + [rot_k] * 3)
        self._servo_d = np.array([lin_d] * 3 + [rot_d] * 3)
        self._low, self._high = model.jnt_range[model.dof_jntid[arm.dofs]].T.copy()
        self._min_manipulability = config.min_manipulability
        self._wrist_in_site = np.asarray(wrist_in_site, float)
        self.name = name
        base = Pose(model.body_pos[arm.base].copy(), model.body_quat[arm.base].copy())  # a child of the world
        self._shoulder = base.transform_point(np.array([0.0, 0.0, ur5e.D[0]]))
        # the command in force
        self._axes6 = np.eye(6)  # the command's frame as world columns, for linear and angular parts
        self.axes = np.eye(3)
        self._k, self._d = self._servo_k, self._servo_d
        self._wrench = _NO_WRENCH
        self._twist = np.zeros(6)  # in the command's frame
        self._twist_world = np.zeros(6)
        self._bias = np.zeros(6)  # wrench + D twist: the command's part that does not change within it
        self._step = np.zeros(3)  # the setpoint's move per step in twist mode
        self._turn = np.array([1.0, 0.0, 0.0, 0.0])  # and its turn
        self.target = np.zeros(3)
        self.target_quat = np.array([1.0, 0.0, 0.0, 0.0])
        self.twist_mode = True
        self.start_fault: str | None = None  # the start pose had no joint solution

    # --- commands, once per control period ------------------------------------------------

    def place(self, pose: Pose) -> None:
        """Put the arm at rest where its tcp is at `pose` (damped least squares from the home
        postures, each turned towards the pose, the first that converges) and servo it there."""
        a = self._arm
        base = Pose(self.model.body_pos[a.base].copy(), self.model.body_quat[a.base].copy())
        local = base.inverse().transform_point(pose.position)
        turn = np.arctan2(local[1], local[0]) - np.arctan2(-ur5e.D[3], ur5e.A[1] + ur5e.A[2])
        for home in ur5e.HOMES:
            seed = np.array(home)
            seed[0] = math.remainder(turn, 2 * math.pi)  # the base joint's middle, far from its limits
            result = solve_ik(self.model, self.data, self._tcp, a.qpos, a.dofs, pose, seed)
            if result.converged:
                break
        self.start_fault = None
        if not result.converged:
            short = f"{result.position_error * 1e3:.1f} mm, {np.degrees(result.angle_error):.1f} deg short"
            self.start_fault = f"{self.name}: reach limit: no joint solution for the start pose ({short})"
        self.data.qvel[a.dofs] = 0.0
        if self._shaping is not None:
            self._shaping.reset()
        self._hold_at(site_pose(self.data, self._tcp) if not result.converged else pose)

    def _hold_at(self, pose: Pose) -> None:
        self._set_frame(np.eye(3))
        self.target, self.target_quat = pose.position.copy(), pose.quaternion / np.linalg.norm(pose.quaternion)
        self._k, self._d, self._wrench = self._servo_k, self._servo_d, _NO_WRENCH
        self._twist = np.zeros(6)
        self._twist_world = np.zeros(6)
        self._bias = np.zeros(6)
        self._step = np.zeros(3)
        self._turn = np.array([1.0, 0.0, 0.0, 0.0])
        self.twist_mode = True

    def _set_frame(self, axes: np.ndarray) -> None:
        self.axes = axes
        self._axes6[:3, :3] = axes
        self._axes6[3:, 3:] = axes

    def command_twist(self, twist: np.ndarray, axes: np.ndarray, tcp: Pose) -> None:
        """speedL: the setpoint moves on from where it was (or from the tcp after a wrench)."""
        if not self.twist_mode:
            self.target, self.target_quat = tcp.position.copy(), tcp.quaternion.copy()
        self._set_frame(axes)
        self._k, self._d, self._wrench = self._servo_k, self._servo_d, _NO_WRENCH
        self._twist = np.asarray(twist, float).copy()
        self._twist_world = self._axes6 @ self._twist
        self._bias = self._d * self._twist
        self._step = self._twist_world[:3] * self._h
        turn = np.array([1.0, 0.0, 0.0, 0.0])
        mujoco.mju_quatIntegrate(turn, self._twist_world[3:], self._h)  # exp(w h), w in world
        self._turn = turn
        self.twist_mode = True

    def command_wrench(
        self, wrench: np.ndarray, target: Pose, stiffness: np.ndarray, damping: np.ndarray, axes: np.ndarray
    ) -> None:
        """Cartesian impedance: wrench + K (target - tcp) - D twist, K and D diagonal in `axes`."""
        self._set_frame(axes)
        self.target, self.target_quat = target.position.copy(), target.quaternion / np.linalg.norm(target.quaternion)
        self._k, self._d = np.asarray(stiffness, float), np.asarray(damping, float)
        self._wrench = np.asarray(wrench, float).copy()
        self._twist = np.zeros(6)
        self._twist_world = np.zeros(6)
        self._bias = self._wrench
        self.twist_mode = False

    def turn_setpoint(self, turn: np.ndarray) -> None:
        """Turn the setpoint by the quaternion `turn` in its own frame, with the tcp it tracks
        (`SimArm.turn_tool`: the grasp frame turned in the hand), so that the pose error and
        the joints stay as they are; the floating arm's `ArmDriver.turn_setpoint`."""
        mujoco.mju_mulQuat(self.target_quat, self.target_quat.copy(), np.asarray(turn, float))

    # --- every physics step ---------------------------------------------------------------

    def before_step(self) -> None:
        """The torques for this step, from the kinematics `mj_step1` has just computed."""
        if self.twist_mode:  # the setpoint moves on by one step of the commanded twist
            self.target += self._step
            mujoco.mju_mulQuat(self.target_quat, self._turn, self.target_quat)
        mujoco.mj_jacSite(self.model, self.data, self._jacp, self._jacr, self._tcp)
        rows = self._rows  # [e; v], world
        np.subtract(self.target, self._site_pos, out=rows[0, :3])
        mujoco.mju_mat2Quat(self._quat, self._site_mat)
        mujoco.mju_subQuat(self._error_local, self.target_quat, self._quat)  # in the tcp's frame
        np.matmul(self._site_rot, self._error_local, out=rows[0, 3:])
        np.matmul(self.jac, self._qvel, out=rows[1])
        local = rows @ self._axes6  # both in the command's frame
        wrench = self._axes6 @ (self._bias + self._k * local[0] - self._d * local[1])
        if self._shaping is not None:
            wrench = self._shaping.wrench(wrench, self._full_jac)
        self._ctrl[:] = self.jac.T @ wrench

    # --- limits, once per control period --------------------------------------------------

    def fault(self) -> str | None:
        """Why the arm cannot go on, naming the joint or the limit; None while it can."""
        if self.start_fault is not None:
            return self.start_fault
        a = self._arm
        q = self.data.qpos[a.qpos]
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, self.target_quat)
        wrist = self.target + rot.reshape(3, 3) @ self._wrist_in_site
        return (
            arm_limits.joint_limit(q, self._low, self._high, ur5e.JOINTS, self.name)
            or arm_limits.singularity(self.jac, q, self._min_manipulability, self.name)
            or arm_limits.reach(wrist, self._shoulder, self.name)
        )
