"""The demonstration family: 003's learnt skill replayed (sec. 3). `PlayDemonstration` encodes a
recorded demonstration as Cartesian DMPs on one phase (eq. 3-7, pegbt.skills.dmp), moves it to the
part pose perception reports (eq. 10-11), corrects it by the force/torque error against the
wrench learnt along the phase (eq. 8-9, 12-14, pegbt.skills.controllers.wrench_feedback), slows
the phase while that error is large (eq. 15-16) and, for iterative learning, samples the
corrected trajectory on the phase grid (sec. 3.3). The arm tracks (p_r, q_r) with a Cartesian
impedance, as 003's Kuka LWR does in its compliance mode.

An exception (a persistent wrench error) leaves the interrupted replay on the blackboard; after
the exception strategies have found the hole, `resume: true` continues it from the phase where it
stopped, shifted by the offset they found (003 sec. 4: the exceptions' offset is added to the
learnt one). The offset enters the workpiece displacement of eq. 10, so the remaining trajectory
moves with it and starts where the peg now is: no jump to filter."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from py_trees.common import Status

from pegbt.core.entries import Entry
from pegbt.core.fields import DAMPING, STIFFNESS, Field
from pegbt.core.pose import Pose
from pegbt.core.units import UnitError
from pegbt.skills.base import Skill, declared
from pegbt.skills.controllers.wrench_feedback import WrenchFeedback
from pegbt.skills.dmp.cartesian import ORIENTATIONS, CartesianDMP, CartesianState, Displacement, continuous
from pegbt.skills.dmp.demonstration import Demonstration, DemonstrationError, load_demonstration
from pegbt.skills.dmp.dmp import STOPPING, PhaseFunction, PhaseSampler, derivatives
from pegbt.skills.entries import ADAPTED_DEMONSTRATION, EXCEPTION_OFFSET, PHASE, WRENCH_ERROR
from pegbt.skills.registry import register
from pegbt.skills.timing import HeldFor

MODELS = Path(__file__).resolve().parents[1] / "models"


def resolve_demonstration(name: str) -> Path:
    """A path as given if it exists, else a file of that name under skills/models/ (the
    convention of the `model` parameters)."""
    path = Path(name)
    return path if path.exists() or path.is_absolute() else MODELS / name


class DemonstrationFile(str):
    """The `demo` parameter once loaded: still the name as the tree wrote it (what `pegbt show`
    and the BT.CPP export print), carrying the checked demonstration read at load time."""

    demonstration: Demonstration


def _load(name: str) -> DemonstrationFile:
    """The `demo` field's parser: a bad file is a load-time error at the parameter, naming it."""
    try:
        demonstration = load_demonstration(resolve_demonstration(name))
    except DemonstrationError as exc:
        raise UnitError(str(exc)) from None
    loaded = DemonstrationFile(name)
    loaded.demonstration = demonstration
    return loaded


def adapted(demo: Demonstration, poses: list[Pose], rate: float, source: str) -> Demonstration:
    """The demonstration an ILC iteration leaves (003 sec. 3.3): the corrected poses sampled on
    the phase grid, at the demonstration's own times, with its desired wrench kept as F_d."""
    positions = np.array([p.position for p in poses])
    quaternions = continuous(np.array([p.quaternion for p in poses]))
    velocity, acceleration = derivatives(demo.times, positions)
    angular = np.gradient(demo.twists[:, 3:], demo.times, axis=0)  # unchanged: ILC adapts where, not how fast
    return Demonstration(
        times=demo.times,
        positions=positions,
        quaternions=quaternions,
        twists=np.hstack([velocity, demo.twists[:, 3:]]),
        accelerations=np.hstack([acceleration, angular]),
        wrenches=demo.wrenches,
        part_pose=demo.part_pose,
        cell=demo.cell,
        rate=rate,
        source=source,
    )


@dataclass
class InterruptedReplay:
    """What a replay an exception stopped leaves for `resume: true`: its integration, its samples
    and the displacement and reference it had at the stop."""

    rollout: CartesianState
    pose: Pose  # (p_DMP, q_DMP) at the stop, in the demonstration's frame
    sampler: PhaseSampler
    errors: PhaseSampler
    perceived: Displacement  # from perception alone
    displacement: Displacement  # with the offsets found so far
    reference: Pose  # (p_r, q_r) at the stop, in world
    offsets: list[tuple[int, np.ndarray]]  # (samples taken before it, offset in world) per exception


INTERRUPTED_REPLAY = Entry("interrupted_replay", InterruptedReplay, doc="a replay an exception stopped")


@register
class PlayDemonstration(Skill):
    """Replay a recorded demonstration as Cartesian DMPs at the perceived part pose, with
    force/torque feedback and phase stopping (003 sec. 3); fails on a persistent wrench error."""

    paper = "003 sec. 3, eq. 3-17"
    params = {
        "demo": Field(
            str,
            doc="demonstration file (.npz, docs/lfd.md): a path or a file in skills/models",
            parse=_load,
            file=resolve_demonstration,
        ),
        "kernels": Field(int, default=60, range=(2, 1000), doc="N: Gaussian kernels per degree of freedom (eq. 6-7)"),
        "orientation": Field(
            str, default="components", choices=ORIENTATIONS, doc="003's quaternion components, or Ude's exact DMP"
        ),
        "force_compliance": Field(
            list, None, default=[2e-4, 2e-4, 2e-4], length=3, doc="K_s1 (eq. 8), m/N; 0 replays without feedback"
        ),
        "torque_compliance": Field(list, None, default=[0.02, 0.02, 0.02], length=3, doc="K_s2 (eq. 9), rad/(N m)"),
        "torque_weight": Field(float, "length", default=0.1, range=(0.0, 10.0), doc="rho of eq. 16: m"),
        "stopping_gain": Field(
            float, None, default=0.5, range=(0.0, 1e3), doc="alpha_e of eq. 15, 1/N; 0: no phase stopping"
        ),
        "phase_stopping": Field(
            str, default="phase", choices=STOPPING, doc="slow the phase alone (eq. 15) or all of eq. 3-5 (pegbt's)"
        ),
        "ilc": Field(bool, default=False, doc="sample the corrected trajectory on the phase grid (sec. 3.3)"),
        "stiffness": Field(
            list,
            STIFFNESS,
            default=[2000.0, 2000.0, 2000.0, 20.0, 20.0, 20.0],
            length=6,
            doc="Cartesian impedance tracking (p_r, q_r), in world",
        ),
        "damping": Field(list, DAMPING, default=[150.0, 150.0, 150.0, 1.0, 1.0, 1.0], length=6, doc="in world"),
        "max_error": Field(
            float, "force", default=8.0, range=(0.0, 1e3), doc="combined error e (eq. 16) that is an exception"
        ),
        "persistence": Field(float, "time", default=0.5, range=(0.0, 60.0), doc="how long it must last (sec. 3.4)"),
        "resume": Field(
            bool,
            default=False,
            doc="continue the replay an exception stopped, shifted by the offset the exception strategies found",
        ),
    }
    writes = (PHASE, WRENCH_ERROR, ADAPTED_DEMONSTRATION, INTERRUPTED_REPLAY, EXCEPTION_OFFSET)
    needs = frozenset({"arm", "wrist", "perception"})

    @classmethod
    def entries_read(cls, params: Mapping[str, Any]) -> dict[str, Entry]:
        return declared([INTERRUPTED_REPLAY] if params.get("resume") else [])

    def initialise(self) -> None:
        a = self.args
        self.demo: Demonstration = a["demo"].demonstration
        demo = self.demo
        self.dmp = CartesianDMP.fit(demo.times, demo.positions, demo.quaternions, a["kernels"], a["orientation"])
        grid = self.dmp.phase.at(demo.times)
        self.desired = PhaseFunction.fit(self.dmp.phase, grid, demo.wrenches)  # F_d(x), M_d(x)
        self.feedback = WrenchFeedback(
            np.array(a["force_compliance"]), np.array(a["torque_compliance"]), a["torque_weight"]
        )
        self.erring = HeldFor()
        self.stiffness, self.damping = np.array(a["stiffness"]), np.array(a["damping"])
        self.interrupted: InterruptedReplay | None = self.read("interrupted_replay", None) if a["resume"] else None
        if self.interrupted is not None:
            self._resume(self.interrupted)
            return
        self.perceived = self.displacement = Displacement.between(demo.part_pose, self.perception.perceived_hole_pose())
        self.pose = self.displacement.inverse().apply(self.arm.tcp_pose())  # (p_DMP, q_DMP), the demo's frame
        self.rollout = self.dmp.rollout(self.pose)
        self.sampler = PhaseSampler(grid)
        self.errors = PhaseSampler(grid)
        self.offsets: list[tuple[int, np.ndarray]] = []

    def _resume(self, stopped: InterruptedReplay) -> None:
        """Continue `stopped` where the peg now is: the exception strategies' offset, in the
        plane of the perceived hole (along its axis the replay's own depth stands), is added to
        the displacement (003 sec. 4)."""
        axis = self.perception.perceived_hole_pose().z_axis
        offset = self.arm.tcp_pose().position - stopped.reference.position
        offset = offset - (offset @ axis) * axis
        moved = stopped.displacement
        self.displacement = Displacement(moved.translation + offset, moved.rotation)
        self.perceived, self.pose, self.rollout = stopped.perceived, stopped.pose, stopped.rollout
        self.sampler, self.errors = stopped.sampler, stopped.errors
        self.offsets = [*stopped.offsets, (len(stopped.sampler.samples), offset)]
        self.write("exception_offset", sum((o for _, o in self.offsets), np.zeros(3)))

    def update(self) -> Status:
        a = self.args
        if a["resume"] and self.interrupted is None:
            return self.fail("no interrupted replay to resume: the replay before it ended without an exception")
        tcp = self.arm.tcp_pose()
        x = self.rollout.x
        error = self.feedback.error(self.wrist.wrench(), self.desired(x), tcp.quaternion)  # eq. 12-13, 16
        reference = self.feedback.reference(self.displacement.apply(self.pose), error)  # eq. 8-11
        self.sampler.offer(x, np.concatenate([reference.position, reference.quaternion]))
        self.errors.offer(x, np.array([error.combined]))
        self.write("phase", x)
        if self.sampler.complete:
            return self._finish()
        lasted = self.erring.update(error.combined > a["max_error"], self.now)
        if lasted >= a["persistence"] and error.combined > a["max_error"]:
            self.write(
                "interrupted_replay",
                InterruptedReplay(
                    self.rollout,
                    self.pose,
                    self.sampler,
                    self.errors,
                    self.perceived,
                    self.displacement,
                    reference,
                    self.offsets,
                ),
            )
            return self.fail(
                f"persistent F/T error {error.combined:.1f} N for {lasted:.2f} s at phase {x:.3f} "
                f"(above {a['max_error']:g} N): exception"
            )
        self.arm.command_wrench(np.zeros(6), reference, self.stiffness, self.damping, "world")
        self.pose = self.rollout.step(
            self.arm.control_period, error.combined, a["stopping_gain"], a["phase_stopping"]
        )  # eq. 3-5, 15
        return Status.RUNNING

    def _finish(self) -> Status:
        errors = self.errors.array()[:, 0]
        self.write("wrench_error", float(np.sqrt(np.mean(errors**2))))
        if self.args["ilc"]:
            # the next execution starts from perception again: every sample, also those taken
            # before an exception, carries the offsets the exceptions learnt (003 sec. 4)
            rows = self.sampler.array()
            for taken, offset in self.offsets:
                rows[:taken, :3] += offset
            back = self.perceived.inverse()
            poses = [back.apply(Pose(row[:3], row[3:])) for row in rows]
            self.write("adapted_demonstration", adapted(self.demo, poses, self.demo.rate, "ilc"))
        return Status.SUCCESS
