"""An episode's seeded draws (docs/design.md, "Cells": a seed fixes everything): one random
stream per purpose, the world (the fixture's shift, yaw and tilt, the friction) written into the
episode's own model, and the peg's start pose."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pegbt.core.pose import Pose, quat_from_axis_angle, quat_from_tilt, quat_mul
from pegbt.sim.config import CellConfig, Range
from pegbt.sim.fixtures import peg_reach
from pegbt.sim.handles import Ids
from pegbt.sim.world import fixture_quat

STREAMS = ("peg", "hole", "perception", "friction", "sensor", "camera")  # append only: order fixes seeds


def streams(seed: int) -> dict[str, np.random.Generator]:
    """One independent generator per name in STREAMS: a draw added to one leaves the others."""
    children = np.random.SeedSequence(seed).spawn(len(STREAMS))
    return dict(zip(STREAMS, (np.random.default_rng(s) for s in children), strict=True))


def draw(rng: np.random.Generator, r: Range) -> float:
    """A uniform draw from `r`; a range of one value draws nothing from `rng`."""
    return float(rng.uniform(r.low, r.high)) if r.high > r.low else r.low


def randomise_world(
    model: mujoco.MjModel,
    ids: Ids,
    config: CellConfig,
    hole_rng: np.random.Generator,
    friction_rng: np.random.Generator,
) -> None:
    """Shift, turn and tilt the fixture and set the sliding friction of every geom, in `model`
    (the episode's own copy)."""
    fx, rnd = config.fixture, config.random
    shift = np.array([draw(hole_rng, rnd.hole_shift), draw(hole_rng, rnd.hole_shift_y), 0.0])
    yaw = fx.yaw + draw(hole_rng, rnd.hole_yaw)
    tilt = fx.tilt + draw(hole_rng, rnd.hole_tilt)
    direction = fx.tilt_direction + draw(hole_rng, rnd.hole_tilt_direction)
    model.body_pos[ids.fixture] = np.asarray(fx.position) + shift
    model.body_quat[ids.fixture] = fixture_quat(tilt, direction, yaw)
    model.geom_friction[:, 0] = draw(friction_rng, rnd.friction)


def start_pose(config: CellConfig, hole: Pose, rng: np.random.Generator) -> Pose:
    """The peg's start above `hole`: tip offset radially, its lowest edge raised by the drawn
    height along the hole axis, the peg axis tilted at a random azimuth (000: 20-50 deg),
    turned about its own axis."""
    rnd = config.random
    offset = draw(rng, rnd.peg_offset)
    height = draw(rng, rnd.peg_height)
    tilt = draw(rng, rnd.peg_tilt)
    axial = draw(rng, rnd.peg_axial)
    azimuth = float(rng.uniform(0, 2 * math.pi))
    tilt_azimuth = float(rng.uniform(0, 2 * math.pi))
    height += peg_reach(config.peg) * math.sin(tilt)
    local = np.array([offset * math.cos(azimuth), offset * math.sin(azimuth), height])
    quat = quat_mul(
        hole.quaternion, quat_mul(quat_from_tilt(tilt, tilt_azimuth), quat_from_axis_angle([0, 0, 1.0], axial))
    )
    return Pose(hole.transform_point(local), quat)
