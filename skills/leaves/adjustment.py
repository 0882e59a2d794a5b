"""002 sec. 3: pose adjustment from the contact wrench. `AdjustByContact` presses the peg down
the perceived hole axis; where it stops on the part short of the success limit, the wrench at
that first contact goes into a learnt model (a broad learning system, eq. 3-7) that predicts the
adjustment delta = [dx, dy, dRx, dRy] (eq. 1), the peg is lifted, moved by it and pressed again,
up to a bound (002 counts a failure past 30 adjustments). With `learn: true` every success adds
the corrected samples of that episode's earlier contacts to the model (eq. 8-10), so the number
of adjustments falls over episodes. `AdjustmentStart` puts the peg at 002's start poses (OA, OB,
alpha: sec. 4.2.1, Fig. 9) for the experiments of Tables 1-3."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.core.pose import Pose
from pegbt.core.units import UnitError
from pegbt.core.vectors import rotate6
from pegbt.skills.base import Skill
from pegbt.skills.bls.adjustment import apply, corrected_samples, start_pose
from pegbt.skills.controllers.pose_servo import PoseServo
from pegbt.skills.entries import ADJUSTMENTS, CONTACT_WRENCH
from pegbt.skills.geometry import insertion_depth
from pegbt.skills.leaves.servo import ServoToPose
from pegbt.skills.registry import register

ROLE = "adjustment"  # Context.models key: a model shared across episodes (learning across them)
DEFAULT_MODEL = "adjustment_bls.npz"


class AdjustmentModel(Protocol):
    """What AdjustByContact asks of a model: delta rows from wrench rows (hole frame), and, to
    learn, rows added on top (eq. 8-10). A broad learning system; 002's DNNs for comparison."""

    def predict(self, x: np.ndarray) -> np.ndarray: ...

    def add_samples(self, x: np.ndarray, y: np.ndarray) -> None: ...

    def save(self, path: Any) -> Any: ...


def load_model(name: str) -> AdjustmentModel:
    """The broad learning system stored at `name`: a path, or a file in skills/models."""
    from pegbt.skills.bls.model import BroadLearningSystem
    from pegbt.skills.contact_state.classifier import resolve

    path = resolve(name)
    if not path.exists():
        raise FileNotFoundError(f"no adjustment model at {path}; {TRAIN_HINT}")
    return BroadLearningSystem.load(path)


TRAIN_HINT = "train one with `python -m pegbt.trees.learning.bls`"


def resolve_model(name: str) -> Path:
    """Where the `model` parameter's file is (a path, or a file in skills/models)."""
    from pegbt.skills.contact_state.classifier import resolve

    return resolve(name)


def _existing_model(name: str) -> str:
    """The `model` field's parser: a missing file is a load-time error at the parameter (the
    model itself loads at the first contact, numpy only)."""
    from pegbt.skills.contact_state.classifier import resolve

    if not resolve(name).exists():
        raise UnitError(f"no adjustment model at {resolve(name)}; {TRAIN_HINT}")
    return name


@register
class AdjustmentStart(ServoToPose):
    """Move to one of 002's start poses above the perceived hole: the tip OA from its centre
    towards alpha, the peg axis through the point OB below the entry (002 eq. 1, Fig. 3)."""

    paper = "002 sec. 4.2.1, Fig. 3, 9"
    params = {
        **ServoToPose.params,
        "oa": Field(float, "length", default=0.004, range=(0.0, 0.05), doc="OA: tip offset from the hole centre"),
        "ob": Field(float, "length", default=0.02, range=(1e-3, 0.5), doc="OB: depth of the axis' pivot B"),
        "alpha": Field(float, "angle", default=0.0, range=(-7.0, 7.0), doc="alpha: direction of the offset"),
        "height": Field(
            float,
            "length",
            default=0.008,
            range=(0.0, 0.1),
            doc="tip height above the entry, clear of the part when tilted",
        ),
    }

    def goal(self) -> Pose:
        a = self.args
        return start_pose(self.perception.perceived_hole_pose(), a["oa"], a["alpha"], a["ob"], a["height"])


@register
class AdjustByContact(Skill):
    """Press down the perceived hole axis; on contact short of `depth`, predict the pose
    adjustment from the contact wrench with the learnt model (002 eq. 1-7), lift, move by it and
    press again, at most `max_adjustments` times; with `learn`, a success adds the episode's
    corrected samples to the model (eq. 8-10)."""

    paper = "002 sec. 3, eq. 1-10"
    params = {
        "speed": Field(float, "velocity", default=0.01, range=(1e-4, 0.2), doc="pressing speed down the axis"),
        "contact_force": Field(
            float, "force", default=10.0, range=(0.1, 100.0), doc="axial force that ends a press: the first contact"
        ),
        "depth": Field(
            float, "length", default=0.01, range=(0.0, 0.5), doc="tip depth below the entry that means the peg is in"
        ),
        "height": Field(
            float,
            "length",
            default=0.008,
            range=(0.0, 0.1),
            doc="tip height above the entry to move at, clear of the part",
        ),
        "settle": Field(
            float, "time", default=0.05, range=(0.0, 2.0), doc="hold at first contact and average the wrench this long"
        ),
        "max_adjustments": Field(int, default=30, range=(0, 1000), doc="fail when one more would be needed (002: 30)"),
        "max_offset": Field(
            float,
            "length",
            default=0.01,
            range=(0.0, 0.1),
            doc="fail when a move would take the tip farther "
            "from the perceived axis: the peg has left the hole (002's DNNs)",
        ),
        "learn": Field(bool, default=False, doc="add each success's corrected samples to the model (eq. 8-10)"),
        "model": Field(
            str,
            default=DEFAULT_MODEL,
            doc="adjustment model: a path or a file in skills/models",
            parse=_existing_model,
            file=resolve_model,
        ),
        "save": Field(str, default="", doc="write the model here after each learning step ('': do not)"),
        "gain": Field(float, "frequency", default=8.0, range=(0.1, 100.0), doc="servo gain of the moves"),
        "max_speed": Field(float, "velocity", default=0.03, range=(1e-4, 1.0), doc="linear speed limit of the moves"),
        "max_move_time": Field(
            float, "time", default=1.5, range=(0.01, 60.0), doc="press from where a lift or move got to after this"
        ),
    }
    writes = (ADJUSTMENTS, CONTACT_WRENCH)
    needs = frozenset({"arm", "wrist", "perception"})

    # set at the first contact of a press, then by each adjustment
    contact_at: float  # s: when the press met the part
    readings: list[np.ndarray]  # the wrenches read since, in the hole frame
    moved_at: float  # s: when the lift or move under way began

    def initialise(self) -> None:
        a = self.args
        self.hole = self.perception.perceived_hole_pose()
        self.servo = PoseServo(a["gain"], a["gain"], a["max_speed"], 1.0)
        tcp = self.arm.tcp_pose()
        self.start = Pose(tcp.position + (a["height"] - self._height(tcp)) * self.hole.z_axis, tcp.quaternion)
        self.phase = "press"
        self.wrenches: list[np.ndarray] = []  # the first-contact wrench of each failed press
        self.actions: list[np.ndarray] = []  # the move after it
        self.write(ADJUSTMENTS.name, 0)

    def _height(self, tcp: Pose) -> float:
        return -insertion_depth(tcp, self.hole)

    def reset(self) -> None:
        self._loaded: AdjustmentModel | None = None

    def _model(self) -> AdjustmentModel:
        model = self.ctx.models.get(ROLE)
        if model is None:  # one per leaf: learning without a shared model stays in this episode
            if self._loaded is None:
                self._loaded = load_model(self.args["model"])
            model = self._loaded
        return model

    def update(self) -> Status:
        tcp = self.arm.tcp_pose()
        if self.phase == "press":
            return self._press(tcp)
        if self.phase == "read":
            return self._read(tcp)
        target = self.lift if self.phase == "lift" else self.start
        position_error, angle_error = self.servo.errors(tcp, target)
        # a move the part blocks (the peg tilted onto its face) ends in a press from there
        if (position_error < 2e-4 and angle_error < 0.003) or self.now - self.moved_at > self.args["max_move_time"]:
            self.phase = "move" if self.phase == "lift" else "press"
            self.moved_at = self.now
        self.arm.command_twist(self.servo.twist(tcp, target))
        return Status.RUNNING

    def _press(self, tcp: Pose) -> Status:
        a = self.args
        if insertion_depth(tcp, self.hole) >= a["depth"]:
            self._learn()
            return Status.SUCCESS
        if self.wrist.wrench()[2] < a["contact_force"]:
            self.arm.command_twist(np.array([0.0, 0.0, -a["speed"], 0.0, 0.0, 0.0]), self.hole)
            return Status.RUNNING
        self.phase, self.contact_at, self.readings = "read", self.now, []
        return self._read(tcp)

    def _read(self, tcp: Pose) -> Status:
        """First contact short of the limit: hold there, average the wrench over `settle` (the
        impact's ringing out of it), in the hole frame where delta is defined; then the move."""
        a = self.args
        self.readings.append(rotate6(self.hole.rotation.T @ tcp.rotation, self.wrist.wrench()))
        if self.now - self.contact_at < a["settle"]:
            self.arm.command_twist(np.zeros(6))
            return Status.RUNNING
        in_hole = np.mean(self.readings, axis=0)
        self.write(CONTACT_WRENCH.name, in_hole)
        if len(self.actions) >= a["max_adjustments"]:
            return self.fail(f"not in after {len(self.actions)} adjustments (contact at {in_hole[2]:.1f} N)")
        step = self._model().predict(in_hole[None, :])[0]
        target = apply(self.start, self.hole, step)
        offset = target.relative_to(self.hole).position[:2]
        if math.hypot(*offset) > a["max_offset"]:
            return self.fail(
                f"adjustment {len(self.actions) + 1} would take the tip {math.hypot(*offset) * 1e3:.1f} mm off the "
                f"axis, beyond {a['max_offset'] * 1e3:g} mm: the peg has left the hole"
            )
        self.wrenches.append(in_hole)
        self.actions.append(step)
        self.write(ADJUSTMENTS.name, len(self.actions))
        self.lift = Pose(tcp.position + (a["height"] - self._height(tcp)) * self.hole.z_axis, tcp.quaternion)
        self.start = target
        self.phase = "lift"
        self.moved_at = self.now
        self.arm.command_twist(self.servo.twist(tcp, self.lift))
        return Status.RUNNING

    def _learn(self) -> None:
        """eq. 8-10: the earlier contacts with the sum of the moves that followed them."""
        if not self.args["learn"] or not self.actions:
            return
        x, y = corrected_samples(self.wrenches, self.actions)
        model = self._model()
        model.add_samples(x, y)
        if self.args["save"]:
            model.save(self.args["save"])
