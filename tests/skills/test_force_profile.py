"""000's force/torque profile (eq. 27-29) and its generalisation by weighted RBF networks
(eq. 30-33), without a cell."""

from __future__ import annotations

import math

import numpy as np

from pegbt.core.pose import quat_from_tilt
from pegbt.skills.force_profile import (
    LocallyWeightedProfile,
    ProfileDemonstration,
    ProfileModel,
    RBFNetwork,
    cartesian_force,
    concise,
    similarity,
)

S = np.exp(-2.0 * np.linspace(0.0, 1.0, 120))  # a demonstration's phase grid


def _demonstration(tilt: float, lean: float, noise: float, rng: np.random.Generator) -> ProfileDemonstration:
    """A profile whose shape depends on the task (the start tilt): a push that grows with it."""
    fz = 10 * tilt * np.sin(math.pi * S) + noise * rng.standard_normal(len(S))
    fp = 3 * tilt * S
    values = np.stack([fz, fp, np.full_like(S, 0.3), 0.2 * tilt * S**2], axis=1)
    return ProfileDemonstration(S, values, np.array([lean, tilt]))


def test_the_concise_form_goes_back_to_the_cartesian_force() -> None:
    orientation = quat_from_tilt(math.radians(35), 0.6)  # tcp in the hole frame
    for wrench in ([1.0, -2.0, 5.0, 0.1, 0.2, 0.0], [-3.0, 0.5, 2.0, 0.0, -0.3, 0.0]):
        w = np.array(wrench)
        fz, fp, angle, tp = concise(w, orientation)
        assert math.isclose(fz, w[2]) and math.isclose(fp, math.hypot(w[0], w[1]))
        assert 0.0 <= angle <= math.pi and math.isclose(tp, math.hypot(w[3], w[4]))
        assert np.allclose(cartesian_force(np.array([fz, fp, angle, tp]), orientation, w), w[:3])


def test_a_network_grows_until_its_error_goal() -> None:
    rng = np.random.default_rng(0)
    demo = _demonstration(0.6, 0.5, 0.0, rng)
    coarse = RBFNetwork.fit(demo.s, demo.values, goal=0.05)
    fine = RBFNetwork.fit(demo.s, demo.values, goal=0.001)
    assert len(coarse.centres) < len(fine.centres)
    assert fine.mse(demo.s, demo.values) <= 0.001 < coarse.mse(demo.s, demo.values) <= 0.05


def test_the_weighting_prefers_the_nearest_demonstration() -> None:
    rng = np.random.default_rng(1)
    demos = [_demonstration(t, lean, 0.3, rng) for t, lean in [(0.52, 0.2), (0.58, 1.0), (0.64, 0.5), (0.70, 1.3)]]
    model = ProfileModel.fit(demos, mu=0.7)
    for k, demo in enumerate(demos):
        weights = model.weights(demo.task)
        assert int(np.argmax(weights)) == k
        assert math.isclose(float(weights.sum()), 1.0)
        assert int(np.argmax(similarity(demo.task, model.tasks))) == k
    # a task between two demonstrations is predicted between their profiles
    between = model.predict(S, model.weights(np.array([0.7, 0.61])))
    assert demos[0].values[:, 1].mean() < between[:, 1].mean() < demos[3].values[:, 1].mean()


def test_the_lwr_baseline_follows_the_task() -> None:
    rng = np.random.default_rng(2)
    demos = tuple(_demonstration(t, 0.5, 0.1, rng) for t in np.linspace(0.5, 0.7, 9))
    low, high = (LocallyWeightedProfile(demos).predict(S, np.array([0.5, t])) for t in (0.5, 0.7))
    assert low[:, 1].mean() < high[:, 1].mean()
