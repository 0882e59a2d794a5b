"""The wrist readings' filter stage (issue 27, sec. 5): a real cell hands the leaves raw
readings, so the filter is the skills', applied to whatever `WristSensor` a cell provides. A cell
declares it (`core.filtering.WrenchFilterSpec`, the cell file's `sensors.force_torque.filter`);
the runner puts a `FilteredWrist` in the leaves' context and steps it once a control period, so
that the filter sees every fresh sample whether or not a leaf reads it."""

from __future__ import annotations

import numpy as np

from pegbt.core.filtering import WrenchFilterSpec
from pegbt.skills.capabilities import WristSensor


class WrenchFilter:
    """One filter, sample by sample: `filter(wrench)` takes a 6-vector and returns the estimate."""

    def __init__(self, spec: WrenchFilterSpec) -> None:
        self.kind = spec.kind
        self.window = np.zeros((max(spec.window, 1), 6))
        self.count = 0
        if self.kind == "kalman":
            from filterpy.kalman import KalmanFilter  # imports scipy: only when asked for

            kf = KalmanFilter(dim_x=6, dim_z=6)
            kf.F = np.eye(6)
            kf.H = np.eye(6)
            var = np.array([spec.noise[0]] * 3 + [spec.noise[1]] * 3) ** 2
            kf.R = np.diag(var)
            kf.Q = np.diag(var * spec.process_noise**2)
            kf.P = np.diag(var)
            self.kf = kf

    def __call__(self, wrench: np.ndarray) -> np.ndarray:
        if self.kind == "moving_mean":
            self.window[self.count % len(self.window)] = wrench
            self.count += 1
            held = min(self.count, len(self.window))
            return self.window[:held].sum(axis=0) / held  # np.mean's arithmetic, without its overhead
        if self.kind == "kalman":
            if self.count == 0:
                self.kf.x = wrench.copy()
            self.count += 1
            self.kf.predict()
            self.kf.update(wrench)
            return self.kf.x.copy()
        return wrench


class FilteredWrist:
    """A `WristSensor` whose readings are `sensor`'s through a `WrenchFilter`: `step()` (once a
    control period) filters a reading taken since the last step; `zero()` tares the filtered
    reading, as one zeroes the output of a filtering sensor."""

    def __init__(self, sensor: WristSensor, spec: WrenchFilterSpec) -> None:
        self._sensor, self._filter = sensor, WrenchFilter(spec)
        self.filtering = None  # what this stage hands on is filtered already
        self._sampled_at = sensor.sampled_at
        self._value = self._filter(sensor.wrench())
        self._tare = np.zeros(6)

    def step(self) -> None:
        if self._sensor.sampled_at != self._sampled_at:
            self._sampled_at = self._sensor.sampled_at
            self._value = self._filter(self._sensor.wrench())

    @property
    def sampled_at(self) -> float:
        return self._sampled_at

    def wrench(self) -> np.ndarray:
        return self._value - self._tare

    def zero(self) -> None:
        self._tare = self._value.copy()
