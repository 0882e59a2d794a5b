"""The assembly-angle family: 000's tilted insertion. `ThreePointContact` is its hole search
(sec. 2.1, eq. 1-2): from the perceived hole, the tilted peg goes to the initial searching state
and moves along its own axis under radial admittance until it rests on the hole edge in a
three-point contact. `GeneraliseInsertion` takes it from there: it generalises the closest of a
set of demonstrations (sec. 3.2) with DMPs and DC-DMPs (pegbt.skills.dmp.assembly), tracks the
force/torque profile the weighted RBF networks predict (pegbt.skills.force_profile) and corrects
the movement online from the error (eq. 34-38)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import DAMPING, STIFFNESS, Field
from pegbt.core.pose import Pose
from pegbt.core.units import UnitError
from pegbt.skills.assembly_angle import AssemblyAngle, of_pose, orientation_along
from pegbt.skills.base import Skill
from pegbt.skills.controllers.pose_servo import PoseServo
from pegbt.skills.dmp.assembly import AssemblyDMP, Mirror, in_hole_frame
from pegbt.skills.dmp.demonstration import Demonstration, DemonstrationError, load_demonstration_set
from pegbt.skills.dmp.dmp import STOPPING, Phase
from pegbt.skills.entries import CONTACT_TILT, DEMONSTRATION_USED, PHASE
from pegbt.skills.force_profile import ProfileDemonstration, ProfileModel, cartesian_force, concise, profile
from pegbt.skills.geometry import insertion_depth, tilt
from pegbt.skills.leaves.demonstration import resolve_demonstration
from pegbt.skills.registry import register
from pegbt.skills.timing import HeldFor

TASK_KEYS = ("a0", "b0", "c0")  # a demonstration's task parameters: its initial assembly-angle


def searching_state(angle: AssemblyAngle, diameter: float) -> np.ndarray:
    """The tip position of 000's initial searching state in the hole frame (eq. 1-2): the peg's
    lowest rim point over the hole edge on the side the axis leans to,

        k = D/2 - D cos(c)/2,  z = D/2 sin(c)                              (000 eq. 1)
        x = k sin d,  y = k cos d,  tan d = cos a / cos b                  (000 eq. 2)
    """
    k = diameter / 2 * (1.0 - math.cos(angle.c))
    z = diameter / 2 * math.sin(angle.c)
    d = math.atan2(math.cos(angle.a), math.cos(angle.b))
    return np.array([k * math.sin(d), k * math.cos(d), z])


def lowest_rim_point(tcp: Pose, diameter: float, down: np.ndarray) -> np.ndarray:
    """The point of the tip face's rim furthest along `down`, in world."""
    u = tcp.z_axis
    towards = down - (down @ u) * u  # in the face plane
    size = float(np.linalg.norm(towards))
    return tcp.position if size < 1e-12 else tcp.position + diameter / 2 * towards / size


@register
class ThreePointContact(Skill):
    """From the perceived hole, place the tilted peg at 000's initial searching state (eq. 1-2)
    and move it along its axis under radial admittance until it rests in three-point contact."""

    paper = "000 sec. 2.1, eq. 1-2"
    params = {
        "diameter": Field(float, "length", default=0.025, range=(1e-3, 0.5), doc="D of eq. 1: the peg's, ~ the hole's"),
        "clearance": Field(
            float, "length", default=0.003, range=(0.0, 0.05), doc="start this far back along the peg axis"
        ),
        "push_force": Field(float, "force", default=6.0, range=(0.1, 100.0), doc="axial force the search presses with"),
        "contact_force": Field(
            float, "force", default=4.0, range=(0.05, 100.0), doc="axial force that means the peg rests on the edge"
        ),
        "stiffness": Field(
            list,
            STIFFNESS,
            default=[0.0, 0.0, 0.0, 30.0, 30.0, 30.0],
            length=6,
            doc="in tcp: none along and across the axis (admittance), the tilt held",
        ),
        "damping": Field(
            list,
            DAMPING,
            default=[300.0, 300.0, 1200.0, 1.0, 1.0, 1.0],
            length=6,
            doc="B_d in tcp: low radially (the vision error), axially the push's speed (push_force / B_d)",
        ),
        "drop": Field(
            float,
            "length",
            default=0.001,
            range=(0.0, 0.05),
            doc="the tip's lowest rim point this far below the plate: in the mouth, not on the plate beside it",
        ),
        "settle": Field(
            float, "time", default=0.15, range=(0.0, 10.0), doc="how long the contact force must hold in the mouth"
        ),
        "max_travel": Field(
            float, "length", default=0.03, range=(1e-3, 0.5), doc="fail without contact after this along the axis"
        ),
        "tolerance": Field(float, "length", default=0.0005, range=(1e-6, 0.05), doc="placing: position error to reach"),
        "angle_tolerance": Field(float, "angle", default=0.01, range=(1e-5, 0.5), doc="placing: orientation error"),
        "max_speed": Field(float, "velocity", default=0.05, range=(1e-4, 1.0), doc="placing: speed limit"),
    }
    writes = (CONTACT_TILT,)
    needs = frozenset({"arm", "wrist", "perception"})

    def initialise(self) -> None:
        a = self.args
        self.hole = hole = self.perception.perceived_hole_pose()
        tcp = self.arm.tcp_pose()
        angle = of_pose(tcp, hole)
        # the tilt the task set is kept: the searching state is where this peg, so tilted, meets the edge
        local = searching_state(angle, a["diameter"]) + a["clearance"] * angle.axis
        self.target = Pose(hole.transform_point(local), tcp.quaternion)
        self.servo = PoseServo(8.0, 8.0, a["max_speed"], 1.0)
        self.stiffness, self.damping = np.array(a["stiffness"]), np.array(a["damping"])
        self.stage, self.start_travel = "place", 0.0
        self.pressed = HeldFor()
        self.write("contact_tilt", angle.c)

    def update(self) -> Status:
        a, tcp = self.args, self.arm.tcp_pose()
        if self.stage == "place":
            position_error, angle_error = self.servo.errors(tcp, self.target)
            if position_error > a["tolerance"] or angle_error > a["angle_tolerance"]:
                self.arm.command_twist(self.servo.twist(tcp, self.target))
                return Status.RUNNING
            self.stage, self.origin = "search", tcp.position.copy()
        wrench = self.wrist.wrench()
        travel = float((self.origin - tcp.position) @ tcp.z_axis)
        # resting on the edge, not on the plate beside the hole (a vision error outwards), which
        # the radial admittance slides it off (the perceived depth is the true one: the error lies
        # in the table plane)
        low = lowest_rim_point(tcp, a["diameter"], -self.hole.z_axis) - self.hole.position
        resting = wrench[2] >= a["contact_force"] and float(-low @ self.hole.z_axis) >= a["drop"]
        if self.pressed.update(resting, self.now) >= a["settle"] and resting:
            self.arm.hold()
            return Status.SUCCESS
        if travel > a["max_travel"]:
            return self.fail(f"no contact within {a['max_travel'] * 1e3:g} mm along the peg axis")
        # radial admittance (000 sec. 2.1): pushed along its axis, free across it but for B_d, so
        # the edge's push moves the peg; run by the arm's impedance law, continuous in the
        # actuators: a discrete admittance against the rigid edge rings up at 125 Hz
        push = np.array([0.0, 0.0, -a["push_force"], 0.0, 0.0, 0.0])
        self.arm.command_wrench(push, Pose(tcp.position, self.target.quaternion), self.stiffness, self.damping, "tcp")
        return Status.RUNNING


class DemonstrationSet(str):
    """The `demos` parameter once loaded: the folder's name as the tree wrote it, carrying the
    checked demonstrations and the profile model trained on them (000 eq. 27-33)."""

    demonstrations: list[Demonstration]
    tasks: np.ndarray  # (N, 3) initial assembly-angle (a0, b0, c0) of each
    profiles: ProfileModel


def profile_demonstration(demo: Demonstration, task: np.ndarray) -> ProfileDemonstration:
    """A demonstration's {F_z, F_p, F_p-a, T_p} on the phase of its own DMP (tau = its duration)."""
    _, quaternions = in_hole_frame(demo)
    return ProfileDemonstration(Phase(demo.duration).at(demo.times), profile(demo.wrenches, quaternions), task)


def task_parameters(demo: Demonstration) -> np.ndarray:
    """(a0, b0, c0): the initial assembly-angle the demonstration was done from."""
    missing = [k for k in TASK_KEYS if k not in demo.task]
    if missing:
        raise DemonstrationError(Path(demo.source or "demonstration"), f"no task parameter {', '.join(missing)}")
    return np.array([demo.task[k] for k in TASK_KEYS])


def _load_set(name: str) -> DemonstrationSet:
    """The `demos` field's parser: a bad folder or file is a load-time error at the parameter.
    Read and fitted on every load, which a run does once per process: a file edited since
    is never stale."""
    folder = resolve_demonstration(name).resolve()
    try:
        demos = load_demonstration_set(folder)
        tasks = np.array([task_parameters(d) for d in demos])
        model = ProfileModel.fit([profile_demonstration(d, t) for d, t in zip(demos, tasks, strict=True)])
    except DemonstrationError as exc:
        raise UnitError(str(exc)) from None
    loaded = DemonstrationSet(name)
    loaded.demonstrations, loaded.tasks, loaded.profiles = demos, tasks, model
    return loaded


def closest(tasks: np.ndarray, query: np.ndarray) -> int:
    """The demonstration nearest the query by the standardised Euclidean distance (000 eq. 31)."""
    spread = np.maximum(tasks.std(axis=0), 1e-12)
    return int(np.argmin((((query - tasks) / spread) ** 2).sum(axis=1)))


@register
class GeneraliseInsertion(Skill):
    """Generalise the demonstrated tilted insertion from the present state: DMPs for the tip, a
    DMP for c and a DC-DMP for b of the closest demonstration, the wrench reference of the
    weighted RBF networks, online force/torque correction and phase slow-down (000 sec. 3.2)."""

    paper = "000 sec. 3.2, eq. 10-38"
    params = {
        "demos": Field(
            str,
            doc="folder of demonstrations with task parameters (a path or a folder in skills/models)",
            parse=_load_set,
        ),
        "depth": Field(float, "length", default=0.039, range=(0.0, 1.0), doc="tip depth that ends the insertion"),
        "overshoot": Field(
            float, "length", default=0.002, range=(0.0, 0.05), doc="the DMP's goal lies this far past `depth`"
        ),
        "max_tilt": Field(
            float, "angle", default=0.03, range=(1e-4, 0.5), doc="done with the axes aligned within this"
        ),
        "kernels": Field(int, default=40, range=(2, 1000), doc="N: kernels per degree of freedom (eq. 13-14)"),
        "mu": Field(float, "dimensionless", default=0.7, range=(0.0, 1.0), doc="eq. 33: similarity against accuracy"),
        "force_compliance": Field(
            float,
            None,
            default=2e-4,
            range=(0.0, 0.1),
            doc="K_1 J^T K_2 of eq. 34 as a compliance, m/N: the reference's offset per N of force error",
        ),
        "torque_compliance": Field(
            float, None, default=0.1, range=(0.0, 10.0), doc="eq. 36 on c, rad/(N m): more torque holds the turn back"
        ),
        "stopping_gain": Field(float, None, default=0.1, range=(0.0, 1e3), doc="alpha_e of eq. 38, 1/N; 0: none"),
        "phase_stopping": Field(
            str, default="phase", choices=STOPPING, doc="slow the phase alone (eq. 38) or all of eq. 10-12 (pegbt's)"
        ),
        "stiffness": Field(
            list,
            STIFFNESS,
            default=[150.0, 150.0, 1500.0, 4.0, 4.0, 10.0],
            length=6,
            doc="Cartesian impedance tracking the reference, in the perceived hole frame",
        ),
        "damping": Field(
            list, DAMPING, default=[120.0, 120.0, 300.0, 1.5, 1.5, 1.5], length=6, doc="in the perceived hole frame"
        ),
    }
    writes = (PHASE, DEMONSTRATION_USED)
    needs = frozenset({"arm", "wrist", "perception"})

    def initialise(self) -> None:
        a = self.args
        demos: DemonstrationSet = a["demos"]
        self.hole = self.perception.perceived_hole_pose()
        tcp = self.arm.tcp_pose()
        local = tcp.relative_to(self.hole)
        quadrant = np.array([np.cos(demos.tasks[:, 0]).mean(), np.cos(demos.tasks[:, 1]).mean(), 1.0])
        self.mirror = Mirror.onto(local.z_axis, quadrant)  # into the quadrant the set was demonstrated in
        start = AssemblyAngle.of_axis(self.mirror(local.z_axis))
        query = np.array([start.a, start.b, start.c])
        chosen = closest(demos.tasks, query)  # sec. 3.2.1: the closest demonstration is learnt
        primitive = AssemblyDMP.of_demonstration(demos.demonstrations[chosen], a["kernels"])
        # the contact has located the hole better than vision did (000 sec. 2.1): across the
        # axis the goal is the centre it implies, the tip less the chosen demonstration's offset
        # from its own (true) hole centre at the same contact; along it, the perceived depth
        tip = self.mirror(local.position)
        centre = tip[:2] - primitive.dmp.start[:2]
        goal = np.array([*centre, -(a["depth"] + a["overshoot"])])
        self.rollout = primitive.rollout(tip, start, goal)
        self.model = demos.profiles
        self.weights = (
            self.model.weights(query)
            if a["mu"] == self.model.mu
            else ProfileModel(self.model.networks, self.model.tasks, self.model.mse, a["mu"]).weights(query)
        )
        self.gain = primitive.dmp.alpha_z * primitive.dmp.beta_z  # K of eq. 10: compliance x K is eq. 34's gain
        self.stiffness, self.damping = np.array(a["stiffness"]), np.array(a["damping"])
        self.write("demonstration_used", chosen)

    def update(self) -> Status:
        a, tcp = self.args, self.arm.tcp_pose()
        if insertion_depth(tcp, self.hole) >= a["depth"] and tilt(tcp, self.hole) <= a["max_tilt"]:
            self.arm.hold()
            return Status.SUCCESS
        x = self.rollout.x
        desired = self.model.predict(x, self.weights)[0]  # {F_z, F_p, F_p-a, T_p}_des (eq. 30-33)
        wrench = self.wrist.wrench()
        in_hole = tcp.relative_to(self.hole).quaternion
        force_error = wrench[:3] - cartesian_force(desired, in_hole, wrench)  # in tcp
        torque_error = concise(wrench, in_hole)[3] - desired[3]  # T_p - T_p,des (eq. 36)
        error = self.mirror(self.hole.rotation.T @ (tcp.rotation @ force_error))  # J^T: into the DMP's frame
        position, angle = self.rollout.step(
            self.arm.control_period,
            force=self.gain * a["force_compliance"] * error,  # eq. 34-35
            torque=self.gain * a["torque_compliance"] * torque_error,  # eq. 36-37
            error=float(np.linalg.norm(force_error)),
            stopping_gain=a["stopping_gain"],  # eq. 38
            stopping=a["phase_stopping"],
        )
        axis = AssemblyAngle.of_axis(self.mirror(angle.axis))
        orientation = orientation_along(axis, self.hole, tcp.quaternion)
        target = Pose(self.hole.transform_point(self.mirror(position)), orientation)
        self.arm.command_wrench(np.zeros(6), target, self.stiffness, self.damping, self.hole)
        self.write("phase", x)
        return Status.RUNNING
