"""Determinism of episodes and physics faults that end an episode instead of raising."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.sim import load_cell


def _trajectory(cell, seed: int) -> np.ndarray:
    ep = cell.episode(seed)
    rows = []
    for k in range(60):
        ep.robot.command_twist(np.array([0.0, 0.0, -0.02, 0.0, 0.0, 0.1 * np.sin(k / 10)]), "tcp")
        ep.advance()
        rows.append(np.concatenate([ep.data.qpos, ep.data.qvel, ep.robot.wrench(), ep.perceived_hole.position]))
    return np.array(rows)


def test_same_seed_same_trajectory_bit_for_bit():
    cell = load_cell("keyhole")
    first, second = _trajectory(cell, 11), _trajectory(cell, 11)
    assert np.array_equal(first, second)
    assert not np.array_equal(first, _trajectory(cell, 12))


def test_substep_monitoring_does_not_change_the_trajectory(round_cell):
    runs = []
    for monitor in (False, True):
        ep = round_cell.episode(4)
        ep.monitor_substeps = monitor
        for _ in range(30):
            ep.robot.command_twist(np.array([0.0, 0.0, -0.05, 0, 0, 0]))
            ep.advance()
        runs.append(ep.data.qpos.copy())
    assert np.array_equal(*runs)


@pytest.mark.parametrize(
    ("fault", "reason"), [("nan", "not finite"), ("warning", "BADCTRL"), ("penetration", "penetration")]
)
def test_injected_faults_end_the_episode_with_a_reason(round_cell, fault, reason, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its warnings to MUJOCO_LOG.TXT in the cwd
    ep = round_cell.episode(0)
    ep.advance()
    assert ep.abort_reason() is None
    ep.inject_fault(fault)
    ep.advance()
    assert ep.abort_reason() is not None
    assert ep.abort_reason().startswith("physics: ") and reason in ep.abort_reason()
    ep.advance()  # a faulted episode stays put and never raises
    assert ep.sample()["t"] == ep.time
