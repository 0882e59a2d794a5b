"""The DMP core (003 eq. 3-7, 10-11, 15, 17), the wrench feedback law (eq. 8-9, 12-16) and the
demonstration file's loader, without a cell."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from pegbt.core.pose import Pose, quat_from_axis_angle
from pegbt.skills.controllers.wrench_feedback import WrenchFeedback
from pegbt.skills.dmp.cartesian import CartesianDMP, Displacement
from pegbt.skills.dmp.demonstration import COLUMNS, DemonstrationError, load_demonstration
from pegbt.skills.dmp.dmp import DMP, Phase, PhaseFunction, PhaseSampler

MODELS = Path(__file__).resolve().parents[2] / "skills" / "models"
ROUND = MODELS / "cranfield_round_demo.npz"


def _rest_to_rest(times: np.ndarray) -> np.ndarray:
    s = times / times[-1]
    bell = s**3 * (10 - 15 * s + 6 * s**2)
    return np.stack([0.1 * bell, 0.02 * np.sin(math.pi * s) ** 2, -0.05 * bell], axis=1)


def test_a_dmp_reproduces_its_demonstration_and_ends_at_the_goal() -> None:
    times = np.arange(0.0, 4.0, 0.008)
    path = _rest_to_rest(times)
    state = DMP.fit(times, path, kernels=40).rollout()
    rolled = np.array([path[0], *(state.step(0.008) for _ in times[1:])])
    assert np.abs(rolled - path).max() < 2e-4
    for _ in range(1000):  # well past the demonstration: the attractor is g (003 sec. 3.1)
        state.step(0.008)
    assert np.allclose(state.y, path[-1], atol=5e-5)


def test_phase_stopping_slows_the_phase_with_the_error() -> None:
    phase = Phase(tau=5.0)
    nominal = phase.rate(0.5)
    assert nominal == pytest.approx(-2.0 * 0.5 / 5.0)
    assert phase.rate(0.5, error=10.0, stopping_gain=0.5) == pytest.approx(nominal / 6.0)  # 003 eq. 15


def test_phase_stopping_as_the_papers_write_it_slows_the_phase_alone() -> None:
    """003 eq. 15 / 000 eq. 38 replace eq. 5 only: under a large error the phase waits while eq.
    3-4 go on (to g plus the frozen forcing term over alpha_z beta_z); pegbt's "time" option
    halts the whole movement with the phase."""
    times = np.arange(0.0, 2.0, 0.008)
    dmp = DMP.fit(times, _rest_to_rest(times), kernels=30)
    runs = {}
    for stopping in ("phase", "time"):
        state = dmp.rollout()
        for _ in range(50):
            state.step(0.008)
        x0, y0 = state.x, state.y.copy()
        for _ in range(200):
            state.step(0.008, error=1e4, stopping_gain=1.0, stopping=stopping)
        runs[stopping] = (x0 - state.x, np.linalg.norm(state.y - y0))
    assert runs["phase"][0] < 1e-3 and runs["time"][0] < 1e-3  # all but stopped (unslowed: 0.6)
    assert runs["phase"][1] > 0.005  # eq. 3-4 went on to the frozen forcing's equilibrium, ~1 cm away
    assert runs["time"][1] < 1e-4  # time-scaled: y stopped with x
    with pytest.raises(ValueError, match="phase stopping is one of phase, time"):
        dmp.rollout().step(0.008, stopping="both")  # type: ignore[arg-type]


def test_samples_are_taken_on_the_phase_grid_however_slow_the_phase() -> None:
    phase = Phase(tau=1.0)
    grid = phase.at(np.linspace(0.0, 1.0, 11))
    for stopping_gain in (0.0, 5.0):
        sampler, x = PhaseSampler(grid), 1.0
        while not sampler.complete:
            sampler.offer(x, np.array([x]))
            x += 0.001 * phase.rate(x, error=1.0, stopping_gain=stopping_gain)
        values = sampler.array()[:, 0]
        assert len(values) == 11 and np.all(np.abs(values - grid) < 0.003)


def test_a_phase_function_learns_a_wrench_profile() -> None:
    phase = Phase(tau=2.0, kernels=30)
    times = np.linspace(0.0, 2.0, 250)
    force = np.where((times > 0.8) & (times < 1.2), 6.0, 0.0)
    learnt = PhaseFunction.fit(phase, phase.at(times), force[:, None])
    assert learnt(float(phase.at(1.0)))[0] == pytest.approx(6.0, abs=0.8)
    assert abs(learnt(float(phase.at(0.2)))[0]) < 0.3


@pytest.mark.parametrize("orientation", ["components", "quaternion"])
def test_cartesian_dmps_keep_unit_quaternions_and_follow_the_orientation(orientation: str) -> None:
    times = np.arange(0.0, 3.0, 0.008)
    path = _rest_to_rest(times)
    quats = np.array([quat_from_axis_angle(np.array([1.0, 0.3, 0.0]), 0.3 * t / 3.0) for t in times])
    state = CartesianDMP.fit(times, path, quats, 40, orientation).rollout(Pose(path[0], quats[0]))
    poses = [state.step(0.008) for _ in times[1:]]
    norms = [np.linalg.norm(p.quaternion) for p in poses]
    assert np.allclose(norms, 1.0)
    alignment = np.abs(np.sum(np.array([p.quaternion for p in poses]) * quats[1:], axis=1))
    assert alignment.min() > math.cos(math.radians(0.5) / 2)  # within half a degree


def test_the_workpiece_displacement_moves_the_trajectory_with_the_part() -> None:
    demonstrated = Pose(np.array([0.5, 0.0, 0.06]), np.array([1.0, 0.0, 0.0, 0.0]))
    new = Pose(np.array([0.6, -0.05, 0.06]), quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), 0.3))
    above = Pose(demonstrated.transform_point(np.array([0.002, 0.0, 0.01])), demonstrated.quaternion)
    moved = Displacement.between(demonstrated, new).apply(above)  # 003 eq. 10-11
    assert np.allclose(moved.relative_to(new).position, [0.002, 0.0, 0.01])
    assert np.allclose(Displacement.between(demonstrated, new).inverse().apply(moved).position, above.position)


def test_the_feedback_moves_the_reference_away_from_a_harder_push() -> None:
    law = WrenchFeedback(np.full(3, 1e-3), np.full(3, 0.02))
    upright = np.array([1.0, 0.0, 0.0, 0.0])
    error = law.error(np.array([0, 0, 9.0, 0, 0, 0]), np.array([0, 0, 5.0, 0, 0, 0]), upright)  # eq. 12
    assert error.combined == pytest.approx(4.0)
    reference = law.reference(Pose(np.zeros(3), upright), error)  # eq. 8
    assert np.allclose(reference.position, [0, 0, 0.004])


def _write(path: Path, header: dict, samples: np.ndarray) -> Path:
    np.savez(path, header=np.array(json.dumps(header)), samples=samples)
    return path


def test_the_shipped_demonstration_loads() -> None:
    demo = load_demonstration(ROUND)
    assert demo.cell == "cranfield" and demo.rate == 125.0 and 4.0 < demo.duration < 8.0


def test_bad_demonstration_files_are_errors_naming_the_file(tmp_path: Path) -> None:
    with pytest.raises(DemonstrationError, match=r"nope\.npz: no such demonstration file"):
        load_demonstration(tmp_path / "nope.npz")
    good = np.load(ROUND, allow_pickle=False)
    header, samples = json.loads(str(good["header"])), good["samples"]
    wrong = {**header, "columns": [c for c in COLUMNS if c != "fz"] + ["force_z"]}
    with pytest.raises(DemonstrationError, match=r"columns\.npz: missing columns fz"):
        load_demonstration(_write(tmp_path / "columns.npz", wrong, samples))
    scaled = samples.copy()
    scaled[40, 4:8] *= 1.2
    with pytest.raises(DemonstrationError, match=r"quaternion\.npz: quaternion of sample 40 .* norm 1\.2000, not 1"):
        load_demonstration(_write(tmp_path / "quaternion.npz", header, scaled))
    (tmp_path / "text.npz").write_text("not an archive")
    with pytest.raises(DemonstrationError, match=r"text\.npz: not an \.npz archive"):
        load_demonstration(tmp_path / "text.npz")
