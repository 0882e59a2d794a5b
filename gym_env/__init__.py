"""pegbt.gym: a MuJoCo cell, with or without a tree as the base policy, as a Gymnasium
environment (docs/tutorials/gym.md). Importing it registers `pegbt/Cell-v0`:

    import gymnasium
    import pegbt.gym  # noqa: F401  (or gymnasium.make("pegbt.gym:pegbt/Cell-v0", ...))

    env = gymnasium.make("pegbt/Cell-v0", cell="round_hole", tree="pegbt:round_hole_insertion.yaml")

Needs the optional extra `pegbt[gym]`; nothing else in pegbt imports gymnasium."""

from __future__ import annotations

import os

# MuJoCo picks its GL platform once, when it is first imported, and pegbt.gym.env imports it:
# headless by default, as `pegbt cell render` (a desktop user may set MUJOCO_GL=glfw first)
os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium

from pegbt.gym.env import CellEnv

__all__ = ["CellEnv"]

# no max_episode_steps: the cell's own time limit truncates, on simulation time
gymnasium.register(id="pegbt/Cell-v0", entry_point="pegbt.gym.env:CellEnv")
