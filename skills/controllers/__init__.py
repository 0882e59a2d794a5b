"""Controllers the leaves wrap: plain numpy, no robot, no mujoco, unit-tested on their own."""
