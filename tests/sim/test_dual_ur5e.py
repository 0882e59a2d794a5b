"""The dual-UR5e embodiment: a second arm holds the fixture in a grasp under 001 eq. 15's
medium-gain position control, in place of the compliant mount's springs; what pushes the part
pushes that arm, and perception follows the part."""

from __future__ import annotations

import numpy as np
import pytest

from pegbt.core.diagnostics import InputError
from pegbt.sim import load_cell
from pegbt.sim.cellfile import load_cell_config

DUAL = {"embodiment.kind": "dual_ur5e"}


def _displacement_under(cell, force: np.ndarray, seconds: float = 2.0) -> np.ndarray:
    ep = cell.episode(0)
    assert ep.physics.fault is None
    start = ep.task.true_hole_pose().position
    ep.data.xfrc_applied[ep._ids.fixture, :3] = force  # a steady push on the held part
    while ep.clock.time < seconds:
        ep.capabilities["arm"].hold()
        ep.advance()
    assert ep.task.should_terminate_episode() is None
    return ep.task.true_hole_pose().position - start


@pytest.mark.parametrize("gain", [500.0, 1000.0])
def test_the_holder_yields_as_its_position_gain_says(gain):
    """001 eq. 15: tau = J^T k_p dp + tau_g, so a steady 5 N on the part moves it 5 N / k_p."""
    cell = load_cell("keyhole", {**DUAL, "embodiment.holder_stiffness": f"{gain} N/m"})
    moved = _displacement_under(cell, np.array([0.0, 5.0, 0.0]))
    assert moved[1] == pytest.approx(5.0 / gain, rel=0.05)
    assert abs(moved[0]) < 2e-4 and abs(moved[2]) < 2e-4


def test_the_holder_keeps_the_part_still_without_a_push():
    moved = _displacement_under(load_cell("keyhole", DUAL), np.zeros(3), seconds=1.0)
    assert np.linalg.norm(moved) < 2e-5


def test_perception_follows_the_held_part():
    ep = load_cell("keyhole", DUAL).episode(0)
    perception = ep.capabilities["perception"]
    before, true_before = perception.perceived_hole_pose().position, ep.task.true_hole_pose().position
    ep.data.xfrc_applied[ep._ids.fixture, :3] = [3.0, 0.0, 0.0]
    for _ in range(250):
        ep.capabilities["arm"].hold()
        ep.advance()
    moved_true = ep.task.true_hole_pose().position - true_before
    moved_perceived = perception.perceived_hole_pose().position - before
    assert moved_true[0] > 2e-3
    np.testing.assert_allclose(moved_perceived, moved_true, atol=2e-4)


def test_the_holder_gain_stays_in_the_papers_range(tmp_path):
    path = tmp_path / "cell.yaml"
    path.write_text(
        "pegcell: 1\nname: t\nfixture:\n  kind: round_hole\n  hole: {size: '25.3 mm', depth: '40 mm'}\n"
        "peg: {size: '25 mm'}\nsuccess: {depth: '38 mm'}\n"
        "embodiment: {kind: dual_ur5e, holder_stiffness: '2000 N/m'}\n"
    )
    with pytest.raises(InputError) as info:
        load_cell_config(path)
    (message,) = [str(d) for d in info.value.diagnostics]
    assert message.startswith(f"{path}:8:") and "holder_stiffness" in message
