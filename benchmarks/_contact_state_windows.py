"""The windows Table 2 is measured on, with where each was taken, generated once and cached.

Besides its 25 x 6 readings and its label, each window notes its episode's seed, its order in
that episode, the peg's tilt from the true hole axis and the angle between the turn that lines
the peg up and its label's turn direction (labels.turn_direction): what the analysis of the
misread windows needs (issue 14). The windows are those of `data.generate` for the same seeds:
the notes come from an observer that follows the generator's own recorder.

The cache is a file under results/ (not committed), named by the protocol, the seeds and a hash
of the generator's settings, the lock tree and the cell file, so that a change to any of them
generates again instead of reusing windows of an older tree.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.skills.contact_state.labels import N_CLASSES
from pegbt.skills.leaves.admittance import Align, Contact
from pegbt.trees.engine.decorators import Decorator
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.learning.contact_state.data import (
    GeneratorSettings,
    WindowRecorder,
    episode_windows,
    hole_axis_in_tcp,
    off_class,
)

if TYPE_CHECKING:  # mujoco loads with the cell
    from pegbt.sim.cell import MujocoCell
    from pegbt.sim.episode import MujocoEpisode

CACHE = Path(__file__).resolve().parents[1] / "results" / "contact_state_windows"
CELL_FILE = Path(__file__).resolve().parents[1] / "sim" / "cells" / "inclined_lock.yaml"
FIELDS = ("x", "y", "seed", "order", "tilt", "off", "align_readings")

Windows = dict[str, np.ndarray]
"""FIELDS as arrays of one row per window: x (n, 25, 6), y the label, seed, order in the
episode, tilt and off (radians), align_readings (0-25)."""


class WindowNotes(Observer["MujocoEpisode"]):
    """After the recorder in each tick: the tilt and direction error of each window it kept, and
    how many of its readings Align took (the rest are S2's, the window being Contact's own)."""

    def __init__(self, recorder: WindowRecorder) -> None:
        self.recorder = recorder
        self.tilt: list[float] = []
        self.off: list[float] = []
        self.align_readings: list[int] = []

    def episode_started(self, run: Run[MujocoEpisode]) -> None:
        self.episode, self.align_ticks = run.episode, 0

    def node_ticked(self, node: Behaviour, path: str, status: Status, now: float, reason: str) -> None:
        while isinstance(node, Decorator):  # a timeout or retry round the state carries its path
            node = node.decorated
        if isinstance(node, Contact):  # a new contact starts a new window
            self.align_ticks = 0
        elif isinstance(node, Align):
            self.align_ticks += 1

    def tick_ended(self, now: float) -> None:
        if len(self.recorder.labels) == len(self.tilt):
            return
        hole_axis = hole_axis_in_tcp(self.episode)
        self.tilt.append(math.acos(min(1.0, float(hole_axis[2]))))
        self.off.append(off_class(hole_axis, self.recorder.labels[-1]))
        self.align_readings.append(min(self.align_ticks, self.recorder.windows[-1].shape[0]))


def _follow(recorder: WindowRecorder, kept: list[WindowNotes]) -> WindowNotes:
    kept.append(WindowNotes(recorder))
    return kept[-1]


def generate_noted(
    cell: MujocoCell, seeds: range, settings: GeneratorSettings, on_episode: Callable[[], None] | None = None
) -> Windows:
    """The windows of `seeds` under `settings` with their notes, one episode per seed."""
    tree = load_tree(settings.tree)
    rows: dict[str, list] = {name: [] for name in FIELDS}
    for seed in seeds:
        notes: list[WindowNotes] = []
        windows, labels = episode_windows(tree, cell, seed, settings, partial(_follow, kept=notes))
        rows["x"].extend(windows)
        rows["y"].extend(labels)
        rows["seed"].extend([seed] * len(labels))
        rows["order"].extend(range(len(labels)))
        rows["tilt"].extend(notes[0].tilt)
        rows["off"].extend(notes[0].off)
        rows["align_readings"].extend(notes[0].align_readings)
        if on_episode is not None:
            on_episode()
    dtypes = {"x": np.float32, "tilt": float, "off": float}
    out = {name: np.asarray(rows[name], dtypes.get(name, np.int64)) for name in FIELDS}
    if not len(out["y"]):
        out["x"] = np.zeros((0, 25, 6), np.float32)
    return out


def cache_path(settings: GeneratorSettings, seeds: range) -> Path:
    digest = hashlib.sha1(repr((settings, FIELDS)).encode())
    for source in (Path(settings.tree), CELL_FILE):
        digest.update(source.read_bytes())
    return CACHE / f"{settings.protocol}_{seeds.start}-{seeds.stop - 1}_{digest.hexdigest()[:10]}.npz"


def cached_windows(
    cell: MujocoCell, seeds: range, settings: GeneratorSettings, on_episode: Callable[[], None] | None = None
) -> tuple[Windows, bool]:
    """The noted windows of `seeds`, from the cache when it holds them; True when it did."""
    path = cache_path(settings, seeds)
    if path.exists():
        with np.load(path, allow_pickle=False) as stored:
            return {name: stored[name] for name in FIELDS}, True
    windows = generate_noted(cell, seeds, settings, on_episode)
    path.parent.mkdir(parents=True, exist_ok=True)
    # numbers only, as np.load above reads them; named, the keyword is no longer one **windows might fill
    np.savez_compressed(path, allow_pickle=False, **windows)
    return windows, False


def subset(windows: Windows, rows: np.ndarray) -> Windows:
    return {name: values[rows] for name, values in windows.items()}


def concatenate(parts: list[Windows]) -> Windows:
    return {name: np.concatenate([part[name] for part in parts]) for name in FIELDS}


def class_counts(windows: Windows) -> list[int]:
    return np.bincount(windows["y"], minlength=N_CLASSES).tolist()
