"""A MuJoCo assembly cell: one compiled model per cell file, one `MujocoEpisode` per seed."""

from __future__ import annotations

from pegbt.sim.config import CellConfig
from pegbt.sim.episode import MujocoEpisode
from pegbt.sim.world import build_model


class MujocoCell:
    has_robot = True

    def __init__(self, config: CellConfig) -> None:
        self.config = config
        self.name = config.name
        self.model = build_model(config)
        self.episodes_started = 0

    def episode(self, seed: int) -> MujocoEpisode:
        """A new episode. Episodes share the compiled model (each sets what it changes), so only
        the newest one may advance: an older one raises instead of driving with another's gains."""
        self.episodes_started += 1
        number = self.episodes_started
        return MujocoEpisode(self.config, self.model, seed, lambda: number == self.episodes_started)
