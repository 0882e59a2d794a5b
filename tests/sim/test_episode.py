"""Determinism of episodes, episodes of one cell advancing side by side, and physics faults that
end an episode instead of raising."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.core.pose import Pose
from pegbt.sim import load_cell
from pegbt.skills.capabilities import CAPABILITIES
from tests.sim.conftest import PUSH_DAMPING, SOFT


def _command(ep, k: int) -> None:
    """Period k of a fixed pattern: a twist in tcp, then a wrench towards the hole, then a twist
    in world, so the servo gains and gears change between modes."""
    arm = ep.capabilities["arm"]
    if k < 20:
        arm.command_twist(np.array([0.0, 0.0, -0.02, 0.0, 0.0, 0.1 * np.sin(k / 10)]), "tcp")
    elif k < 40:
        hole = ep.capabilities["perception"].perceived_hole_pose()
        arm.command_wrench(np.array([0, 0, -5.0, 0, 0, 0]), hole, SOFT, PUSH_DAMPING, hole)
    else:
        arm.command_twist(np.array([0.003, 0.0, 0.01, 0.0, 0.05, 0.0]))


def _row(ep) -> np.ndarray:
    perceived = ep.capabilities["perception"].perceived_hole_pose()
    return np.concatenate([ep.data.qpos, ep.data.qvel, ep.capabilities["wrist"].wrench(), perceived.position])


def _trajectory(cell, seed: int, periods: int = 60) -> np.ndarray:
    ep = cell.episode(seed)
    rows = []
    for k in range(periods):
        _command(ep, k)
        ep.advance()
        rows.append(_row(ep))
    return np.array(rows)


def test_same_seed_same_trajectory_bit_for_bit():
    cell = load_cell("keyhole")
    first, second = _trajectory(cell, 11), _trajectory(cell, 11)
    assert np.array_equal(first, second)
    assert not np.array_equal(first, _trajectory(cell, 12))


def test_episodes_of_one_cell_advance_side_by_side():
    """Each episode owns its copy of the model (fixture pose, friction, servo gains and gears):
    stepping two alternately gives exactly what each gives alone, and the cell's model stays
    as compiled."""
    cell = load_cell("inclined_lock")
    compiled = (cell.model.body_pos.copy(), cell.model.geom_friction.copy(), cell.model.actuator_gear.copy())
    alone = {seed: _trajectory(cell, seed) for seed in (3, 5)}
    episodes = {seed: cell.episode(seed) for seed in (3, 5)}
    side_by_side = {seed: [] for seed in episodes}
    for k in range(60):
        for seed, ep in episodes.items():
            _command(ep, k)
            ep.advance()
            side_by_side[seed].append(_row(ep))
    for seed, rows in side_by_side.items():
        assert np.array_equal(np.array(rows), alone[seed])
    assert not np.array_equal(alone[3], alone[5])
    assert all(
        np.array_equal(a, b)
        for a, b in zip(
            compiled, (cell.model.body_pos, cell.model.geom_friction, cell.model.actuator_gear), strict=True
        )
    )


def test_the_episode_provides_the_cells_capabilities(round_cell):
    ep = round_cell.episode(0)
    assert set(ep.capabilities) == round_cell.capabilities
    for name, provider in ep.capabilities.items():
        assert isinstance(provider, CAPABILITIES[name][0]), name
    assert ep.clock.time == 0.0
    ep.advance()
    assert ep.clock.time == pytest.approx(ep.control_period)


def test_set_tcp_pose_teleports_the_peg_at_rest(round_cell):
    ep = round_cell.episode(1)
    arm, hole = ep.capabilities["arm"], ep.task.true_hole_pose()
    above = Pose(hole.transform_point(np.array([0.001, -0.002, 0.01])), hole.quaternion)
    ep.set_tcp_pose(above)
    assert np.allclose(arm.tcp_pose().position, above.position, atol=1e-12)
    assert not arm.tcp_twist().any()
    for _ in range(20):
        ep.advance()
    assert np.linalg.norm(arm.tcp_pose().position - above.position) < 1e-4  # servoed there


def test_substep_monitoring_does_not_change_the_trajectory(round_cell):
    runs = []
    for monitor in (False, True):
        ep = round_cell.episode(4)
        ep.physics.monitor_substeps = monitor
        for _ in range(30):
            ep.capabilities["arm"].command_twist(np.array([0.0, 0.0, -0.05, 0, 0, 0]))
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
    assert ep.task.should_terminate_episode() is None
    ep.inject_fault(fault)
    ep.advance()
    why = ep.task.should_terminate_episode()
    assert why is not None and why.startswith("physics: ") and reason in why
    time = ep.clock.time
    ep.advance()  # a faulted episode stays put and never raises
    assert ep.clock.time == time
    assert ep.task.should_terminate_episode() == why


def test_the_plate_shifts_by_its_own_range_in_y_where_one_is_given() -> None:
    """003's 0.5 x 0.2 m area: `hole_shift_y` bounds y apart from x; without it y takes x's range,
    drawn in the same order, so cells that do not give one keep their episodes."""
    from pegbt.sim import load_cell

    quiet = {"random.hole_yaw": [0, 0]}
    plain = load_cell("cranfield", quiet).episode(3).task.true_hole_pose().position
    same = load_cell("cranfield", {**quiet, "random.hole_shift_y": ["-80 mm", "80 mm"]}).episode(3)
    assert same.task.true_hole_pose().position.tolist() == plain.tolist()
    narrow = load_cell("cranfield", {**quiet, "random.hole_shift_y": ["5 mm", "5 mm"]}).episode(3)
    moved = narrow.task.true_hole_pose().position
    assert moved[0] == plain[0]  # x drawn as before
    centre = load_cell("cranfield", {**quiet, "random.hole_shift": [0, 0]}).episode(3).task.true_hole_pose().position
    assert moved[1] - centre[1] == pytest.approx(0.005)
