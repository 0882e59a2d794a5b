"""000's low-stiffness peg: a silicone sleeve modelled as a soft contact layer (`peg.compliance`),
measured by pressing it on the plate, with the penetration check still meaning something."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pegbt.core.pose import Pose, quat_from_tilt, quat_mul
from pegbt.sim import load_cell
from pegbt.sim.cellfile import load_cell_config


def _press(cell_name: str, force: float, tilt_deg: float = 30.0, periods: int = 200) -> tuple[float, object]:
    """Press the tilted peg's rim on the plate beside the hole with `force`; the contact's
    depth (m) once it has settled, and the episode."""
    episode = load_cell(cell_name).episode(0)
    hole = episode.task.true_hole_pose()
    tilt = math.radians(tilt_deg)
    above = hole.transform_point(np.array([0.028, 0.0, 0.0125 * math.sin(tilt) + 0.0003]))
    episode.set_tcp_pose(Pose(above, quat_mul(hole.quaternion, quat_from_tilt(tilt, 0.0))))
    arm = episode.capabilities["arm"]
    push = np.array([0.0, 0.0, -force, 0.0, 0.0, 0.0])
    free = np.array([0.0, 0.0, 0.0, 50.0, 50.0, 50.0])
    for _ in range(periods):
        arm.command_wrench(push, arm.tcp_pose(), free, np.array([50.0, 50.0, 50.0, 1.0, 1.0, 1.0]), "world")
        episode.advance()
    data = episode.data
    return -float(data.contact.dist[: data.ncon].min()), episode


@pytest.mark.parametrize("force", [5.0, 10.0])
def test_the_sleeves_measured_stiffness_is_within_its_declared_range(force: float) -> None:
    low, high = load_cell_config("round_hole_soft").peg.compliance.stiffness
    depth, episode = _press("round_hole_soft", force)
    assert episode.physics.fault is None
    assert low <= force / depth <= high
    rigid, _ = _press("round_hole", force)
    assert force / rigid > 50 * high  # the aluminium peg: two orders stiffer


def test_pressing_through_the_sleeve_into_the_core_is_a_fault(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT to the cwd
    config = load_cell_config("round_hole_soft")
    _, episode = _press("round_hole_soft", 150.0, periods=120)
    limit = config.physics.penetration_limit + config.peg.compliance.thickness
    assert episode.physics.penetration_limit == pytest.approx(limit)
    assert episode.physics.fault is not None and episode.physics.fault.startswith("physics: penetration")
    rigid = load_cell("round_hole").episode(0).physics  # a rigid peg keeps the cell's own bound
    assert rigid.penetration_limit == pytest.approx(load_cell_config("round_hole").physics.penetration_limit)


def test_a_sleeve_needs_a_core_and_an_ordered_stiffness() -> None:
    from pegbt.core.diagnostics import InputError

    with pytest.raises(InputError, match="leaves the peg no core"):
        load_cell_config("round_hole_soft", {"peg.compliance.thickness": "13 mm"})
    with pytest.raises(InputError, match=r"\[20000, 10000\] N/m is not an ordered range"):
        load_cell_config("round_hole_soft", {"peg.compliance.stiffness": ["20 kN/m", "10 kN/m"]})
