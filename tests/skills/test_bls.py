"""002 sec. 3: the adjustment delta (eq. 1) and its start poses, the corrected samples of a
successful sequence (eq. 8), and the broad learning system (eq. 3-7) whose data-incremental
update (eq. 8-10) equals a fit from scratch on all the data, saved and loaded unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pegbt.core.pose import Pose, quat_from_tilt
from pegbt.skills.bls.adjustment import apply, corrected_samples, delta, start_pose
from pegbt.skills.bls.model import BLSShape, BroadLearningSystem

HOLE = Pose(np.array([0.5, 0.0, 0.1]), quat_from_tilt(0.05, 1.0))


def test_delta_is_eq_1():
    oa, alpha, ob = 0.004, math.radians(30.0), 0.02
    dx, dy, drx, dry = delta(oa, alpha, ob)
    assert (dx, dy) == pytest.approx((-oa * math.cos(alpha), -oa * math.sin(alpha)))
    assert drx == pytest.approx(-math.atan(dy / ob))
    assert dry == pytest.approx(-math.atan(-dx / ob))


@pytest.mark.parametrize("alpha", [0.0, 1.0, 2.5, 4.0, 5.9])
def test_the_start_pose_leans_on_b_and_delta_takes_it_upright_over_the_centre(alpha):
    oa, ob, height = 0.0045, 0.02, 0.008
    start = start_pose(HOLE, oa, alpha, ob, height)
    local = start.relative_to(HOLE)
    assert local.position == pytest.approx([oa * math.cos(alpha), oa * math.sin(alpha), height], abs=1e-12)
    b = np.array([0.0, 0.0, -ob])  # the peg axis passes through B
    lever = local.position - np.array([0.0, 0.0, height]) - b
    assert np.linalg.norm(np.cross(local.z_axis, lever)) < 1e-12
    done = apply(start, HOLE, delta(oa, alpha, ob)).relative_to(HOLE)
    assert done.position == pytest.approx([0.0, 0.0, height], abs=1e-12)
    # eq. 1 composes two turns about fixed axes, so a second-order residue remains (0.12 deg at 12.7 deg)
    assert math.degrees(math.acos(done.z_axis[2])) < 0.15


def test_corrected_samples_sum_the_moves_that_followed_each_contact():
    wrenches = [np.full(6, float(i)) for i in range(3)]
    actions = [np.array([1.0, 0, 0, 0]), np.array([0, 2.0, 0, 0]), np.array([0, 0, 3.0, 0])]
    x, y = corrected_samples(wrenches, actions)
    assert np.array_equal(x, np.array(wrenches))
    assert np.array_equal(y, [[1, 2, 3, 0], [0, 2, 3, 0], [0, 0, 3, 0]])
    assert corrected_samples([], [])[0].shape == (0, 6)
    with pytest.raises(ValueError, match="2 contacts but 1 actions"):
        corrected_samples(wrenches[:2], actions[:1])


def _data(rows: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(rows, 6)) * [3, 3, 10, 0.1, 0.1, 0.01]
    y = np.column_stack([np.sin(x[:, 3] * 10), x[:, 4] * 20, x[:, 0] * x[:, 1] / 9, np.tanh(x[:, 2] / 10)])
    return x, y


def test_enhancement_weights_are_orthogonal_and_the_fit_is_eq_6():
    x, y = _data(40, 0)
    model = BroadLearningSystem(6, 4, BLSShape(groups=4, features=5, enhancement=12, regularisation=0.01))
    w = model.enhancement_weights
    assert np.allclose(w.T @ w, np.eye(12))
    model.fit(x, y)
    a = model.nodes(x)
    assert a.shape == (40, 4 * 5 + 12)
    assert np.allclose(model.weights, np.linalg.solve(0.01 * np.eye(32) + a.T @ a, a.T @ y))
    assert np.allclose(model.normalise(x).mean(axis=0), 0.0) and np.allclose(model.normalise(x).std(axis=0), 1.0)


def test_the_incremental_update_equals_a_fit_from_scratch_on_the_union():
    x, y = _data(16, 1)
    more = [_data(n, 2 + n) for n in (1, 3, 7)]
    incremental = BroadLearningSystem(6, 4, seed=5)
    incremental.fit(x, y)
    for xa, ya in more:
        incremental.add_samples(xa, ya)
    union_x = np.vstack([x, *(xa for xa, _ in more)])
    union_y = np.vstack([y, *(ya for _, ya in more)])
    scratch = BroadLearningSystem(6, 4, seed=5)
    scratch.fit(x, y)  # the first fit's normalisation, which increments keep
    a = scratch.nodes(union_x)
    lam = scratch.shape.regularisation
    weights = np.linalg.solve(lam * np.eye(a.shape[1]) + a.T @ a, a.T @ union_y)
    assert np.allclose(incremental.weights, weights, atol=1e-9)
    probe, _ = _data(20, 99)
    assert np.allclose(incremental.predict(probe), scratch.nodes(probe) @ weights, atol=1e-9)
    assert incremental.samples == len(union_x)
    assert not np.allclose(incremental.predict(probe), scratch.predict(probe))  # the increments changed it


def test_save_and_load_keep_predictions_and_further_learning(tmp_path):
    x, y = _data(16, 3)
    model = BroadLearningSystem(6, 4, seed=2)
    model.fit(x, y)
    model.add_samples(*_data(4, 4))
    loaded = BroadLearningSystem.load(model.save(tmp_path / "m.npz"))
    probe, _ = _data(10, 5)
    assert np.allclose(loaded.predict(probe), model.predict(probe))
    extra = _data(3, 6)
    model.add_samples(*extra)
    loaded.add_samples(*extra)
    assert np.allclose(loaded.predict(probe), model.predict(probe), atol=1e-9)
    (tmp_path / "bad.npz").write_text("not a model")
    with pytest.raises(ValueError, match=r"bad\.npz: not a broad learning system file"):
        BroadLearningSystem.load(tmp_path / "bad.npz")
    with pytest.raises(RuntimeError, match="add_samples before fit"):
        BroadLearningSystem(6, 4).add_samples(x, y)
