"""`pegbt/Cell-v0`: a MuJoCo cell as a goal-conditioned Gymnasium environment, with or without a
tree as the base policy (docs/tutorials/gym.md; docs/design.md, "Decisions").

One `step` is one control period of the episode's `EpisodeLoop`: the tree ticks (its leaves
command a `ResidualArm`, which adds the action), then the world advances. Without a tree the
environment ticks `policy.yaml` beside this file, which commands nothing and guards the force, so
the action is the command itself. The observation holds what the capabilities report, as a
tree's leaves see them; the true hole appears only in `achieved_goal`, the goal-conditioned
API's measure of progress, which the judge's ground truth gives.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from itertools import accumulate
from pathlib import Path
from typing import Any, Literal, SupportsFloat

import gymnasium
import numpy as np
from gymnasium import spaces
from py_trees.common import Status

from pegbt.core.pose import Pose
from pegbt.core.verdict import Outcome
from pegbt.gym.residual import ActionKind, ResidualCell, ResidualEpisode
from pegbt.sim.cell import MujocoCell
from pegbt.sim.episode import MujocoEpisode
from pegbt.trees.engine.cell_contract import Episode
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer
from pegbt.trees.engine.runner import EpisodeLoop
from pegbt.trees.runs.cell_choice import open_cell

POLICY_TREE = Path(__file__).with_name("policy.yaml")
NEEDS = frozenset({"arm", "wrist", "perception"})  # what the observation reads
# (name, size) of the parts of `observation`, in order; CellEnv.parts gives their slices
OBSERVATION_PARTS = (
    ("tcp_position", 3),  # m, world
    ("tcp_quaternion", 4),  # w, x, y, z
    ("tcp_twist", 6),  # m/s, rad/s, world
    ("wrench", 6),  # N, N m: the wrist sensor's reading, in tcp
    ("hole_position", 3),  # the perceived hole's entry, m, world
    ("hole_quaternion", 4),
    ("tip_in_hole", 3),  # the tcp's position in the perceived hole frame, m (-z: deeper)
)
ACTION_HIGH: dict[str, tuple[float, ...]] = {
    "twist": (0.05, 0.05, 0.05, 0.5, 0.5, 0.5),  # m/s, rad/s: the shipped trees move at 5-20 mm/s
    "wrench": (20.0, 20.0, 20.0, 1.0, 1.0, 1.0),  # N, N m: twice the trees' 10 N push
}
# D of a wrench action without a tree, and of a wrench residual crossing into a twist (admittance):
# Insert's lateral damping of the round-hole tree, 10 N -> 25 mm/s; 0.1 N m -> 0.25 rad/s
DAMPING = (400.0, 400.0, 400.0, 0.4, 0.4, 0.4)


class _Stage(Observer[Episode]):
    """The paths running after the last tick; the stage is the deepest of them (a leaf)."""

    def __init__(self) -> None:
        self.running: dict[str, None] = {}  # ordered: the order they started in

    def status_changed(self, now: float, path: str, old: Status, new: Status, reason: str) -> None:
        if new is Status.RUNNING:
            self.running[path] = None
        else:
            self.running.pop(path, None)

    def stage(self) -> str:
        return max(self.running, key=lambda path: path.count("/"), default="")


class CellEnv(gymnasium.Env[dict[str, np.ndarray], np.ndarray]):
    """A cell (`round_hole`, a cell file, or an opened MujocoCell, which environments may share:
    each episode copies its model) with `tree` (a tree file, `pegbt:NAME`) as the base
    policy, or none. `action`: "twist" (default) or "wrench", in `world`, bounded by
    `action_high` (SI, symmetric; default ACTION_HIGH). `params`, `cell_params`: the tree's
    params and the cell's overrides, as `--param` and `--cell-param`. `max_force` (N): the force
    guard without a tree (a tree has its own). `damping`: D of a wrench action (see
    `pegbt.gym.residual`). `reward`: "dense" (minus the goal distance in m) or "sparse" (-1
    until within `goal_tolerance`, then 0)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 125}
    action_space: spaces.Box  # its bounds clip the action

    def __init__(
        self,
        cell: str | MujocoCell | None = None,
        tree: str | None = None,
        *,
        action: ActionKind = "twist",
        action_high: Sequence[float] | None = None,
        params: Mapping[str, Any] | None = None,
        cell_params: Mapping[str, Any] | None = None,
        max_force: float = 50.0,
        damping: Sequence[float] = DAMPING,
        reward: Literal["dense", "sparse"] = "dense",
        goal_tolerance: float = 5e-4,
        render_mode: str | None = None,
        width: int = 320,
        height: int = 240,
    ) -> None:
        if action not in ACTION_HIGH:
            raise ValueError(f"action {action!r}: 'twist' or 'wrench'")
        if reward not in ("dense", "sparse"):
            raise ValueError(f"reward {reward!r}: 'dense' or 'sparse'")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode {render_mode!r}: None or 'rgb_array'")
        self.tree = load_tree(tree, params) if tree is not None else load_tree(POLICY_TREE, {"max_force": max_force})
        if isinstance(cell, MujocoCell) and cell_params:
            raise ValueError("cell_params need a cell name or file, not an opened cell")
        # policy.yaml names no cell
        opened = (
            cell if isinstance(cell, MujocoCell) else open_cell(cell or self.tree.cell or "round_hole", cell_params)
        )
        if not isinstance(opened, MujocoCell) or not opened.capabilities >= NEEDS:
            raise ValueError(f"cell '{opened.name}' is not a MuJoCo cell with an arm, a wrist sensor and perception")
        self.cell = opened
        self.with_tree = tree is not None
        self.action_kind = action
        self.reward_kind, self.goal_tolerance = reward, goal_tolerance
        self.render_mode, self.width, self.height = render_mode, width, height
        self.metadata = {**self.metadata, "render_fps": round(1.0 / opened.config.control_period)}
        self._residual_cell = ResidualCell(opened, action, np.asarray(damping, float))
        self._success_depth = opened.config.success.depth
        self._stages = _Stage()
        self._loop: EpisodeLoop[ResidualEpisode[MujocoEpisode]] | None = None
        self._episode: ResidualEpisode[MujocoEpisode] | None = None

        high = np.asarray(action_high if action_high is not None else ACTION_HIGH[action], np.float32)
        self.action_space = spaces.Box(-high, high, dtype=np.float32)
        ends = list(accumulate(n for _, n in OBSERVATION_PARTS))
        self.parts = {name: slice(end - n, end) for (name, n), end in zip(OBSERVATION_PARTS, ends, strict=True)}
        size = ends[-1]
        goal = spaces.Box(-np.inf, np.inf, (3,), np.float64)
        observation = spaces.Box(-np.inf, np.inf, (size,), np.float64)
        parts: dict[str, spaces.Space[np.ndarray]] = {
            "observation": observation,
            "achieved_goal": goal,
            "desired_goal": goal,
        }
        # gymnasium types Dict as a space of dict[str, Space]; its samples are dicts of the parts' arrays
        self.observation_space = spaces.Dict(parts)  # type: ignore[assignment]
        self.desired_goal = np.array([0.0, 0.0, -self._success_depth])

    # --- the Gymnasium API ------------------------------------------------------------------

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Episode `seed` of the cell, as `pegbt run --seed SEED`; without a seed, one drawn
        from the environment's generator (so reset(seed=s), reset(), ... repeat)."""
        super().reset(seed=seed)
        self._end()
        episode_seed = seed if seed is not None else int(self.np_random.integers(2**31))
        self._stages = _Stage()
        loop = EpisodeLoop(self.tree, self._residual_cell, episode_seed, observers=[self._stages])
        if loop.early is not None:
            raise RuntimeError(f"episode {episode_seed} of cell '{self.cell.name}': {loop.early.reason}")
        self._loop, self._episode = loop, loop.episode
        assert self._episode is not None
        if not self.with_tree and self.action_kind == "wrench":
            # the command the action adds to: a pure wrench, damped, no stiffness
            arm = self._episode.arm
            arm.command_wrench(np.zeros(6), arm.tcp_pose(), np.zeros(6), self._residual_cell.damping)
        observation = self._observation()
        return observation, self._info(False)

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], SupportsFloat, bool, bool, dict[str, Any]]:
        loop, episode = self._loop, self._episode
        if loop is None or episode is None or loop.over:
            raise RuntimeError("the episode is over: call reset()")
        low, high = self.action_space.low, self.action_space.high
        episode.arm.begin_period(np.clip(np.asarray(action, np.float64), low, high))
        over = not loop.tick()
        if not over:
            episode.arm.follow_up()
            over = not loop.advance()
        # without a tree the policy has reached the goal when the judge would call it success
        reached = not self.with_tree and not over and episode.task.judge(Outcome.SUCCESS).success
        observation = self._observation()
        truncated = over and bool(loop.stop_reason) and not loop.error and not episode.task.should_terminate_episode()
        info = self._info(reached)
        if over or reached:
            result = loop.result()
            if reached:  # policy.yaml runs on: the goal, which the judge confirmed, ends the episode
                result = replace(result, status=Outcome.SUCCESS, reason="")
            info.update(is_success=result.success, episode=result)
        reward = float(self.compute_reward(observation["achieved_goal"], observation["desired_goal"], info))
        return observation, reward, (over or reached) and not truncated, truncated, info

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> np.ndarray:
        """Vectorised over leading axes, as HER relabels: minus the distance (m), or -1 / 0
        beyond / within `goal_tolerance`."""
        distance = np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)
        if self.reward_kind == "dense":
            return -distance
        return -(distance > self.goal_tolerance).astype(np.float64)

    def render(self) -> np.ndarray | None:
        """The episode now, through the cell's renderer (`pegbt cell render`'s camera on the
        hole), as an (height, width, 3) uint8 array."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() without a render_mode: make the environment with render_mode='rgb_array'")
            return None
        if self._episode is None:
            raise RuntimeError("call reset() before render()")
        import mujoco

        from pegbt.sim.render import scene_view  # matplotlib and the renderer load only when asked

        try:
            return scene_view(self.cell, self._episode.inner, self.width, self.height).pixels
        except mujoco.FatalError as exc:  # mujoco was imported, before pegbt.gym, without a GL platform
            raise RuntimeError(
                f"cannot render: {exc}. Set MUJOCO_GL=egl (headless) or glfw before anything imports mujoco"
            ) from None

    def close(self) -> None:
        self._end()

    @property
    def episode(self) -> MujocoEpisode | None:
        """The running MuJoCo episode (its task's ground truth, `inject_fault` for tests), or None."""
        return self._episode.inner if self._episode is not None else None

    # --- observations -----------------------------------------------------------------------

    def _observation(self) -> dict[str, np.ndarray]:
        assert self._episode is not None
        capabilities = self._episode.capabilities
        tcp: Pose = capabilities["arm"].tcp_pose()
        hole: Pose = capabilities["perception"].perceived_hole_pose()
        observation = np.concatenate(
            [
                tcp.position,
                tcp.quaternion,
                capabilities["arm"].tcp_twist(),
                capabilities["wrist"].wrench(),
                hole.position,
                hole.quaternion,
                hole.inverse().transform_point(tcp.position),
            ]
        )
        # the goal: the tip in the true hole frame, depth counted down to the success depth
        # (deeper is as good), so that within goal_tolerance of desired_goal the task's depth holds
        achieved = self._episode.inner.task.true_hole_pose().inverse().transform_point(tcp.position)
        achieved[2] = max(achieved[2], -self._success_depth)
        return {"observation": observation, "achieved_goal": achieved, "desired_goal": self.desired_goal.copy()}

    def _info(self, success: bool) -> dict[str, Any]:
        assert self._loop is not None
        return {"is_success": success, "stage": self._stages.stage(), "time": self._loop.clock.time}

    def _end(self) -> None:
        if self._loop is not None:
            self._loop.stop()
        self._loop = self._episode = None
