"""Residual RL over a tree (docs/tutorials/gym.md): the arm the tree's leaves command is a proxy of
the episode's own, which adds the policy's residual to whatever command is in force. Leaves are
untouched: they see a `CartesianArm` as always (docs/design.md, "Capability protocols").

The residual is a 6-vector in `world`, a twist [m/s, rad/s] or a wrench [N, N m] after the
environment's action kind. It joins the command in force as follows:

| command in force | twist residual v | wrench residual w |
|---|---|---|
| `command_twist(t, frame)` | t + v | t + w / D (admittance, D the environment's damping) |
| `command_wrench(f, target, K, D_c, frame)` | f + D_c v (the impedance's velocity reference moves by v) | f + w |
| `hold()` | a twist v in `world` | a twist w / D |

Both expressed in the command's frame. A leaf commands when it chooses to, the policy every
control period: when the tree has not commanded in a period and the residual changed, the
command in force is issued again with the new one (`follow_up`). A zero residual passes every
command on untouched and issues nothing of its own, so the tree runs as `pegbt run` runs it."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Generic, Literal, TypeVar

import numpy as np

from pegbt.core.pose import Pose
from pegbt.core.vectors import rotate6
from pegbt.skills.capabilities import ArmView, CartesianArm, Clock, Frame
from pegbt.trees.engine.cell_contract import Cell, Episode, Task

ActionKind = Literal["twist", "wrench"]
_ZERO = np.zeros(6)
InnerEpisodeT = TypeVar("InnerEpisodeT", bound=Episode)  # the wrapped cell's, for what the environment reads of it


class ResidualArm(ArmView):
    """A `CartesianArm` that adds `residual` (set by the environment before each tick) to the
    commands it passes on to `arm`."""

    __slots__ = ("_applied", "_command", "_commanded", "_damping", "kind", "residual")

    def __init__(self, arm: CartesianArm, kind: ActionKind, damping: np.ndarray) -> None:
        super().__init__(arm)
        self.kind, self._damping = kind, damping
        self.residual = _ZERO
        self._applied = _ZERO  # the residual the command in force carries
        # the command in force, as it is issued again: a `tcp` frame fixed where it was given
        self._command: tuple[Callable[..., None], tuple[Any, ...]] = (self._hold, ())
        self._commanded = False  # whether a command came in this control period

    def command_twist(self, twist: np.ndarray, frame: Frame = "world") -> None:
        self._in_force(self._twist, (np.asarray(twist, float), frame))

    def command_wrench(
        self, wrench: np.ndarray, target: Pose, stiffness: np.ndarray, damping: np.ndarray, frame: Frame = "world"
    ) -> None:
        self._in_force(self._wrench, (np.asarray(wrench, float), target, stiffness, np.asarray(damping, float), frame))

    def hold(self) -> None:
        self._in_force(self._hold, ())

    def begin_period(self, residual: np.ndarray) -> None:
        """Before the tree's tick: the residual of this control period."""
        self.residual, self._commanded = residual, False

    def follow_up(self) -> None:
        """After the tree's tick: when no leaf commanded and the residual changed, issue the
        command in force again with the new residual."""
        if not self._commanded and not np.array_equal(self.residual, self._applied):
            issue, args = self._command
            issue(*args)

    # --- issuing ----------------------------------------------------------------------------

    def _in_force(self, issue: Callable[..., None], args: tuple[Any, ...]) -> None:
        issue(*args)
        frame = args[-1] if args else None
        if frame == "tcp":  # issued again later, it must keep the axes the leaf meant
            args = (*args[:-1], self._arm.tcp_pose())
        self._command, self._commanded = (issue, args), True

    def _in(self, vector: np.ndarray, frame: Frame) -> np.ndarray:
        """A world 6-vector in `frame`'s axes."""
        if isinstance(frame, Pose):
            return rotate6(frame.rotation.T, vector)
        if frame == "tcp":
            return rotate6(self._arm.tcp_pose().rotation.T, vector)
        return vector

    def _velocity(self) -> np.ndarray:
        """The residual as a world twist."""
        return self.residual if self.kind == "twist" else self.residual / self._damping

    def _twist(self, twist: np.ndarray, frame: Frame) -> None:
        self._applied = residual = self.residual
        self._arm.command_twist(twist + self._in(self._velocity(), frame) if residual.any() else twist, frame)

    def _wrench(
        self, wrench: np.ndarray, target: Pose, stiffness: np.ndarray, damping: np.ndarray, frame: Frame
    ) -> None:
        self._applied = residual = self.residual
        if residual.any():
            extra = self._in(residual, frame)
            wrench = wrench + (damping * extra if self.kind == "twist" else extra)
        self._arm.command_wrench(wrench, target, stiffness, damping, frame)

    def _hold(self) -> None:
        self._applied = residual = self.residual
        if residual.any():
            self._arm.command_twist(self._velocity(), "world")
        else:
            self._arm.hold()


class ResidualEpisode(Generic[InnerEpisodeT]):
    """An episode of `cell` whose `arm` is a ResidualArm; everything else is the episode's own
    (`inner`, for what the environment reads beyond the Episode contract)."""

    def __init__(self, inner: InnerEpisodeT, arm: ResidualArm) -> None:
        self.inner, self.arm = inner, arm
        self.clock: Clock = inner.clock
        self.task: Task = inner.task
        self.control_period: float = inner.control_period
        self.time_limit: float = inner.time_limit
        self.capabilities: Mapping[str, Any] = {**inner.capabilities, "arm": arm}

    def advance(self) -> None:
        self.inner.advance()

    def close(self) -> None:
        self.inner.close()


class ResidualCell(Generic[InnerEpisodeT]):
    """`cell`, whose episodes are ResidualEpisodes (what `EpisodeLoop` opens)."""

    def __init__(self, cell: Cell[InnerEpisodeT], kind: ActionKind, damping: np.ndarray) -> None:
        self.cell, self.kind, self.damping = cell, kind, damping
        self.name, self.capabilities = cell.name, cell.capabilities

    def episode(self, seed: int) -> ResidualEpisode[InnerEpisodeT]:
        inner = self.cell.episode(seed)
        return ResidualEpisode(inner, ResidualArm(inner.capabilities["arm"], self.kind, self.damping))
