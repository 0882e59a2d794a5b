"""The perturbation patterns of 001 against their equations (eq. 16-26), without a robot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pegbt.skills.controllers.perturbation_patterns import SinePerturbation, push, rub, spiral, wiggle

TIMES = np.linspace(0.0, 3.0, 37)


def test_general_form_is_a_sine_per_component_plus_offset() -> None:  # eq. 17-18
    a, b, c, d = np.arange(6.0), np.arange(6.0) + 1, np.full(6, 0.3), -np.arange(6.0)
    pattern = SinePerturbation(a, b, c, d)
    for t in TIMES:
        expected = [a[i] * math.sin(b[i] * t + c[i]) + d[i] for i in range(6)]
        np.testing.assert_allclose(pattern.wrench(t), expected)


def test_push_is_a_constant_force_into_the_hole() -> None:  # eq. 19
    for t in TIMES:
        np.testing.assert_array_equal(push(8.0).wrench(t), [0, 0, -8.0, 0, 0, 0])


def test_rub_is_a_sine_torque_about_the_peg_axis() -> None:  # eq. 20
    for t in TIMES:
        np.testing.assert_allclose(rub(0.2, 5.0).wrench(t), [0, 0, 0, 0, 0, 0.2 * math.sin(5.0 * t)], atol=1e-15)


def test_wiggle_turns_a_tilt_torque_round_the_axis() -> None:  # eq. 21
    for t in TIMES:
        w = wiggle(0.3, 4.0).wrench(t)
        np.testing.assert_allclose(w, [0, 0, 0, 0.3 * math.sin(4 * t), 0.3 * math.sin(4 * t + math.pi / 2), 0])
        assert math.hypot(w[3], w[4]) == pytest.approx(0.3)  # constant magnitude, turning direction


def test_spiral_force_has_the_time_varying_amplitude_of_eq_22() -> None:
    alpha, beta, v = 1.5, 3.0, 2.0
    for t in TIMES:
        f = alpha * math.sin(v * t) + beta
        expected = [f * math.sin(v * t), f * math.sin(v * t + math.pi / 2), 0, 0, 0, 0]
        np.testing.assert_allclose(spiral(alpha, beta, v).wrench(t), expected, atol=1e-12)


def test_spiral_with_a_slower_amplitude_sweeps_the_radius_between_its_bounds() -> None:
    pattern = spiral(1.0, 3.0, 6.0, v_amplitude=0.5)
    radii = [math.hypot(*pattern.wrench(t)[:2]) for t in np.linspace(0, 4 * math.pi / 0.5, 2000)]
    assert min(radii) == pytest.approx(2.0, abs=0.01)
    assert max(radii) == pytest.approx(4.0, abs=0.01)


def test_stages_are_sums_of_patterns() -> None:  # eq. 23-26
    search = push(10.0) + spiral(1.0, 3.0, 6.0)
    align = push(10.0) + wiggle(0.3, 4.0) + rub(0.2, 5.0)
    assert len(align.terms) == 3  # sums flatten
    for t in TIMES:
        np.testing.assert_allclose(search.wrench(t), push(10.0).wrench(t) + spiral(1.0, 3.0, 6.0).wrench(t))
        np.testing.assert_allclose(
            align.wrench(t), push(10.0).wrench(t) + wiggle(0.3, 4.0).wrench(t) + rub(0.2, 5.0).wrench(t)
        )


def test_a_coefficient_must_be_a_six_vector() -> None:
    with pytest.raises(ValueError, match="needs 6 components"):
        SinePerturbation(a=[1.0, 2.0])
