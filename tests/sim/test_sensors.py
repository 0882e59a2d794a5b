"""The wrist wrench against MuJoCo's own contact forces, free-space readings, zeroing, filters,
the arm's twist tracking and hold, and the perception error model."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pegbt.core.filtering import WrenchFilterSpec
from pegbt.core.pose import Pose, quat_from_tilt, quat_mul
from pegbt.sim import load_cell
from pegbt.sim.cellfile import load_cell_config
from pegbt.sim.perception import perceive
from pegbt.skills.filters import FilteredWrist
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.runner import EpisodeLoop

LOGIC = Path(__file__).resolve().parents[2] / "examples" / "logic.yaml"


def _press_on_face(ep, tilt: float) -> None:
    """Rest the peg, tilted, on the fixture's top face beside the hole, pressing with 8 N."""
    hole, arm = ep.task.true_hole_pose(), ep.capabilities["arm"]
    quat = quat_mul(hole.quaternion, quat_from_tilt(tilt, 0.3))
    target = Pose(hole.transform_point(np.array([0.0, 0.03, -0.001])), quat)
    stiffness = np.array([2000.0, 2000.0, 0.0, 20.0, 20.0, 20.0])
    damping = np.array([200.0, 200.0, 200.0, 1.0, 1.0, 1.0])
    ep.set_tcp_pose(Pose(target.position + hole.z_axis * 0.004, quat))
    while ep.clock.time < 1.5:
        arm.command_wrench(np.array([0, 0, -8.0, 0, 0, 0]), target, stiffness, damping, hole)
        ep.advance()


def test_compensated_wrench_matches_contact_forces_at_rest(round_cell):
    ep = round_cell.episode(0)
    _press_on_face(ep, np.radians(10))
    truth, reading = ep.task.contact_wrench_from_contacts(), ep.capabilities["wrist"].wrench()
    assert np.linalg.norm(truth[:3]) > 7.0
    assert np.abs(reading[:3] - truth[:3]).max() < 0.05
    assert np.abs(reading[3:] - truth[3:]).max() < 0.005


def test_slow_free_motion_reads_zero_within_noise():
    cell = load_cell("round_hole", {"random.peg_tilt": ["30 deg", "30 deg"], "random.peg_height": ["20 mm", "20 mm"]})
    ep = cell.episode(1)
    readings = []
    while ep.clock.time < 1.0:
        ep.capabilities["arm"].command_twist(np.array([0.005, 0.0, 0.002, 0.0, 0.05, 0.0]), "tcp")
        ep.advance()
        readings.append(ep.capabilities["wrist"].wrench())
    readings = np.array(readings[10:])
    noise = cell.config.force_sensor.noise
    assert np.abs(readings[:, :3].mean(axis=0)).max() < 0.02
    assert readings[:, :3].std() < 1.5 * noise[0]
    assert ep.task.contact_wrench_from_contacts().any() == False  # noqa: E712 - truly no contact


def test_zeroing_subtracts_the_present_reading_from_every_later_one():
    cell = load_cell("round_hole")  # with the sensor's noise: the tare is one noisy reading
    zeroed, plain = cell.episode(5), cell.episode(5)
    wrist = zeroed.capabilities["wrist"]
    _press_on_face(zeroed, 0.0)
    _press_on_face(plain, 0.0)
    tare = wrist.wrench()
    assert np.linalg.norm(tare[:3]) > 7.0
    wrist.zero()
    assert not wrist.wrench().any()
    for ep in (zeroed, plain):
        ep.capabilities["arm"].command_twist(np.array([0.0, 0.0, 0.02, 0, 0, 0]))  # lift off
        for _ in range(20):
            ep.advance()
    assert np.array_equal(wrist.wrench(), plain.capabilities["wrist"].wrench() - tare)
    assert np.linalg.norm(wrist.wrench()[:3] + tare[:3]) < 0.5  # off the face: minus the press


def test_the_arm_tracks_a_twist_and_holds(round_cell):
    ep = round_cell.episode(2)
    arm = ep.capabilities["arm"]
    start = arm.tcp_pose().position
    for _ in range(125):
        arm.command_twist(np.array([0.0, 0.01, 0.0, 0, 0, 0]))
        ep.advance()
    moved = arm.tcp_pose().position - start
    assert abs(moved[1] - 0.01) < 2e-4 and abs(moved[0]) < 1e-4
    assert abs(arm.tcp_twist()[1] - 0.01) < 1e-4
    arm.hold()
    for _ in range(25):
        ep.advance()
    stopped = arm.tcp_pose().position
    for _ in range(25):
        ep.advance()
    assert np.linalg.norm(arm.tcp_pose().position - stopped) < 1e-6
    assert np.linalg.norm(stopped - start - moved) < 1e-3  # stopped where it was, not back at the start


def test_the_cell_s_filter_runs_on_the_skills_side_on_every_fresh_sample():
    """A moving-mean cell's wrist hands over raw readings; the leaves' context holds the filter
    stage, stepped once a period, whose reading is the mean of the last samples."""
    cell = load_cell("round_hole", {"sensors.force_torque.filter": "moving_mean", "sensors.force_torque.window": 4})
    loop = EpisodeLoop(load_tree(LOGIC), cell, 0)
    raw, filtered = loop.episode.capabilities["wrist"], loop.ctx.capabilities["wrist"]
    assert isinstance(filtered, FilteredWrist) and raw.filtering == WrenchFilterSpec(
        "moving_mean", 4, (0.06, 0.0015), 0.3
    )
    samples = [raw.wrench()]
    for _ in range(6):
        loop.advance()
        samples.append(raw.wrench())
    assert np.allclose(filtered.wrench(), np.mean(samples[-4:], axis=0), rtol=1e-12, atol=1e-15)
    loop.stop()


def test_perception_error_bounded_and_larger_at_the_edge():
    config = load_cell_config("cranfield").perception
    rng = np.random.default_rng(0)

    def errors(x: float) -> np.ndarray:
        true = Pose(np.array([x, 0.0, 0.06]), np.array([1.0, 0, 0, 0]))
        return np.array([np.linalg.norm(perceive(config, true, rng).position - true.position) for _ in range(300)])

    centre, edge = errors(0.5), errors(0.74)
    assert edge.max() <= 0.005 + 1e-12
    assert edge.mean() > 2 * centre.mean()


def test_a_perception_bias_shifts_every_estimate_by_that_offset():
    config = load_cell_config("inclined_lock", {"sensors.perception.bias": ["1 mm", "-2 mm", "-12 mm"]}).perception
    true = Pose(np.array([0.45, 0.0, 0.15]), np.array([1.0, 0, 0, 0]))
    unbiased = load_cell_config("inclined_lock").perception
    for seed in range(5):
        shifted = perceive(config, true, np.random.default_rng(seed)).position
        plain = perceive(unbiased, true, np.random.default_rng(seed)).position
        assert shifted - plain == pytest.approx([0.001, -0.002, -0.012], abs=1e-12)
