"""Demonstrations on a cell (003 sec. 2): a recorder that samples what 003 eq. 1-2 acquire, and a
teacher that stands in for the human of kinesthetic guiding.

Both are observers (`pegbt.trees.engine.observers`), outside the tree as a person is outside the robot's
program: the tree the robot runs during a demonstration by hand is `trees/learning/lfd/guided.yaml`, which
commands nothing. The teacher sees the part as a person does, so it reads the true part pose from
the episode's task (ground truth, which no leaf may read), and moves the peg only through the
`arm` capability, feeling the contact through the `wrist`: it holds the peg on a compliant
impedance (the arm in gravity compensation, the hand's stiffness) and moves its target along a
human path: approach above a point beside the hole, contact, a short slide onto the hole (a little
search), insertion, with a per-seed speed, aim error, wobble and pauses.

The wrench is recorded directly from the wrist sensor. 003 replays the demonstrated trajectory to
measure the net force/torque because the Kuka LWR's joint-torque sensing also feels the
operator's hand; the cell's wrist sensor sits between the flange and the peg and feels only the
environment (gravity-compensated, 004 eq. 1-2), so the replay would measure the same wrench again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_mul
from pegbt.core.vectors import clip_norm
from pegbt.skills.dmp.demonstration import Demonstration
from pegbt.trees.engine.cell_contract import Cell
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.engine.spec import TreeSpec
from pegbt.trees.results.result import EpisodeResult

if TYPE_CHECKING:  # the recorder and teacher read a MuJoCo task's truth; mujoco loads only with a cell
    from pegbt.sim.episode import MujocoEpisode

GUIDED_TREE = Path(__file__).resolve().parent / "guided.yaml"
TEACHER = "teacher"  # `pegbt demo record teacher`: the guided tree with this teacher


class Recorder(Observer["MujocoEpisode"]):
    """Samples, once per control period (the rate a leaf sees the sensor at), the tcp pose and
    twist from the arm, the acceleration by differentiation, and the wrench from the wrist
    (003 eq. 1-2), with the part's true pose (what the demonstration was done against). With a
    `teacher` that says where its skill starts (`recording_from`, a time) and for which task
    parameters (`task`), the demonstration is that part of the episode (000's start from a
    three-point contact), with them. `every` > 1 keeps one sample in so many periods: a
    tracker slower than the control rate (000's NDI device)."""

    def __init__(self, source: str, teacher: Observer[MujocoEpisode] | None = None, every: int = 1) -> None:
        self.source, self.teacher, self.every = source, teacher, every
        self.demonstration: Demonstration | None = None
        self.inserted = False

    def episode_started(self, run: Run[MujocoEpisode]) -> None:
        self.arm, self.wrist = run.episode.capabilities["arm"], run.episode.capabilities["wrist"]
        self.rows: list[np.ndarray] = []
        self._sample(run)

    def advanced(self, run: Run[MujocoEpisode]) -> None:
        self._sample(run)

    def _sample(self, run: Run[MujocoEpisode]) -> None:
        tcp = self.arm.tcp_pose()
        self.rows.append(
            np.concatenate(
                [[run.episode.clock.time], tcp.position, tcp.quaternion, self.arm.tcp_twist(), self.wrist.wrench()]
            )
        )

    def episode_ended(self, run: Run[MujocoEpisode], result: EpisodeResult) -> None:
        self.inserted = bool(run.episode.task.inserted())
        table = np.array(self.rows[:: self.every])
        start = getattr(self.teacher, "recording_from", None)
        if start is not None:
            table = table[table[:, 0] >= start]
        times = table[:, 0] - table[0, 0]
        self.demonstration = Demonstration(
            times=times,
            positions=table[:, 1:4],
            quaternions=table[:, 4:8],
            twists=table[:, 8:14],
            accelerations=np.gradient(table[:, 8:14], times, axis=0),
            wrenches=table[:, 14:20],
            part_pose=run.episode.task.true_hole_pose(),
            cell=run.cell.name,
            rate=1.0 / (run.episode.control_period * self.every),
            source=f"{self.source}, seed {run.seed}",
            task=dict(getattr(self.teacher, "task", {})),
        )


@dataclass(frozen=True)
class Style:
    """How one demonstration is done, drawn per seed (human variability)."""

    speed: float  # scale of every speed
    aim: np.ndarray  # m: where above the plate the approach ends, off the hole centre (the misjudged hole)
    push: float  # N: how hard the hand presses while sliding
    wobble: float  # m: lateral tremor amplitude
    tilt_wobble: float  # rad
    frequency: float  # Hz of the tremor
    pauses: tuple[float, float]  # s: after the approach, before pushing in

    @classmethod
    def draw(cls, rng: np.random.Generator) -> Style:
        distance, azimuth = rng.uniform(0.001, 0.002), rng.uniform(0.0, 2.0 * math.pi)
        return cls(
            speed=float(rng.uniform(0.8, 1.2)),
            aim=np.array([distance * math.cos(azimuth), distance * math.sin(azimuth)]),
            push=float(rng.uniform(5.0, 7.0)),
            wobble=float(rng.uniform(0.05e-3, 0.15e-3)),
            tilt_wobble=math.radians(float(rng.uniform(0.1, 0.3))),
            frequency=float(rng.uniform(0.7, 1.4)),
            pauses=(float(rng.uniform(0.1, 0.4)), float(rng.uniform(0.1, 0.3))),
        )


def minimum_jerk(s: float) -> float:
    """The bell-shaped speed profile of human reaching (Flash and Hogan): 0 -> 1 over s in [0, 1]."""
    s = min(max(s, 0.0), 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


class Teacher(Observer["MujocoEpisode"]):
    """Guides the peg into the hole by hand (see the module docstring). Stages: approach to 3 mm
    above the aim point, pause, down until the plate pushes back, slide onto the hole centre
    pressing until the tip drops in, pause, push in to `depth`, hold still; then it ends the
    episode. All in the part's hole frame; the target is tracked by a Cartesian impedance."""

    SURFACE_STIFFNESS = np.array([1500.0, 1500.0, 1500.0, 15.0, 15.0, 15.0])  # N/m, N m/rad: a firm hand
    BORE_STIFFNESS = np.array([300.0, 300.0, 1500.0, 5.0, 5.0, 15.0])  # loose sideways: the bore guides the peg
    DAMPING = np.array([120.0, 120.0, 150.0, 0.8, 0.8, 0.8])

    def __init__(self, depth: float = 0.027, contact_force: float = 3.0) -> None:
        self.depth, self.contact_force = depth, contact_force
        self.done = False

    def episode_started(self, run: Run[MujocoEpisode]) -> None:
        episode = run.episode
        self.arm, self.wrist = episode.capabilities["arm"], episode.capabilities["wrist"]
        self.part: Pose = episode.task.true_hole_pose()  # the person sees the plate
        self.style = Style.draw(np.random.default_rng([run.seed, 3]))
        self.phase_rng = np.random.default_rng([run.seed, 4])
        tip = self.tip()
        self.stage, self.since, self.origin = "approach", 0.0, tip.copy()
        self.target = tip.copy()
        self.surface = 0.0
        self.done = False

    def tip(self) -> np.ndarray:
        return self.arm.tcp_pose().relative_to(self.part).position

    def advanced(self, run: Run[MujocoEpisode]) -> None:
        now, s, dt = run.episode.clock.time, self.style, self.arm.control_period
        tip, elapsed = self.tip(), now - self.since
        stiffness = self.SURFACE_STIFFNESS
        if self.stage == "approach":
            goal = np.array([*s.aim, 0.003])
            duration = max(np.linalg.norm(goal - self.origin) / (0.012 * s.speed), 0.5)
            self.target = self.origin + minimum_jerk(elapsed / duration) * (goal - self.origin)
            if elapsed >= duration:
                self._next("pause", now)
        elif self.stage == "pause":
            if elapsed >= s.pauses[0]:
                self._next("contact", now)
        elif self.stage == "contact":
            self.target[2] -= 0.006 * s.speed * dt
            if self._pressing() >= self.contact_force:
                self.surface = float(tip[2])
                self._next("search", now)
        elif self.stage == "search":
            # the hand leads the tip towards the hole by up to 2 mm: enough pull to slide over friction
            self.target[:2] = tip[:2] + clip_norm(-3.0 * tip[:2], 0.002 * s.speed)
            self.target[2] = self.surface - s.push / stiffness[2]  # press with about `push`
            if self.surface - tip[2] > 0.0008:
                self._next("settle", now)
        elif self.stage == "settle":
            stiffness = self.BORE_STIFFNESS
            self.target = np.array([0.0, 0.0, tip[2] - 0.002])
            if elapsed >= s.pauses[1]:
                self._next("insert", now)
        elif self.stage == "insert":
            stiffness = self.BORE_STIFFNESS
            self.target[:2] = 0.0
            self.target[2] = max(self.target[2] - 0.008 * s.speed * dt, -self.depth - 0.001)
            if -tip[2] >= self.depth:
                self.target[2] = tip[2]
                self._next("hold", now)
        elif self.stage == "hold":
            stiffness = self.BORE_STIFFNESS
            self.done = elapsed >= 0.3
        self.arm.command_wrench(np.zeros(6), self._pose(now), stiffness, self.DAMPING, self.part)

    def _pressing(self) -> float:
        """How hard the plate pushes the peg back along the hole axis (the hand feels it)."""
        tcp = self.arm.tcp_pose()
        force_world = tcp.rotation @ self.wrist.wrench()[:3]
        return float(force_world @ self.part.z_axis)

    def _pose(self, now: float) -> Pose:
        """The hand's target with its tremor: a little lateral and tilt wobble."""
        s = self.style
        w = 2.0 * math.pi * s.frequency * now
        wobble = s.wobble * np.array([math.sin(w), math.cos(1.3 * w), 0.0])
        turn = quat_mul(
            quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), s.tilt_wobble * math.sin(0.8 * w)),
            quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), s.tilt_wobble * math.cos(1.1 * w)),
        )
        return Pose(self.part.transform_point(self.target + wobble), quat_mul(self.part.quaternion, turn))

    def _next(self, stage: str, now: float) -> None:
        self.stage, self.since = stage, now

    def should_stop(self, run: Run[MujocoEpisode]) -> str | None:
        return "the teacher let go: demonstration done" if self.done else None


def record(
    cell: Cell[MujocoEpisode],
    tree: TreeSpec,
    seed: int,
    teacher: Observer[MujocoEpisode] | None,
    source: str,
    every: int = 1,
) -> Recorder:
    """Run `tree` for one episode on `cell`, with the teacher guiding the peg when given, and
    return the recorder: its demonstration, and whether the peg ended inserted (the task's word)."""
    recorder = Recorder(source, teacher, every)
    run_episode(tree, cell, seed, observers=[*([teacher] if teacher else []), recorder])
    return recorder
