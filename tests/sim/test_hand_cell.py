"""The hand cell's parts: its file's checks, the `hand` capability's kinematics and gravity
torques against MuJoCo itself, and the grasp frame turning with an in-hand rotation without the
arm moving."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from pegbt.core.diagnostics import InputError
from pegbt.sim import cell_capabilities, load_cell
from pegbt.sim.cellfile import CELLS_DIR, load_cell_config
from pegbt.sim.wrist_range import turn_about_axis


@pytest.fixture(scope="module")
def cell():
    return load_cell("keyhole_hand")


def test_a_hand_section_gives_the_hand_capability() -> None:
    assert "hand" in cell_capabilities(load_cell_config("keyhole_hand"))
    assert "hand" not in cell_capabilities(load_cell_config("keyhole"))


HAND, DUAL = "keyhole_hand", "keyhole_dual_arm"


@pytest.mark.parametrize(
    ("cell_name", "override", "message"),
    [
        (HAND, {"peg.grasp": "65 mm"}, "grasp 65 mm puts the palm into the peg: a hand needs 72 mm or more"),
        (
            HAND,
            {"random.peg_tilt": ["0 deg", "5 deg"]},
            "a hand cell's peg stands upright on the table: peg_tilt must be 0",
        ),
        (HAND, {"peg.compliance.kind": "sleeve"}, "a sleeved peg in a hand"),
        (
            HAND,
            {"embodiment.kind": "dual_ur5e"},
            "a hand on a dual-arm cell is embodiment dual_arm_hands, not dual_ur5e",
        ),
        (
            DUAL,
            {"hand.kind": "none", "peg.grasp": "50 mm"},
            "embodiment dual_arm_hands needs a hand: hand.kind four_finger",
        ),
        (
            DUAL,
            {"embodiment.kind": "dual_ur5e"},
            "a hand on a dual-arm cell is embodiment dual_arm_hands, not dual_ur5e",
        ),
        (DUAL, {"fixture.handle.size": "0 mm"}, "holder_grip hand: the part needs a handle for the hand"),
        (DUAL, {"fixture.handle.length": "30 mm"}, "a 30 mm handle is too short for the fingers: 40.5 mm or more"),
    ],
)
def test_hand_cell_files_are_checked(cell_name, override, message) -> None:
    with pytest.raises(InputError) as info:
        load_cell_config(CELLS_DIR / f"{cell_name}.yaml", override)
    assert any(message in d.message for d in info.value.diagnostics), info.value.diagnostics


def test_the_hand_knows_its_joints_coulomb_friction_as_the_model_has_it(cell) -> None:
    """tau_f of 001 eq. 12-15 compensates the joints' friction: the hand reads it from the model,
    fractional values and all (an integer array of ids once truncated it to zero)."""
    ep = cell.episode(0)
    hand, ids = ep.capabilities["hand"], ep._ids.hand
    assert np.array_equal(hand.joint_friction, ep.model.dof_frictionloss[ids.dofs])
    assert np.all(hand.joint_friction > 0.0)


def test_fingertip_jacobians_match_finite_differences(cell) -> None:
    ep = cell.episode(0)
    hand = ep.capabilities["hand"]
    ids = ep._ids.hand
    jac = hand.fingertip_jacobians()
    tips = hand.fingertip_positions()
    step = 1e-6
    for joint in (0, 5, 10, 15):  # an abduction and flexions on different fingers
        ep.data.qpos[ids.qpos[joint]] += step
        mujoco.mj_kinematics(ep.model, ep.data)
        moved = hand.fingertip_positions()
        ep.data.qpos[ids.qpos[joint]] -= step
        mujoco.mj_kinematics(ep.model, ep.data)
        finger, column = divmod(joint, 4)
        assert np.allclose((moved[finger] - tips[finger]) / step, jac[finger][:, column], atol=1e-5)
        others = np.delete(np.arange(4), finger)
        assert np.allclose(moved[others], tips[others])  # a finger's joint moves its own tip only


def test_gravity_torques_hold_the_fingers_still(cell, tmp_path, monkeypatch) -> None:
    """With only tau_g commanded, the open fingers stay where they are; without it they sag."""
    monkeypatch.chdir(tmp_path)

    def sag(compensate: bool) -> float:
        ep = cell.episode(0)
        hand = ep.capabilities["hand"]
        start = hand.fingertip_positions()
        for _ in range(40):  # 0.32 s
            hand.command_joint_torques(hand.gravity_torques() if compensate else np.zeros(16))
            ep.advance()
        return float(np.linalg.norm(hand.fingertip_positions() - start, axis=1).max())

    held, free = sag(True), sag(False)
    assert held < 0.2e-3
    assert free > 5 * held


def _arm_joints(episode) -> np.ndarray:
    """The qpos addresses of what carries the hand: the floating end effector's slides and ball,
    or a UR5e's six joints."""
    arm = episode._ids.arm
    return np.arange(arm.ee_qpos, arm.ee_qpos + 7) if hasattr(arm, "ee_qpos") else np.asarray(arm.qpos)


@pytest.mark.parametrize("kind", ["floating", "ur5e"])
def test_an_in_hand_turn_turns_the_grasp_frame_and_not_the_arm(kind, tmp_path, monkeypatch) -> None:
    """The same episode with and without a reported 40 deg turn: the tcp reads the turn, and every
    joint of what carries the hand (end effector or arm) stays where the untouched twin has it."""
    monkeypatch.chdir(tmp_path)
    cell = load_cell("keyhole_hand", {"embodiment.kind": kind})
    turned, twin = cell.episode(3), cell.episode(3)
    start = turned.capabilities["arm"].tcp_pose()
    turned.capabilities["arm"].turn_tool(math.radians(40.0))
    for ep in (turned, twin):
        ep.capabilities["arm"].hold()
        for _ in range(25):
            ep.advance()
    after = turned.capabilities["arm"].tcp_pose()
    assert math.isclose(turn_about_axis(start.quaternion, after.quaternion), math.radians(40.0), abs_tol=1e-3)
    assert np.allclose(after.position, twin.capabilities["arm"].tcp_pose().position, atol=1e-6)
    joints = _arm_joints(turned)
    assert np.allclose(turned.data.qpos[joints], twin.data.qpos[joints], atol=1e-6)
