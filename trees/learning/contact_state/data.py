"""Training data for 004's contact-state classifier, from the windows the lock tree's own states
meet. Both protocols run `trees/lock_insertion.yaml` itself on a cell, with an oracle given in
place of the learnt classifier (`Context.models`, role "contact_state") and an observer that
records the windows Align and Fit classify. Each window is labelled from the true geometry of its
tick (`labels.label_from_geometry`): the task's ground truth, which data generation may read and
a leaf never does.

`tree` is the tree's own use of the classifier: from the episode's own start, S1 to S4 as the
tree runs them (its timeouts, back-offs and retries included). The oracle names the true class,
except in stretches where it names a perturbed one (DAgger-style exploration), so that the data
also holds the states a learnt policy that errs visits. A window is kept every `stride` ticks
while Align or Fit runs, the peg presses on the part and is still tilted; the episode ends once
Fit is done (C4), where the old data ended.

`fig3` is 004's own (sec. 3.3, Fig. 3): one of the 12 class directions per episode (the seed
modulo 12), the peg put at the true hole mouth tilted from the hole axis along it by 3 to 32 deg
(up to 2 mm off centre), and the tree from S2 on (S1 stood in) turning it with its class's Table
4 torques throughout. Windows are kept only while the tilt direction stays within
`direction_tolerance` of the class's (near alignment the residual tilt wanders off it), so every
label is the episode's class: these are the windows 004 Table 2 is measured on. The episode ends
once the peg is lined up, where its class's torques would only turn it past, or when a state
gives up (one attempt per episode, as 004 collects them, not the tree's back-off and retries).

The hole inclination comes from the cell's own random range (inclined_lock: up to 35 deg in any
direction), which covers 004 Table 5's poses.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_mul
from pegbt.skills.contact_state.classifier import ROLE
from pegbt.skills.contact_state.labels import N_CLASSES, correction_rotation, label_from_geometry, turn_direction
from pegbt.skills.contact_state.window import INPUTS
from pegbt.skills.leaves.admittance import AdmittanceState, Align, Fit
from pegbt.skills.leaves.servo import ApproachHole
from pegbt.trees.engine.cell_contract import Cell
from pegbt.trees.engine.decorators import Decorator
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.engine.spec import TreeSpec
from pegbt.trees.engine.standins import StandIn

if TYPE_CHECKING:  # labels come from a MuJoCo task's truth; mujoco loads only with a cell
    from pegbt.sim.episode import MujocoEpisode

PROTOCOLS = ("tree", "fig3")
LOCK_TREE = Path(__file__).resolve().parents[2] / "lock_insertion.yaml"
WINDOW_STATES = (Align, Fit)  # S3, S4: the states whose classified torques the data is for


@dataclass(frozen=True)
class GeneratorSettings:
    """What the data protocols add to the tree; everything a state does is the tree's own."""

    protocol: str = "tree"  # one of PROTOCOLS
    tree: str = str(LOCK_TREE)
    max_tilt: float = math.radians(32.0)  # fig3: 004 sec. 3.3
    min_tilt: float = math.radians(3.0)  # fig3
    offset: float = 0.002  # fig3: lateral start error of the tip from the hole centre
    direction_tolerance: float = math.radians(8.0)  # fig3: windows while the tilt is this close to the class's
    label_below: float = math.radians(2.0)  # no window once the peg is within this of the axis
    explore: float = 0.4  # tree: probability that a stretch acts on a perturbed class
    explore_stretch: tuple[float, float] = (0.1, 0.5)  # s: length of one stretch of acting
    min_force: float = 2.0  # N of axial force: below it the peg is not pressing on the part
    stride: int = 4  # ticks between windows
    inputs: str = "ft"  # the channels a window keeps (skills.contact_state.window.INPUTS): Table 1's F/T


def hole_axis_in_tcp(episode: MujocoEpisode) -> np.ndarray:
    """The true hole axis seen from the peg: what a window's label is made of."""
    tcp = episode.capabilities["arm"].tcp_pose()
    return tcp.rotation.T @ episode.task.true_hole_pose().z_axis


def place_tilted(episode: Any, class_index: int, tilt: float, offset: np.ndarray) -> None:
    """004 Fig. 3b: the peg at the true hole mouth, tilted by `tilt` so that turning it along the
    class's direction (labels.turn_direction) lines it up: the peg is the hole frame turned about
    -direction, so the correction rotation is +tilt * direction."""
    hole = episode.task.true_hole_pose()
    direction = turn_direction(class_index)
    axis = np.array([-direction[0], -direction[1], 0.0])
    tip = np.array([offset[0], offset[1], episode.task.peg_reach() * math.sin(tilt) + 0.001])  # clear of the plate
    episode.set_tcp_pose(Pose(hole.transform_point(tip), quat_mul(hole.quaternion, quat_from_axis_angle(axis, tilt))))


def off_class(hole_axis: np.ndarray, class_index: int) -> float:
    """Angle between the turn that lines the peg up and the class's turn direction."""
    correction = correction_rotation(hole_axis)
    cos = correction @ turn_direction(class_index) / max(float(np.linalg.norm(correction)), 1e-12)
    return math.acos(float(np.clip(cos, -1.0, 1.0)))


class ContactStateOracle(Observer):
    """The classifier the leaves are given while data is generated: the class from the true
    geometry (or the episode's fixed class under `fig3`). Under `tree`, stretches of 0.1-0.5 s
    act on a class 1-6 steps away round Fig. 3a, with probability `explore` each."""

    def __init__(self, rng: np.random.Generator, settings: GeneratorSettings, fixed_class: int | None) -> None:
        self.rng, self.s, self.fixed_class = rng, settings, fixed_class
        self.until, self.shift = -1.0, 0

    def episode_started(self, run: Run) -> None:
        self.episode = run.episode

    def predict(self, window: np.ndarray) -> int:
        if self.fixed_class is not None:
            return self.fixed_class
        now = self.episode.clock.time
        if now >= self.until:
            self.until = now + self.rng.uniform(*self.s.explore_stretch)
            explore = self.rng.uniform() < self.s.explore
            self.shift = int(self.rng.choice([-1, 1]) * self.rng.integers(1, 7)) if explore else 0
        return (label_from_geometry(hole_axis_in_tcp(self.episode)) + self.shift) % N_CLASSES


def _leaf(node: Behaviour) -> Behaviour:
    """The leaf inside a node's decorators (a timeout, a retry): runner paths sit outermost."""
    while isinstance(node, Decorator):
        node = node.decorated
    return node


class WindowRecorder(Observer):
    """Keeps the window of the running S3/S4 state every `stride` ticks while the peg presses on
    the part and is still tilted (under `fig3`: and turned along its class), labelled from the
    true geometry; ends the episode when its protocol has what it came for."""

    state: Align | Fit | None  # the S3/S4 state running this tick

    def __init__(self, rng: np.random.Generator, settings: GeneratorSettings, fixed_class: int | None) -> None:
        self.rng, self.s, self.fixed_class = rng, settings, fixed_class
        self.windows: list[np.ndarray] = []
        self.labels: list[int] = []

    def episode_started(self, run: Run) -> None:
        self.episode, self.tick, self.state, self.done = run.episode, 0, None, ""
        if self.fixed_class is not None:
            radius, angle = self.s.offset * math.sqrt(self.rng.uniform()), self.rng.uniform(0.0, 2 * math.pi)
            offset = radius * np.array([math.cos(angle), math.sin(angle)])
            place_tilted(run.episode, self.fixed_class, self.rng.uniform(self.s.min_tilt, self.s.max_tilt), offset)

    def node_ticked(self, node: Behaviour, path: str, status: Status, now: float, reason: str) -> None:
        leaf = _leaf(node)
        if isinstance(leaf, WINDOW_STATES) and status == Status.RUNNING:
            self.state = leaf
        elif isinstance(leaf, Fit) and status == Status.SUCCESS:
            self.done = "C4: Fit is done"
        elif self.fixed_class is not None and isinstance(leaf, AdmittanceState) and status == Status.FAILURE:
            self.done = f"{type(leaf).__name__} gave up: fig3 takes one attempt"  # not the tree's back-off

    def tick_ended(self, now: float) -> None:
        state, self.state = self.state, None
        tick, self.tick = self.tick, self.tick + 1
        if state is None and self.fixed_class is None:
            return
        hole_axis = hole_axis_in_tcp(self.episode)
        tilted = math.acos(min(1.0, float(hole_axis[2]))) >= self.s.label_below
        if self.fixed_class is not None and not tilted:
            self.done = "lined up"
        if state is None or not tilted or tick % self.s.stride or not state.window.full:
            return
        if self.fixed_class is not None and off_class(hole_axis, self.fixed_class) > self.s.direction_tolerance:
            return
        if self.episode.capabilities["wrist"].wrench()[2] > self.s.min_force:
            self.windows.append(state.window.array()[:, : INPUTS[self.s.inputs]])
            self.labels.append(label_from_geometry(hole_axis))

    def should_stop(self, run: Run) -> str | None:
        return self.done or None


def _stood_in(tree: TreeSpec, protocol: str) -> dict[str, StandIn]:
    """Under `fig3` the peg is put at the hole mouth: S1 (ApproachHole) is stood in."""
    if protocol != "fig3":
        return {}
    return {n.path: StandIn.succeed() for n in tree.root.walk() if n.leaf is ApproachHole}


def episode_windows(
    tree: TreeSpec,
    cell: Cell,
    seed: int,
    settings: GeneratorSettings,
    follower: Callable[[WindowRecorder], Observer] | None = None,
) -> tuple[list[np.ndarray], list[int]]:
    """Windows (25 x the input's channels each) and labels from one episode of the tree on the
    cell. `follower` builds an observer on the recorder that sees each tick after it (a
    benchmark noting where each window was taken); the windows are the same with or without it."""
    fixed_class = seed % N_CLASSES if settings.protocol == "fig3" else None
    rng = np.random.default_rng([seed, 4])
    oracle = ContactStateOracle(rng, settings, fixed_class)
    recorder = WindowRecorder(rng, settings, fixed_class)
    followers = () if follower is None else (follower(recorder),)
    run_episode(
        tree,
        cell,
        seed,
        tuple(_stood_in(tree, settings.protocol).items()),
        observers=(oracle, recorder, *followers),
        models={ROLE: oracle},
    )
    return recorder.windows, recorder.labels


def generate(
    cell: Cell,
    seeds: range | list[int],
    settings: GeneratorSettings | None = None,
    on_episode: Callable[[], None] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Windows (n, 25, channels of `inputs`) and labels (n,) from one episode per seed (under `fig3` the class goes
    round the 12 directions with the seed); the same seeds give the same data. `on_episode` is
    called after each episode (a progress bar)."""
    s = settings or GeneratorSettings()
    if s.protocol not in PROTOCOLS:
        raise ValueError(f"unknown protocol {s.protocol!r}; one of {', '.join(PROTOCOLS)}")
    if s.inputs not in INPUTS:
        raise ValueError(f"unknown inputs {s.inputs!r}; one of {', '.join(INPUTS)}")
    tree = load_tree(s.tree)
    xs: list[np.ndarray] = []
    ys: list[int] = []
    for seed in seeds:
        windows, labels = episode_windows(tree, cell, seed, s)
        xs.extend(windows)
        ys.extend(labels)
        if on_episode is not None:
            on_episode()
    if not xs:
        return np.zeros((0, 25, INPUTS[s.inputs]), np.float32), np.zeros(0, np.int64)
    return np.array(xs, np.float32), np.array(ys, np.int64)
