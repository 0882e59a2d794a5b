"""The wrist readings' filter stage (skills side): each filter reduces noise, and the stage takes
every fresh sample once and tares its own output."""

from __future__ import annotations

import numpy as np

from pegbt.core.filtering import WrenchFilterSpec
from pegbt.skills.filters import FilteredWrist, WrenchFilter


def test_filters_reduce_noise() -> None:
    rng = np.random.default_rng(0)
    raw = 0.06 * rng.standard_normal((400, 6))
    for kind in ("moving_mean", "kalman"):
        filt = WrenchFilter(WrenchFilterSpec(kind, 8, (0.06, 0.0015), 0.3))
        out = np.array([filt(x) for x in raw])[50:]
        assert out.std() < 0.6 * raw.std(), kind


class _Sensor:
    filtering = None

    def __init__(self) -> None:
        self.sampled_at, self.reading = 0.0, np.ones(6)

    def wrench(self) -> np.ndarray:
        return self.reading

    def zero(self) -> None:
        raise AssertionError("the stage tares its own output")


def test_the_stage_filters_a_held_sample_once_and_tares_its_output() -> None:
    sensor = _Sensor()
    stage = FilteredWrist(sensor, WrenchFilterSpec("moving_mean", 2, (0.06, 0.0015), 0.3))
    sensor.reading = 3 * np.ones(6)
    stage.step()  # no fresh sample: the reading is the one already taken
    assert np.array_equal(stage.wrench(), np.ones(6))
    sensor.sampled_at = 0.008
    stage.step()
    assert np.array_equal(stage.wrench(), 2 * np.ones(6))
    stage.zero()
    assert np.array_equal(stage.wrench(), np.zeros(6))
