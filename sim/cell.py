"""A MuJoCo assembly cell (the `Cell` contract of `pegbt.trees.engine.cell_contract`, structurally): one compiled
model per cell file, never changed, and one `MujocoEpisode` per seed, each over its own copy."""

from __future__ import annotations

from pegbt.sim import cell_capabilities
from pegbt.sim.config import CellConfig
from pegbt.sim.episode import MujocoEpisode
from pegbt.sim.world import build_model


class MujocoCell:
    def __init__(self, config: CellConfig) -> None:
        self.config = config
        self.name = config.name
        self.capabilities = cell_capabilities(config)
        self.model, self._ids = build_model(config)

    def episode(self, seed: int) -> MujocoEpisode:
        """A new episode; episodes of one cell are independent and may advance side by side."""
        return MujocoEpisode(self.config, self.model, self._ids, seed)
