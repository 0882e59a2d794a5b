"""A MuJoCo assembly cell: one compiled model per cell file, one `MujocoEpisode` per seed."""

from __future__ import annotations

from sim.config import CellConfig
from sim.episode import MujocoEpisode
from sim.world import build_model


class MujocoCell:
    has_robot = True

    def __init__(self, config: CellConfig) -> None:
        self.config = config
        self.name = config.name
        self.model = build_model(config)

    def episode(self, seed: int) -> MujocoEpisode:
        return MujocoEpisode(self.config, self.model, seed)
