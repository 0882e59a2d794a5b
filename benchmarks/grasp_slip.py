"""Grasp stability on a hand cell, measured from ground truth by an observer (observers may read
the task: docs/design.md, "Observers"): how far the peg slips, turns and tilts in the palm
while a `SecureGrasp` holds it, and how far the peg's true turn in the hand differs from the
turn the fingers measured (001 eq. 11) during each `InHandRotate`; on a cell whose holding arm
grasps the part with a second hand, how far the part slips and turns in that hand (its hole
frame in the left palm) while a left `SecureGrasp` holds it: through the lift, and through the
assembly."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.core.pose import Pose
from pegbt.sim.wrist_range import turn_about_axis
from pegbt.skills.geometry import tilt
from pegbt.skills.leaves.hand import InHandRotate, SecureGrasp
from pegbt.trees.engine.observers import Observer


@dataclass
class Slip:
    """One leaf's run: the peg's largest displacement (m), turn (rad) and tilt (rad: its axis
    away from where it pointed) in the palm from where it was when the leaf started; for a
    rotation, also the true turn and the measured one."""

    kind: str  # "rotation" | "hold" (the peg in the right hand) | "part" (the part in the left)
    start: float
    displacement: float = 0.0
    turn: float = 0.0
    tilt: float = 0.0
    measured_turn: float = 0.0
    end: float = math.nan

    @property
    def turn_error(self) -> float:
        """A rotation's true turn less the measured one (rad)."""
        return self.turn - self.measured_turn


@dataclass
class GraspSlip(Observer):
    records: list[Slip] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._open: dict[str, tuple[Slip, Pose, Behaviour]] = {}

    def episode_started(self, run) -> None:
        self._task = run.episode.task

    def node_ticked(self, node: Behaviour, path: str, status: Status, now: float, reason: str) -> None:
        if path in self._open:
            return
        while hasattr(node, "decorated"):  # a timeout's path names the leaf it wraps
            node = node.decorated
        if not isinstance(node, (InHandRotate, SecureGrasp)):
            return
        left = node.args.get("hand") == "left"
        start = self._task.part_in_hand() if left else self._task.peg_in_hand()
        if start is not None:
            kind = "part" if left else "rotation" if isinstance(node, InHandRotate) else "hold"
            self._open[path] = (Slip(kind, now), start, node)

    def advanced(self, run) -> None:
        peg, part = self._task.peg_in_hand(), self._task.part_in_hand()
        for slip, start, _ in self._open.values():
            now = part if slip.kind == "part" else peg
            moved = float(((now.position - start.position) ** 2).sum() ** 0.5)
            turn = turn_about_axis(start.quaternion, now.quaternion)
            slip.displacement = max(slip.displacement, moved)
            slip.tilt = max(slip.tilt, tilt(now, start))
            slip.turn = turn if slip.kind == "rotation" else max(slip.turn, abs(turn))

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        if path in self._open and new != Status.RUNNING:
            slip, _, node = self._open.pop(path)
            slip.end = now
            if isinstance(node, InHandRotate):
                slip.measured_turn = node.turned
            self.records.append(slip)

    def of(self, kind: str) -> list[Slip]:
        return [r for r in self.records if r.kind == kind]
