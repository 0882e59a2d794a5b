"""How a cell declares the filtering of its wrist readings (`sensors.force_torque.filter`): plain
data in core, so that the simulated sensor states it and the skills side applies it
(`pegbt.skills.filters`), the same code on a real robot, whose sensor hands over raw readings."""

from __future__ import annotations

from dataclasses import dataclass

FILTER_KINDS = ("none", "moving_mean", "kalman")


@dataclass(frozen=True)
class WrenchFilterSpec:
    """A moving mean over the last `window` samples (004 filters its F/T windows by their mean)
    or a Kalman filter per channel with a random-walk model: `noise` the std of a reading's force
    and torque (its R), `process_noise` the walk's std per sample in those stds (its Q)."""

    kind: str  # "moving_mean" | "kalman"
    window: int
    noise: tuple[float, float]
    process_noise: float
