"""The world: MuJoCo assembly cells built with MjSpec; their episodes provide the capabilities
skills ask for (an arm, a wrist sensor, perception) and own the task that judges them.

`load_cell` imports mujoco; `pegbt.sim.cellfile`, `pegbt.sim.describe` and `cell_capabilities`
do not.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pegbt.core.capability_names import Capability

if TYPE_CHECKING:
    from pegbt.sim.cell import MujocoCell
    from pegbt.sim.config import CellConfig


def load_cell(ref: str | Path, overrides: Mapping[str, Any] | None = None) -> MujocoCell:
    """A cell by name (`round_hole` is `sim/cells/round_hole.yaml`) or by path, with
    `--cell-param` overrides (`{"fixture.tilt": "20 deg"}`). Raises `pegbt.core.diagnostics.InputError`."""
    from pegbt.sim.cell import MujocoCell
    from pegbt.sim.cellfile import load_cell_config

    return MujocoCell(load_cell_config(ref, overrides))


def cell_capabilities(config: CellConfig) -> frozenset[str]:
    """The capabilities (`pegbt.skills.capabilities.CAPABILITIES`) a MuJoCo cell built from
    `config` provides, known from the cell file alone: `pegbt validate --cell` checks a tree
    against them without importing mujoco. A camera-perception cell (`sensors.perception.kind:
    camera`) has a hole estimate only once a leaf that provides it (`LocateHole`) is in the tree."""
    provided = {Capability.ARM, Capability.WRIST}
    if config.hand is not None:
        provided.add(Capability.HAND)
    if config.cameras:
        provided.add(Capability.CAMERA)
    if config.embodiment.holds_fixture:
        provided.add(Capability.HOLDING_ARM)
        if config.embodiment.holder_has_hand:
            provided.add(Capability.LEFT_HAND)
    if config.perception.kind != "camera":
        provided.add(Capability.PERCEPTION)
    return frozenset(provided)
