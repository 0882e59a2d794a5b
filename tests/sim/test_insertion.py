"""Acceptance with real physics: the 25.0 mm peg goes fully into the 25.3 mm hole without the
walls giving way, a straight insertion works on every shipped cell, and a hole's chamfer guides
in a peg that a plain push would leave on the top face."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pegbt.core.pose import Pose
from pegbt.core.verdict import Verdict
from pegbt.sim import load_cell
from pegbt.sim.cellfile import cell_names, load_cell_config
from tests.sim.conftest import QUIET, compliant_push, straight_insert


def test_vertical_push_with_spiral_inserts_fully_with_stiff_walls():
    cell = load_cell(
        "round_hole",
        {
            "random.peg_offset": ["0.5 mm", "0.5 mm"],
            "random.peg_tilt": ["2 deg", "2 deg"],
            "random.peg_height": ["1 mm", "1 mm"],
            "random.hole_shift": [0, 0],
        },
    )
    ep = cell.episode(7)
    ep.physics.monitor_substeps = True  # see every physics step's deepest contact, not only each period's
    arm, task, hole = ep.capabilities["arm"], ep.task, ep.task.true_hole_pose()
    assert math.isclose(np.linalg.norm(arm.tcp_pose().relative_to(hole).position[:2]), 0.0005, rel_tol=1e-6)
    compliance = np.array([300.0, 300.0, 0.0, 1.0, 1.0, 1.0])
    damping = np.array([40.0, 40.0, 250.0, 0.05, 0.05, 0.05])  # lands on the bottom at 40 mm/s
    steady = []
    while ep.clock.time < 3.0:
        t = ep.clock.time
        radius, angle = min(3e-4 * t, 1e-3), 3 * math.pi * t  # a small spiral (001 eq. 22)
        target = Pose(
            hole.transform_point(np.array([radius * math.cos(angle), radius * math.sin(angle), 0.0])), hole.quaternion
        )
        arm.command_wrench(np.array([0, 0, -10.0, 0, 0, 0]), target, compliance, damping, "world")
        ep.advance()
        assert task.should_terminate_episode() is None
        if t > 2.0:
            steady.append(ep.physics.penetration())
    depth = ep.config.target_hole.depth
    assert task.insertion_depth() > depth - 1e-4  # on the bottom of the 40 mm bore
    assert task.inserted()
    assert max(steady) < 0.05e-3
    assert ep.physics.max_penetration < 0.1e-3


@pytest.mark.parametrize(
    ("name", "overrides"),
    [(name, {}) for name in cell_names() if load_cell_config(name).hand is None]  # a hand must grasp first
    + [("inclined_lock", {"fixture.tilt": "35 deg", "random.hole_tilt": [0, 0], "fixture.tilt_direction": "60 deg"})],
)
def test_straight_insertion_along_true_axis(name, overrides):
    ep = load_cell(name, overrides).episode(3)
    assert straight_insert(ep), f"{name}: {ep.task.judge('SUCCESS').reason}, {ep.task.should_terminate_episode()}"
    assert ep.task.judge("SUCCESS") == Verdict(True)
    assert ep.task.metrics()["depth"] >= ep.config.success.depth


@pytest.mark.parametrize(("chamfer", "goes_in"), [("1 mm", True), ("0 mm", False)])
def test_hole_chamfer_guides_an_offset_peg_in(chamfer, goes_in):
    """1.2 mm off the axis is beyond the 0.15 mm radial clearance plus the peg's 0.5 mm chamfer,
    so the peg's flat tip lands on the rim, but within reach of a 1 mm hole chamfer (0.15 + 0.5
    + 1 mm): a plain compliant push, aimed where the peg already is, goes in only with it."""
    start = {
        "random.peg_offset": ["1.2 mm", "1.2 mm"],
        "random.peg_tilt": [0, 0],
        "random.peg_height": ["1 mm", "1 mm"],
    }
    cell = load_cell("round_hole", {**QUIET, **start, "random.hole_shift": [0, 0], "fixture.hole.chamfer": chamfer})
    ep = cell.episode(0)
    ep.physics.monitor_substeps = True
    arm, task, hole = ep.capabilities["arm"], ep.task, ep.task.true_hole_pose()
    beside = arm.tcp_pose().relative_to(hole).position * [1.0, 1.0, 0.0]
    target = Pose(hole.transform_point(beside), hole.quaternion)
    while ep.clock.time < 2.0 and not task.inserted():
        compliant_push(ep, target, 10.0)
        ep.advance()
        assert task.should_terminate_episode() is None
    assert task.inserted() == goes_in
    if not goes_in:  # still on the top face, where it landed
        assert task.insertion_depth() < 0.5e-3
        assert np.linalg.norm(arm.tcp_pose().relative_to(hole).position[:2]) > 1.1e-3
    assert ep.physics.max_penetration < 0.1e-3
