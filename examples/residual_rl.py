"""9. Residual RL on the Gym environment: the tree (examples/first_insertion.yaml) is the base
policy and a linear policy adds a small twist residual to its commands, from the wrist wrench.
The residual is trained by basic random search (Mania, Guy and Recht 2018, "Simple random
search provides a competitive approach to reinforcement learning", ARS V1): perturb the weights
both ways, run an episode with each, step along the perturbations that did better.

    python examples/residual_rl.py --iterations 5 --directions 2 --max-steps 600

A zero residual leaves every command as the tree gives it, so iteration 0 is `pegbt run`'s
episode; the script prints the return of the current weights after each iteration.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium
import numpy as np

import pegbt.gym  # noqa: F401 - registers pegbt/Cell-v0

TREE = str(Path(__file__).with_name("first_insertion.yaml"))
RESIDUAL = 0.002  # m/s, rad/s: the most the residual adds to any twist component (the leaves move at 5-10 mm/s)


def episode(env: gymnasium.Env, weights: np.ndarray, seed: int, max_steps: int) -> tuple[float, bool]:
    """The return of one episode with the residual `weights` @ wrench, and whether it inserted."""
    obs, info = env.reset(seed=seed)
    wrench = env.unwrapped.parts["wrench"]
    total = 0.0
    for _ in range(max_steps):
        features = obs["observation"][wrench]  # the wrench, already scaled to about [-1, 1]
        action = np.clip(weights @ features, -RESIDUAL, RESIDUAL)
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        if terminated or truncated:
            break
    return total, bool(info["is_success"])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=5)
    parser.add_argument("--directions", type=int, default=2, help="perturbations per iteration")
    parser.add_argument("--max-steps", type=int, default=1500, help="control periods per episode (8 ms each)")
    parser.add_argument("--seed", type=int, default=0, help="episode seed of iteration 0; iteration i uses seed + i")
    parser.add_argument("--step-size", type=float, default=0.02)
    parser.add_argument("--noise", type=float, default=0.002)
    args = parser.parse_args(argv)

    env = gymnasium.make("pegbt/Cell-v0", tree=TREE)
    rng = np.random.default_rng(args.seed)
    weights = np.zeros((6, 6))  # twist residual (world) from the scaled wrench: zero is the tree alone
    for iteration in range(args.iterations):
        seed = args.seed + iteration
        steps = []
        for _ in range(args.directions):
            delta = rng.standard_normal(weights.shape)
            plus, _ = episode(env, weights + args.noise * delta, seed, args.max_steps)
            minus, _ = episode(env, weights - args.noise * delta, seed, args.max_steps)
            steps.append((plus - minus) * delta)
        weights = weights + args.step_size / args.directions * np.sum(steps, axis=0)
        score, inserted = episode(env, weights, seed, args.max_steps)
        print(f"iteration {iteration}: seed {seed}, return {score:.3f}, inserted {inserted}")
    env.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
