"""Fit 002's broad learning system on the cell's initial data (`data.collect`) and write the
artefact AdjustByContact loads: `python -m pegbt.trees.learning.bls [--cell CELL] [--out FILE]`."""

from __future__ import annotations

import argparse
from pathlib import Path

from pegbt.skills.bls.model import BLSShape, BroadLearningSystem
from pegbt.trees.learning.bls.data import Collected, collect

MODELS = Path(__file__).resolve().parents[3] / "skills" / "models"
SHIPPED = MODELS / "adjustment_bls.npz"


def train(data: Collected, shape: BLSShape | None = None, seed: int = 0) -> BroadLearningSystem:
    """A broad learning system fitted (002 eq. 6) on `data`: wrench in, delta out."""
    model = BroadLearningSystem(data.wrenches.shape[1], data.deltas.shape[1], shape or BLSShape(), seed)
    model.fit(data.wrenches, data.deltas)
    return model


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pegbt.trees.learning.bls", description=__doc__)
    parser.add_argument("--cell", default="large_hole", help="the cell the data come from (default large_hole)")
    parser.add_argument(
        "--out", type=Path, default=SHIPPED, help=f"model file (default {SHIPPED.name} in skills/models)"
    )
    args = parser.parse_args(argv)
    data = collect(args.cell)
    path = train(data).save(args.out)
    print(f"{len(data.wrenches)} samples from {args.cell}; model written to {path}")
    return 0
