"""pegbt/Cell-v0 (docs/tutorials/gym.md) on real physics: Gymnasium's checker, deterministic
random and vectorised rollouts, the action as the command or as a residual on a shipped tree,
and how episodes end. Nothing is trained."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")  # the optional extra pegbt[gym]

from gymnasium.utils.env_checker import check_env  # noqa: E402
from gymnasium.vector import SyncVectorEnv  # noqa: E402

import pegbt.gym  # noqa: E402, F401  (registers pegbt/Cell-v0)
from pegbt.gym import CellEnv  # noqa: E402
from pegbt.trees.runs.cell_choice import open_cell  # noqa: E402
from pegbt.trees.testing import run_tree  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
TREE = "pegbt:round_hole_insertion.yaml"
ZERO = np.zeros(6, np.float32)


def rollout(env: gymnasium.Env, seed: int, steps: int) -> list[np.ndarray]:
    """The observations of `steps` random actions (drawn from a generator seeded with `seed`)."""
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    seen = [obs["observation"]]
    for _ in range(steps):
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        seen.append(obs["observation"])
        if terminated or truncated:
            break
    return seen


# the observation is unbounded by nature (positions, wrenches): Gymnasium's advice does not apply
@pytest.mark.filterwarnings("ignore:.*observation space m..imum value is:UserWarning")
def test_gymnasium_checker_passes() -> None:
    env = gymnasium.make("pegbt/Cell-v0", cell="round_hole")
    check_env(env.unwrapped, skip_render_check=True)  # render: test_render, one small frame
    obs, info = env.reset(seed=0)
    assert obs["observation"].shape == (29,) and obs["desired_goal"][2] == pytest.approx(-0.038)
    assert set(info) >= {"is_success", "stage", "time"}


def test_render_gives_one_rgb_frame() -> None:
    env = gymnasium.make("pegbt/Cell-v0", render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8 and frame.std() > 0


def test_render_works_without_mujoco_gl_in_the_environment() -> None:
    """The CLI set MUJOCO_GL, the env did not: render() ended in mujoco.FatalError."""
    import os

    code = (
        "import gymnasium, pegbt.gym\n"
        "env = gymnasium.make('pegbt/Cell-v0', render_mode='rgb_array', width=64, height=48)\n"
        "env.reset(seed=0)\n"
        "print(env.render().shape)\n"
    )
    environment = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=environment, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "(48, 64, 3)"


def test_random_rollouts_repeat_and_two_envs_of_one_cell_step_side_by_side() -> None:
    cell = open_cell("round_hole")
    one, two = CellEnv(cell), CellEnv(cell)
    first = rollout(one, 7, 150)
    one.reset(seed=3)
    two.reset(seed=7)
    two.action_space.seed(7)
    for expected in first[1:]:  # `one` runs another episode of the cell in step: nothing leaks
        one.step(ZERO)
        obs, *_ = two.step(two.action_space.sample())
        np.testing.assert_array_equal(obs["observation"], expected)
    again = rollout(one, 7, 150)
    assert len(again) == len(first) and all(np.array_equal(a, b) for a, b in zip(again, first, strict=True))
    assert not np.array_equal(rollout(one, 8, 5)[0], first[0])  # the seed picks the episode


def test_a_vectorised_rollout_is_the_single_rollouts() -> None:
    vector = SyncVectorEnv([lambda: gymnasium.make("pegbt/Cell-v0") for _ in range(2)])
    obs, _ = vector.reset(seed=[11, 12])
    actions = np.random.default_rng(0).uniform(-0.05, 0.05, (60, 2, 6)).astype(np.float32)
    seen = [obs["observation"]]
    for action in actions:
        obs, reward, *_ = vector.step(action)
        seen.append(obs["observation"])
    assert reward.shape == (2,)
    for index, seed in enumerate((11, 12)):
        single = CellEnv()
        obs, _ = single.reset(seed=seed)
        np.testing.assert_array_equal(seen[0][index], obs["observation"])
        for step, action in enumerate(actions):
            obs, *_ = single.step(action[index])
            np.testing.assert_array_equal(seen[step + 1][index], obs["observation"])


@pytest.mark.parametrize("kind", ["twist", "wrench"])
def test_zero_residual_runs_the_tree_as_pegbt_run(kind: str) -> None:
    expected = run_tree(TREE, "round_hole", 0)
    env = CellEnv("round_hole", TREE, action=kind)
    env.reset(seed=0)
    stages, terminated, truncated = [], False, False
    while not (terminated or truncated):
        _, reward, terminated, truncated, info = env.step(ZERO)
        if info["stage"] and info["stage"] not in stages:
            stages.append(info["stage"])
    result = info["episode"]
    assert terminated and not truncated and info["is_success"] and reward > -1e-3
    assert (result.status, result.sim_time_s, result.peak_force_n) == (
        expected.status,
        expected.sim_time_s,
        expected.peak_force_n,
    )
    assert result.stages == expected.stages
    assert stages == [f"/insertion/{name}" for name in ("ApproachHole", "Touch", "SpiralSearch", "Insert")]


def test_a_residual_joins_the_trees_commands() -> None:
    """Lifting the peg while the tree approaches the hole moves it off the tree's own path."""
    plain, lifted = CellEnv("round_hole", TREE), CellEnv("round_hole", TREE)
    plain.reset(seed=0)
    lifted.reset(seed=0)
    for _ in range(40):
        a, *_ = plain.step(ZERO)
        b, *_ = lifted.step(np.array([0, 0, 0.01, 0, 0, 0], np.float32))
    rise = b["observation"][2] - a["observation"][2]
    assert 0.0005 < rise < 0.0032  # 10 mm/s for 0.32 s, less what ApproachHole's servo takes back


@pytest.mark.parametrize(("kind", "action", "rise"), [("twist", 0.02, 0.008), ("wrench", 4.0, 0.004)])
def test_without_a_tree_the_action_is_the_command(kind: str, action: float, rise: float) -> None:
    """Upwards in free space for 0.4 s: 20 mm/s, or 4 N against 400 N s/m of damping (10 mm/s)."""
    env = CellEnv(action=kind)
    start, _ = env.reset(seed=2)
    for _ in range(50):
        obs, *_ = env.step(np.array([0, 0, action, 0, 0, 0], np.float32))
    moved = obs["observation"][:3] - start["observation"][:3]
    assert moved[2] == pytest.approx(rise, rel=0.02) and np.abs(moved[:2]).max() < 1e-6


def test_episodes_end_on_the_force_guard_a_physics_fault_and_the_time_limit(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # MuJoCo logs the injected fault's warnings to MUJOCO_LOG.TXT in the cwd
    env = CellEnv()
    env.reset(seed=2)
    for _ in range(100):  # down onto the plate at 50 mm/s
        _, _, terminated, truncated, info = env.step(np.array([0, 0, -0.05, 0, 0, 0], np.float32))
        if terminated or truncated:
            break
    assert terminated and not truncated and "wrist force" in info["episode"].reason
    env.reset(seed=1)
    env.episode.inject_fault("nan")
    _, _, terminated, truncated, info = env.step(ZERO)
    assert terminated and not truncated and info["episode"].reason.startswith("physics:")
    short = CellEnv(cell_params={"time_limit": "0.2 s"})
    short.reset(seed=0)
    steps = 0
    while True:
        steps += 1
        _, _, terminated, truncated, info = short.step(ZERO)
        if terminated or truncated:
            break
    assert (steps, terminated, truncated) == (25, False, True) and not info["is_success"]
    with pytest.raises(RuntimeError, match="reset"):
        short.step(ZERO)


def test_compute_reward_is_vectorised() -> None:
    env = CellEnv(reward="sparse", goal_tolerance=0.001)
    desired = np.array([0.0, 0.0, -0.038])
    achieved = np.array([[0.0, 0.0, -0.038], [0.0, 0.002, -0.038], [0.0, 0.0, -0.0375]])
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, {}), [0.0, -1.0, 0.0])
    dense = CellEnv().compute_reward(achieved, np.broadcast_to(desired, achieved.shape), {})
    np.testing.assert_allclose(dense, [0.0, -0.002, -0.0005])


def test_nothing_outside_pegbt_gym_imports_gymnasium() -> None:
    for folder in ("core", "skills", "sim", "trees", "pegbt"):
        for path in (ROOT / folder).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
                if isinstance(node, ast.ImportFrom) and node.module:
                    names = [node.module]
                assert not any(n.split(".")[0] == "gymnasium" for n in names), f"{path}:{node.lineno}"
    script = (
        "import sys\nfrom pegbt.trees.cli.main import main\ntry:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
    )
    script += "assert 'gymnasium' not in sys.modules"
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
