"""The UR5e embodiment: the CartesianArm protocol over a jointed, torque-controlled arm whose
torques are recomputed every physics step, its kinematics, and the limits that end an episode
with a reason (a joint, a singularity, the reach)."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from pegbt.core.diagnostics import InputError
from pegbt.core.pose import Pose, orientation_error
from pegbt.sim import arm_limits, load_cell, ur5e
from pegbt.sim.cellfile import load_cell_config
from pegbt.skills.capabilities import CartesianArm
from tests.sim.conftest import QUIET

ARM = {"embodiment.kind": "ur5e", **QUIET}


@pytest.fixture(scope="module")
def cell():
    return load_cell("round_hole", ARM)


def test_the_dh_chain_puts_the_flange_where_the_ur5e_kinematics_say():
    """At zero joint angles a UR5e's flange is at (a2 + a3, -(d4 + d6), d1 - d5) from its base
    (the closed form of the standard DH product), pointing along -y."""
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    handles = ur5e.add_ur5e(spec, "t_", np.array([0.1, 0.2, 0.3]), 0.0)
    site = handles.flange.add_site(name="t_flange_site")
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    a, d = ur5e.A, ur5e.D
    expected = np.array([0.1 + a[1] + a[2], 0.2 - (d[3] + d[5]), 0.3 + d[0] - d[4]])
    np.testing.assert_allclose(data.site_xpos[site.id], expected, atol=1e-9)
    np.testing.assert_allclose(data.site_xmat[site.id].reshape(3, 3)[:, 2], [0.0, -1.0, 0.0], atol=1e-9)
    assert model.body_subtreemass[handles.base.id] == pytest.approx(sum(ur5e.MASS) + model.body_mass[handles.base.id])


def test_episode_starts_at_the_drawn_pose_through_ik(cell):
    floating = load_cell("round_hole", QUIET)
    for seed in (0, 1, 2):
        arm, reference = cell.episode(seed).capabilities["arm"], floating.episode(seed).capabilities["arm"]
        assert isinstance(arm, CartesianArm)
        start, drawn = arm.tcp_pose(), reference.tcp_pose()
        assert np.linalg.norm(start.position - drawn.position) < 1e-6
        assert np.linalg.norm(orientation_error(start.quaternion, drawn.quaternion)) < 1e-5


def test_torques_are_recomputed_every_physics_step(cell):
    ep = cell.episode(0)
    driver, steps = ep._driver, []
    own = driver.before_step

    def counted() -> None:
        own()
        steps.append((ep.data.time, ep.data.ctrl.copy()))

    driver.before_step = counted
    ep.capabilities["arm"].command_twist(np.array([0.0, 0.0, 0.02, 0.0, 0.0, 0.0]))
    ep.advance()
    assert [t for t, _ in steps] == pytest.approx([k * 0.001 for k in range(8)])
    assert len({tuple(np.round(c, 9)) for _, c in steps}) == 8  # each step's torques its own


def test_holds_still_under_gravity_and_tracks_a_twist(cell):
    ep = cell.episode(0)
    arm = ep.capabilities["arm"]
    start = arm.tcp_pose()
    for _ in range(125):  # 1 s
        arm.hold()
        ep.advance()
    assert np.linalg.norm(arm.tcp_pose().position - start.position) < 1e-4
    for _ in range(250):  # 2 s up at 10 mm/s and turning about the peg axis at 0.1 rad/s
        arm.command_twist(np.array([0.0, 0.0, 0.01, 0.0, 0.0, 0.1]), "tcp")
        ep.advance()
    moved = arm.tcp_pose().relative_to(start)
    assert moved.position[2] == pytest.approx(0.02, abs=5e-4)
    assert np.linalg.norm(moved.position[:2]) < 5e-4
    turn = orientation_error(moved.quaternion, np.array([1.0, 0.0, 0.0, 0.0]))
    assert turn[2] == pytest.approx(0.2, abs=0.01)
    assert ep.physics.fault is None


def test_a_wrench_command_pushes_against_its_damping(cell):
    """Free along z (no stiffness), 5 N up against 250 N s/m: the tcp settles at 20 mm/s."""
    ep = cell.episode(1)
    arm = ep.capabilities["arm"]
    stiffness = np.array([2000.0, 2000.0, 0.0, 50.0, 50.0, 50.0])
    damping = np.array([200.0, 200.0, 250.0, 2.0, 2.0, 2.0])
    target = arm.tcp_pose()
    for _ in range(100):
        arm.command_wrench(np.array([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]), target, stiffness, damping)
        ep.advance()
    assert arm.tcp_twist()[2] == pytest.approx(0.02, rel=0.05)


def _run_until_fault(ep, twist: np.ndarray, frame: str = "world", seconds: float = 6.0) -> str | None:
    arm = ep.capabilities["arm"]
    while ep.clock.time < seconds and ep.task.should_terminate_episode() is None:
        arm.command_twist(twist, frame)
        ep.advance()
    return ep.task.should_terminate_episode()


def test_a_target_beyond_the_reach_ends_the_episode_naming_the_limit(cell):
    reason = _run_until_fault(cell.episode(0), np.array([0.3, 0.0, 0.0, 0.0, 0.0, 0.0]))
    assert reason is not None and reason.startswith("arm: ")
    assert "reach limit" in reason or "elbow singularity" in reason


def test_turning_past_a_joint_range_ends_the_episode_naming_the_joint(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cell = load_cell("round_hole", {**ARM, "embodiment.wrist_range": "1000 deg"})
    reason = _run_until_fault(cell.episode(0), np.array([0.0, 0.0, 0.0, 0.0, 0.0, 2.0]), "tcp", seconds=8.0)
    assert reason is not None and reason.startswith("arm: joint wrist_3 at its ")


def test_a_start_pose_out_of_reach_ends_the_episode_at_once(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ep = load_cell("round_hole", {**ARM, "fixture.position": ["1.4 m", "0 m", "0.1 m"]}).episode(0)
    ep.advance()
    assert ep.task.should_terminate_episode().startswith("arm: reach limit: no joint solution for the start pose")


def test_singularity_names_the_wrist(cell):
    ep = cell.episode(0)
    q = np.array(ur5e.HOME)
    q[4] = 0.0  # wrist_2 at zero: wrist_1 and wrist_3 aligned
    ep.data.qpos[ep._ids.arm.qpos] = q
    mujoco.mj_forward(ep.model, ep.data)
    jacp, jacr = np.zeros((3, ep.model.nv)), np.zeros((3, ep.model.nv))
    mujoco.mj_jacSite(ep.model, ep.data, jacp, jacr, ep._ids.tcp)
    jac = np.vstack([jacp, jacr])[:, ep._ids.arm.dofs]
    reason = arm_limits.singularity(jac, q, 1e-3)
    assert reason is not None and reason.startswith("arm: wrist singularity (joint wrist_2")
    assert arm_limits.singularity(jac, np.array(ur5e.HOME), 0.0) is None


def test_joint_limit_names_the_joint_and_its_end():
    low, high = np.full(6, -math.pi), np.full(6, math.pi)
    q = np.zeros(6)
    assert arm_limits.joint_limit(q, low, high, ur5e.JOINTS) is None
    q[2] = math.pi - 1e-3
    assert arm_limits.joint_limit(q, low, high, ur5e.JOINTS).startswith("arm: joint elbow at its upper limit")


def test_a_jointed_arm_refuses_rk4_at_the_value(tmp_path):
    shipped = Path(load_cell_config("round_hole").source).read_text()
    path = tmp_path / "cell.yaml"
    path.write_text(shipped + "embodiment: {kind: ur5e}\nphysics: {integrator: rk4}\n")
    with pytest.raises(InputError) as info:
        load_cell_config(path)
    (message,) = [str(d) for d in info.value.diagnostics]
    line = shipped.count("\n") + 2
    assert message == f"{path}:{line}:23: embodiment ur5e computes torques every step: not with the rk4 integrator"


def test_pose_is_unchanged_by_a_placement_at_rest(cell):
    ep = cell.episode(2)
    target = Pose(np.array([0.45, 0.05, 0.2]), np.array([1.0, 0.0, 0.0, 0.0]))
    ep.set_tcp_pose(target)
    assert np.linalg.norm(ep.capabilities["arm"].tcp_pose().position - target.position) < 1e-6
    ep.advance()
    assert np.linalg.norm(ep.capabilities["arm"].tcp_pose().position - target.position) < 2e-4
