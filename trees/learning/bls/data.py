"""The initial training data of 002 sec. 4.2.1 (Fig. 9): 16 collection points, OB = 20 mm, evenly
spaced on two circles of 4.5 and 1.5 mm about the hole centre. At each, `collect.yaml` moves the
peg to the start pose and presses once; the wrench at first contact (hole frame) is the input and
002 eq. 1's delta for that pose the target. The cell's perception is made exact for this (the
error model with no error): a data generator may know where the hole is, a leaf never does."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pegbt.skills.bls.adjustment import delta
from pegbt.skills.entries import CONTACT_WRENCH
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.runs.cell_choice import open_cell
from pegbt.trees.testing import FinalBlackboard

COLLECT_TREE = Path(__file__).resolve().parent / "collect.yaml"
RADII = (0.0045, 0.0015)  # m, 002 Fig. 9
POINTS_PER_CIRCLE = 8
OB = 0.02  # m
EXACT_PERCEPTION = {
    "sensors.perception.kind": "error_model",
    "sensors.perception.error_centre": 0,
    "sensors.perception.error_edge": 0,
    "sensors.perception.error_max": 0,
    "sensors.perception.angle_error": 0,
}


@dataclass(frozen=True)
class Collected:
    """The training set: first-contact wrenches (n, 6) and their deltas (n, 4)."""

    wrenches: np.ndarray
    deltas: np.ndarray


def collection_points() -> list[tuple[float, float]]:
    """(OA, alpha) of the 16 points, the outer circle first."""
    return [(r, 2 * math.pi * k / POINTS_PER_CIRCLE) for r in RADII for k in range(POINTS_PER_CIRCLE)]


def collect(cell_ref: str = "large_hole", cell_params: dict[str, Any] | None = None, seed: int = 0) -> Collected:
    """Press at every collection point of `cell_ref` (one episode each, seeds from `seed`)."""
    cell = open_cell(cell_ref, {**EXACT_PERCEPTION, **(cell_params or {})})
    wrenches, deltas = [], []
    for index, (oa, alpha) in enumerate(collection_points()):
        tree = load_tree(COLLECT_TREE, params={"oa": oa, "alpha": alpha, "ob": OB})
        board = FinalBlackboard()
        run_episode(tree, cell, seed + index, observers=[board])
        if CONTACT_WRENCH.name not in board.values:
            raise RuntimeError(f"no contact at OA {oa * 1e3:g} mm, alpha {math.degrees(alpha):g} deg")
        wrenches.append(np.asarray(board.values[CONTACT_WRENCH.name]))
        deltas.append(delta(oa, alpha, OB))
    return Collected(np.array(wrenches), np.array(deltas))
