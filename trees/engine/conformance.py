"""The built-in cells satisfy the contracts they implement structurally, statically checked:
nothing in `pegbt.sim` or `pegbt.trees.engine.clock` inherits a protocol, so each function below hands
its argument back as the protocol, and `mypy` rejects this module the day an implementation
stops satisfying one (a member renamed, a signature changed, a read-only member the class lacks).

`CAPABILITY_CHECKS` has one check per name of `CAPABILITIES`: its argument is the class a MuJoCo
episode provides under that name, its result the name's protocol. `tests/sim/test_conformance.py`
holds it to both, the table and the episodes, so that a capability added without its check
fails. The cells' contracts (`Cell`, `Episode`, `Task`, `Clock`) follow, for the MuJoCo and the
clock cell.

Nothing in pegbt imports this module: it imports the MuJoCo cell, hence mujoco. mypy and the
test do."""

from __future__ import annotations

from collections.abc import Callable

from pegbt.sim.arm import SimArm
from pegbt.sim.camera import SimCamera
from pegbt.sim.cell import MujocoCell
from pegbt.sim.episode import MujocoEpisode
from pegbt.sim.hand_driver import SimHand
from pegbt.sim.holder import Holder
from pegbt.sim.perception import SimHoleEstimate
from pegbt.sim.physics import SimClock
from pegbt.sim.task import InsertionTask
from pegbt.sim.wrist_sensor import SimWristSensor
from pegbt.skills.capabilities import (
    Camera,
    CartesianArm,
    Clock,
    Hand,
    HoldingArm,
    HoleEstimate,
    WristSensor,
)
from pegbt.trees.engine.cell_contract import Cell, Episode, Task
from pegbt.trees.engine.clock import ClockCell, ClockEpisode, ClockTask, TickClock

# --- the capabilities, one per name of CAPABILITIES -------------------------------------------


def _arm(provider: SimArm) -> CartesianArm:
    return provider


def _wrist(provider: SimWristSensor) -> WristSensor:
    return provider


def _perception(provider: SimHoleEstimate) -> HoleEstimate:
    return provider  # from the cell's error model (a camera cell's is LocateHole's LocatedHole)


def _camera(provider: SimCamera) -> Camera:
    return provider


def _hand(provider: SimHand) -> Hand:
    return provider


def _holding_arm(provider: Holder) -> HoldingArm:
    return provider


def _left_hand(provider: SimHand) -> Hand:
    return provider


CAPABILITY_CHECKS: dict[str, Callable[..., object]] = {
    "arm": _arm,
    "wrist": _wrist,
    "perception": _perception,
    "camera": _camera,
    "hand": _hand,
    "holding_arm": _holding_arm,
    "left_hand": _left_hand,
}
"""Capability name -> its check (argument: the MuJoCo provider; result: the protocol)."""


# --- the cells' contracts ---------------------------------------------------------------------


def _mujoco_cell(cell: MujocoCell) -> Cell[MujocoEpisode]:
    return cell


def _mujoco_episode(episode: MujocoEpisode) -> Episode:
    return episode


def _insertion_task(task: InsertionTask) -> Task:
    return task


def _sim_clock(clock: SimClock) -> Clock:
    return clock


def _clock_cell(cell: ClockCell) -> Cell[ClockEpisode]:
    return cell


def _clock_episode(episode: ClockEpisode) -> Episode:
    return episode


def _clock_task(task: ClockTask) -> Task:
    return task


def _tick_clock(clock: TickClock) -> Clock:
    return clock
