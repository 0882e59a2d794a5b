"""Leaves that can be checked without physics: the F/T-error guard of 003, the random increments
of the stochastic search (003 eq. 18), and a leaf holding the arm when it stops."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest
from py_trees.common import Status

from pegbt.core.pose import Pose
from pegbt.skills.base import Context, Skill
from pegbt.skills.leaves.conditions import NoPersistentWrenchError
from pegbt.skills.leaves.pressing import StochasticSearch


@dataclass
class ScriptedRobot:
    """A clock, a wrist sensor and an arm that only notes its commands."""

    time: float = 0.0
    control_period: float = 0.008
    wrist_range: float = math.pi
    reading: np.ndarray = field(default_factory=lambda: np.zeros(6))
    commands: list[str] = field(default_factory=list)

    def wrench(self) -> np.ndarray:
        return self.reading

    def tcp_pose(self) -> Pose:
        return Pose.identity()

    def command_twist(self, twist: np.ndarray, frame: object = "world") -> None:
        self.commands.append(f"twist {twist[0]:g}")

    def hold(self) -> None:
        self.commands.append("hold")


def context(robot: ScriptedRobot) -> Context:
    return Context(clock=robot, capabilities={"arm": robot, "wrist": robot})


def guard(robot: ScriptedRobot, persistence: float = 0.3) -> NoPersistentWrenchError:
    params = {"expected": [0.0] * 6, "force_tolerance": 5.0, "torque_tolerance": 0.3, "persistence": persistence}
    return NoPersistentWrenchError("guard", params, context(robot), "/t/guard", {})


def test_the_guard_holds_through_a_short_error_and_turns_false_on_a_persistent_one() -> None:
    robot = ScriptedRobot()
    node = guard(robot)
    verdicts = []
    for k in range(100):
        robot.time = k * robot.control_period
        # a 0.16 s bump (a chamfer), back to nominal, then a lasting 10 N push (the plate, not the hole)
        robot.reading = np.array([0, 0, 10.0, 0, 0, 0]) if 10 <= k < 30 or k >= 50 else np.zeros(6)
        verdicts.append(node.check())
    assert all(v is True for v in verdicts[:50])
    first_false = next(k for k, v in enumerate(verdicts) if v is not True)
    assert (first_false - 50) * robot.control_period == pytest.approx(0.3, abs=0.01)
    assert verdicts[first_false].startswith("persistent F/T error for 0.30 s: force 10.0 N")


def test_a_torque_error_alone_trips_the_guard() -> None:
    robot = ScriptedRobot(reading=np.array([0, 0, 0, 0.5, 0, 0]))
    node = guard(robot, persistence=0.0)
    assert node.check() is not True


class _Walker(StochasticSearch):
    """The search's own update() over a tip that goes wherever it is sent (no physics)."""

    def __init__(self, walk: str) -> None:
        self.args = {"diameter": 0.015, "speed": 1.0, "drop": 0.001, "max_time": 1e9, "walk": walk}
        self.rng, self.surface, self.started, self.deadline = np.random.default_rng(5), 0.0, 0.0, 0.0
        self.goal, self.position = np.zeros(2), np.zeros(3)
        self.contact = self  # tip() below
        self.goals: list[np.ndarray] = []

    def tip(self) -> np.ndarray:
        return self.position.copy()

    @property
    def now(self) -> float:
        return 0.0

    def move(self, velocity: np.ndarray, sunk: float) -> None:
        self.position[:2] = self.goal  # arrives at once: the next update draws again
        self.goals.append(self.goal.copy())


@pytest.mark.parametrize("walk", ["increments", "points"])
def test_003s_search_walks_by_increments_and_pegbts_variant_stays_in_the_circle(walk: str) -> None:
    search = _Walker(walk)
    for _ in range(400):
        assert search.update() == Status.RUNNING
    goals = np.array(search.goals)
    steps = np.linalg.norm(np.diff(goals, axis=0), axis=1)
    reach = np.linalg.norm(goals, axis=1).max()
    if walk == "increments":  # eq. 18: p += epsilon, |epsilon| <= 7.5 mm; a walk leaves the circle
        assert steps.max() <= 0.0075 + 1e-12 and reach > 0.015
    else:  # points anywhere in the circle: steps up to its diameter, never beyond its radius
        assert reach <= 0.0075 and steps.max() > 0.0075


def test_the_increments_fill_the_search_circle_uniformly() -> None:
    search = StochasticSearch.__new__(StochasticSearch)
    search.args = {"diameter": 0.015}
    search.rng = np.random.default_rng(3)
    points = np.array([search.increment() for _ in range(4000)])
    radii = np.linalg.norm(points, axis=1)
    assert radii.max() <= 0.0075
    # uniform over the disc: a quarter of the points within half the radius
    assert np.mean(radii < 0.00375) == pytest.approx(0.25, abs=0.03)
    assert np.abs(points.mean(axis=0)).max() < 0.0005


class Mover(Skill):
    """Commands a twist of `speed` each tick."""

    needs = frozenset({"arm"})

    def update(self) -> Status:
        self.arm.command_twist(np.array([self.args["speed"], 0, 0, 0, 0, 0]))
        return Status.RUNNING


def test_a_leaf_that_stops_while_its_command_runs_holds_the_arm() -> None:
    robot = ScriptedRobot()
    ctx = context(robot)
    mover = Mover("m", {"speed": 1.0}, ctx, "/t/m", {})
    mover.tick_once()
    mover.stop(Status.INVALID)  # halted: a timeout, a guard, a higher-priority branch
    assert robot.commands == ["twist 1", "hold"]


def test_a_leaf_whose_command_was_replaced_leaves_the_arm_alone() -> None:
    """A reactive fallback stops the lower-priority leaf after the new one has commanded: that
    stop must not cancel the new command."""
    robot = ScriptedRobot()
    ctx = context(robot)
    first, second = Mover("a", {"speed": 1.0}, ctx, "/t/a", {}), Mover("b", {"speed": 2.0}, ctx, "/t/b", {})
    first.tick_once()
    second.tick_once()
    first.stop(Status.INVALID)
    second.stop(Status.INVALID)
    second.stop(Status.INVALID)  # a second stop of a stopped leaf holds nothing twice
    assert robot.commands == ["twist 1", "twist 2", "hold"]
