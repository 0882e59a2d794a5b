"""000's demonstrations (sec. 3.1, 4.1): a person inserts the peg the way 000 observed people do,
leaning it on the hole's edge and turning it upright while sliding it in (000 sec. 2.2, Fig. 3).

`TiltedTeacher` is an observer as 003's `Teacher` is (demonstrate.py: a person is outside the
robot's program, sees the part and moves the peg only through `arm`, feeling it through `wrist`),
with its style drawn per seed the same way (`Style`). Each demonstration starts from its own tilt
c_0 and lean azimuth within one quadrant of the hole frame (000 sec. 4.1: the initial states cover
almost one quadrant): the hand tilts the peg, brings it to the initial searching state (000 eq. 1-2),
pushes it along its axis into three-point contact, then turns it upright at a human pace while
pressing it down and letting the edge guide it (a soft hand sideways), and pushes it home. What
is recorded (`Recorder`, `recording_from`) is the demonstrated skill, from the three-point contact
on, with its task parameters (the initial assembly-angle and lean)."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_from_tilt, quat_mul
from pegbt.skills.assembly_angle import AssemblyAngle
from pegbt.skills.leaves.assembly_angle import searching_state
from pegbt.trees.engine.cell_contract import Cell
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.learning.lfd.demonstrate import GUIDED_TREE, Style, minimum_jerk, record

if TYPE_CHECKING:  # the teacher reads a MuJoCo task's truth; mujoco loads only with a cell
    from pegbt.sim.episode import MujocoEpisode

TILTED_TEACHER = "tilted-teacher"  # `pegbt demo record-set`: 000's demonstrations by hand


@dataclass(frozen=True)
class TiltedStyle:
    """What 000's demonstrations vary: the start (tilt c_0, lean azimuth) and how the turn is
    made, on top of 003's human variability (`Style`)."""

    tilt: float  # c_0, rad
    lean: float  # azimuth the peg axis leans towards, rad in the hole frame
    turn_time: float  # s to turn upright
    turn_depth: float  # m the tip sinks below the entry while turning
    drift: float  # rad the lean azimuth wanders while turning
    human: Style

    @classmethod
    def draw(cls, rng: np.random.Generator, tilts: tuple[float, float], leans: tuple[float, float]) -> TiltedStyle:
        return cls(
            tilt=float(rng.uniform(*tilts)),
            lean=float(rng.uniform(*leans)),
            turn_time=float(rng.uniform(2.0, 3.0)),
            turn_depth=float(rng.uniform(0.006, 0.010)),
            drift=math.radians(float(rng.uniform(-5.0, 5.0))),
            human=Style.draw(rng),
        )


class TiltedTeacher(Observer["MujocoEpisode"]):
    """Guides a tilted peg into a round hole by 000's technique; see the module docstring.
    Stages: lift and tilt, place at the searching state, press along the axis into the mouth,
    turn upright while sinking (recorded from here), push in to `depth`, hold still."""

    HAND = np.array([1500.0, 1500.0, 1500.0, 20.0, 20.0, 20.0])  # N/m, N m/rad: a firm hand in free space
    GUIDED = np.array([150.0, 150.0, 1500.0, 4.0, 4.0, 10.0])  # in the hole frame: the edge and bore guide
    DAMPING = np.array([120.0, 120.0, 150.0, 0.8, 0.8, 0.8])

    def __init__(
        self,
        tilts: tuple[float, float] = (math.radians(30), math.radians(40)),
        leans: tuple[float, float] = (0.0, math.pi / 2),
        depth: float = 0.039,
        diameter: float = 0.025,
        push: float = 6.0,
    ) -> None:
        self.tilts, self.leans, self.depth, self.diameter, self.push = tilts, leans, depth, diameter, push
        self.recording_from: float | None = None
        self.task: dict[str, float] = {}
        self.done = False

    def episode_started(self, run: Run[MujocoEpisode]) -> None:
        episode = run.episode
        self.arm, self.wrist = episode.capabilities["arm"], episode.capabilities["wrist"]
        self.part: Pose = episode.task.true_hole_pose()  # the person sees the plate
        self.style = TiltedStyle.draw(np.random.default_rng([run.seed, 5]), self.tilts, self.leans)
        s = self.style
        self.start_turn = quat_from_tilt(s.tilt, s.lean)  # in the hole frame
        self.angle = AssemblyAngle.of_axis(Pose(np.zeros(3), self.start_turn).z_axis)
        self.search = searching_state(self.angle, self.diameter) + 0.003 * self.angle.axis
        self.origin, self.start_orientation = self.tip(), self._local_orientation()
        self.above = self.search + np.array([0.0, 0.0, 0.012])
        self.target, self.orientation = self.origin.copy(), self._local_orientation()
        self.stage, self.since = "lift", run.episode.clock.time
        self.recording_from, self.done = None, False
        self.task = {"a0": self.angle.a, "b0": self.angle.b, "c0": self.angle.c, "lean0": s.lean}

    def tip(self) -> np.ndarray:
        return self.arm.tcp_pose().relative_to(self.part).position

    def _local_orientation(self) -> np.ndarray:
        return self.arm.tcp_pose().relative_to(self.part).quaternion

    def advanced(self, run: Run[MujocoEpisode]) -> None:
        now, s, dt = run.episode.clock.time, self.style, self.arm.control_period
        elapsed, tip = now - self.since, self.tip()
        stiffness, speed = self.HAND, s.human.speed
        if self.stage == "lift":  # up and tilted to the chosen start, clear of the plate
            duration = 1.0 / speed
            blend = minimum_jerk(elapsed / duration)
            self.target = self.origin + blend * (self.above - self.origin)
            self.orientation = _slerp(self.start_orientation, self.start_turn, blend)
            if elapsed >= duration:
                self._next("place", now)
        elif self.stage == "place":
            duration = 0.6 / speed
            self.target = self.above + minimum_jerk(elapsed / duration) * (self.search - self.above)
            if elapsed >= duration + s.human.pauses[0]:
                self._next("press", now)
        elif self.stage == "press":  # along the axis until the edge holds the peg (three-point contact)
            self.target = self.target - 0.006 * speed * dt * self.angle.axis
            if self.wrist.wrench()[2] >= 3.0 and tip[2] < self.diameter / 2 * math.sin(s.tilt) - 0.001:
                self.recording_from = now
                self.contact, self.contact_orientation = tip.copy(), self.orientation.copy()
                self._next("turn", now)
        elif self.stage == "turn":  # lean on the edge, turn upright, sink
            stiffness = self.GUIDED
            blend = minimum_jerk(elapsed / (s.turn_time / speed))
            tilt = s.tilt * (1.0 - blend)
            self.orientation = quat_from_tilt(tilt, s.lean + s.drift * blend)
            goal = np.array([0.0, 0.0, -s.turn_depth])
            self.target = self.contact + blend * (goal - self.contact)
            self.target[2] -= self.push / stiffness[2]  # pressing down with about `push`
            if blend >= 1.0:
                self._next("insert", now)
        elif self.stage == "insert":
            stiffness = self.GUIDED
            self.target[:2] = 0.0
            self.target[2] = max(self.target[2] - 0.010 * speed * dt, -self.depth - 0.001)
            if -tip[2] >= self.depth:
                self.target[2] = tip[2]
                self._next("hold", now)
        elif self.stage == "hold":
            stiffness = self.GUIDED
            self.done = elapsed >= 0.2
        frame = self.part if stiffness is self.GUIDED else "world"
        self.arm.command_wrench(np.zeros(6), self._pose(now), stiffness, self.DAMPING, frame)

    def _pose(self, now: float) -> Pose:
        """The hand's target with a little tremor (003's `Style`)."""
        h = self.style.human
        w = 2.0 * math.pi * h.frequency * now
        wobble = h.wobble * np.array([math.sin(w), math.cos(1.3 * w), 0.0])
        turn = quat_mul(
            quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), h.tilt_wobble * math.sin(0.8 * w)),
            quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), h.tilt_wobble * math.cos(1.1 * w)),
        )
        local = quat_mul(turn, self.orientation)
        return Pose(self.part.transform_point(self.target + wobble), quat_mul(self.part.quaternion, local))

    def _next(self, stage: str, now: float) -> None:
        self.stage, self.since = stage, now

    def should_stop(self, run: Run[MujocoEpisode]) -> str | None:
        return "the teacher let go: demonstration done" if self.done else None


def _slerp(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    """Spherical interpolation between unit quaternions."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a @ b < 0.0:
        b = -b
    cos = min(1.0, float(a @ b))
    angle = math.acos(cos)
    if angle < 1e-9:
        return a.copy()
    return (math.sin((1 - t) * angle) * a + math.sin(t * angle) * b) / math.sin(angle)


TRACKER_EVERY = 5  # one sample in 5 control periods: 25 Hz, an optical tracker's rate (000: NDI)


def record_set(
    cell: Cell[MujocoEpisode],
    seeds: Iterable[int],
    out: Path,
    progress: Callable[[int], None] | None = None,
    every: int = TRACKER_EVERY,
) -> list[Path]:
    """Record one demonstration by `TiltedTeacher` per seed into `out` (`demo_<seed>.npz`),
    keeping those that end inserted (the task's word): 000's demonstration set."""
    tree = load_tree(GUIDED_TREE)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for seed in seeds:
        recorder = record(cell, tree, seed, TiltedTeacher(), TILTED_TEACHER, every)
        if recorder.inserted and recorder.demonstration is not None:
            path = out / f"demo_{seed:03d}.npz"
            recorder.demonstration.save(path)
            written.append(path)
        if progress is not None:
            progress(seed)
    return written
