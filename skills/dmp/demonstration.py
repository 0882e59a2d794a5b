"""Recorded demonstrations on disk (003 eq. 1-2): one `.npz` holding a small JSON header and one
table of samples. The format is documented in docs/lfd.md, "The demonstration file".

- `header`: a JSON text: `format` ("pegbt-demonstration"), `version` (1), `cell`, `part_pose`
  (`position` in m and unit `quaternion` w-x-y-z, in world: the hole frame the demonstration
  was recorded against), `rate` (samples per second), `units` and `frames` of the columns,
  `columns` (the names of the table's columns, in order), `source` (who demonstrated);
- `task` (optional): the task parameters the demonstration was done for, name -> number (000
  sec. 3.2.3: its initial assembly-angle, which a new task is compared with);
- `samples`: a (T, len(columns)) float64 table, one row per sample, times from 0 increasing.

The tcp pose (position, unit quaternion), twist and acceleration in world, and the wrench the
environment exerts on the peg in tcp about the tip, gravity-compensated (003 eq. 1-2; pegbt's
wrist convention, docs/design.md "Frames, units, signs")."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from pegbt.core.pose import Pose
from pegbt.skills.archive import ArchiveError, read_archive, write_archive

FORMAT, VERSION = "pegbt-demonstration", 1
COLUMNS: tuple[str, ...] = (
    "t",
    *("x", "y", "z", "qw", "qx", "qy", "qz"),
    *("vx", "vy", "vz", "wx", "wy", "wz"),
    *("ax", "ay", "az", "alpha_x", "alpha_y", "alpha_z"),
    *("fx", "fy", "fz", "mx", "my", "mz"),
)
UNITS = {"t": "s", "position": "m", "quaternion": "1", "twist": "m/s, rad/s", "acceleration": "m/s^2, rad/s^2"}
UNITS |= {"wrench": "N, N m"}
FRAMES = {"pose": "world", "twist": "world", "acceleration": "world", "wrench": "tcp, about the tip"}
QUATERNION_TOLERANCE = 1e-3  # |q| - 1 beyond this is not a unit quaternion, not rounding
MIN_SAMPLES = 10


class DemonstrationError(ArchiveError):
    """A demonstration file that cannot be used; the message names the file (`path: problem`)."""


@dataclass(frozen=True)
class Demonstration:
    """One demonstration: samples at `times` and the part pose it was recorded against."""

    times: np.ndarray  # (T,) s from 0
    positions: np.ndarray  # (T, 3) tcp position in world
    quaternions: np.ndarray  # (T, 4) tcp orientation, unit, w-x-y-z
    twists: np.ndarray  # (T, 6) in world
    accelerations: np.ndarray  # (T, 6) in world
    wrenches: np.ndarray  # (T, 6) on the peg, in tcp
    part_pose: Pose
    cell: str
    rate: float
    source: str = ""
    task: Mapping[str, float] = field(default_factory=dict)  # its task parameters (000 sec. 3.2.3)

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def pose(self, i: int) -> Pose:
        return Pose(self.positions[i].copy(), self.quaternions[i].copy())

    def table(self) -> np.ndarray:
        return np.column_stack(
            [self.times, self.positions, self.quaternions, self.twists, self.accelerations, self.wrenches]
        )

    def header(self) -> dict[str, Any]:
        pose = {"position": self.part_pose.position.tolist(), "quaternion": self.part_pose.quaternion.tolist()}
        return {
            "format": FORMAT,
            "version": VERSION,
            "cell": self.cell,
            "part_pose": pose,
            "rate": self.rate,
            "units": UNITS,
            "frames": FRAMES,
            "columns": list(COLUMNS),
            "source": self.source,
            "task": dict(self.task),
        }

    def save(self, path: str | Path) -> Path:
        return write_archive(path, self.header(), {"samples": self.table()})


def _fail(path: Path, message: str) -> DemonstrationError:
    return DemonstrationError(path, message)


def _read(path: Path) -> tuple[dict[str, Any], np.ndarray]:
    try:
        header, arrays = read_archive(path, FORMAT, VERSION, ("samples",), "demonstration")
    except ArchiveError as exc:
        raise _fail(path, exc.problem) from None
    return header, np.asarray(arrays["samples"], float)


def _columns(path: Path, header: dict[str, Any], samples: np.ndarray) -> dict[str, int]:
    columns = header.get("columns")
    if not isinstance(columns, list) or not all(isinstance(c, str) for c in columns):
        raise _fail(path, "header 'columns' is not a list of names")
    missing = [c for c in COLUMNS if c not in columns]
    if missing:
        raise _fail(path, f"missing columns {', '.join(missing)} (a demonstration has {', '.join(COLUMNS)})")
    if len(set(columns)) != len(columns):
        raise _fail(path, "a column is named twice")
    if samples.ndim != 2 or samples.shape[1] != len(columns):
        raise _fail(path, f"samples have shape {samples.shape}, the header names {len(columns)} columns")
    return {name: i for i, name in enumerate(columns)}


def _part_pose(path: Path, header: dict[str, Any]) -> Pose:
    try:
        pose = header["part_pose"]
        position, quaternion = np.array(pose["position"], float), np.array(pose["quaternion"], float)
    except (KeyError, TypeError, ValueError):
        raise _fail(path, "header 'part_pose' needs 'position' [x, y, z] and 'quaternion' [w, x, y, z]") from None
    if position.shape != (3,) or quaternion.shape != (4,) or not np.all(np.isfinite([*position, *quaternion])):
        raise _fail(path, "header 'part_pose' needs 'position' [x, y, z] and 'quaternion' [w, x, y, z]")
    if abs(float(np.linalg.norm(quaternion)) - 1.0) > QUATERNION_TOLERANCE:
        raise _fail(path, f"part_pose quaternion has norm {np.linalg.norm(quaternion):.4f}, not 1")
    return Pose(position, quaternion)


def load_demonstration(path: str | Path) -> Demonstration:
    """Read and check a demonstration file; raises DemonstrationError naming the file: missing,
    not a demonstration, missing columns, non-finite values, times not increasing, quaternions
    that are not unit."""
    path = Path(path)
    header, samples = _read(path)
    at = _columns(path, header, samples)
    if len(samples) < MIN_SAMPLES:
        raise _fail(path, f"{len(samples)} samples, at least {MIN_SAMPLES} are needed")
    if not np.all(np.isfinite(samples)):
        row = int(np.argwhere(~np.isfinite(samples))[0, 0])
        raise _fail(path, f"sample {row} is not finite")
    table = samples[:, [at[c] for c in COLUMNS]]
    times = table[:, 0] - table[0, 0]
    if np.any(np.diff(times) <= 0.0):
        raise _fail(path, f"times do not increase at sample {int(np.argmax(np.diff(times) <= 0.0)) + 1}")
    norms = np.linalg.norm(table[:, 4:8], axis=1)
    bad = np.flatnonzero(np.abs(norms - 1.0) > QUATERNION_TOLERANCE)
    if bad.size:
        raise _fail(
            path, f"quaternion of sample {bad[0]} (t = {times[bad[0]]:.3f} s) has norm {norms[bad[0]]:.4f}, not 1"
        )
    rate = header.get("rate")
    if not isinstance(rate, int | float) or isinstance(rate, bool) or rate <= 0:
        raise _fail(path, "header 'rate' is not a positive number of samples per second")
    task = header.get("task", {})
    if not isinstance(task, dict) or not all(
        isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in task.values()
    ):
        raise _fail(path, "header 'task' is not a mapping of names to finite numbers")
    return Demonstration(
        times=times,
        positions=table[:, 1:4],
        quaternions=table[:, 4:8] / norms[:, None],
        twists=table[:, 8:14],
        accelerations=table[:, 14:20],
        wrenches=table[:, 20:26],
        part_pose=_part_pose(path, header),
        cell=str(header.get("cell", "")),
        rate=float(rate),
        source=str(header.get("source", "")),
        task={str(k): float(v) for k, v in task.items()},
    )


def load_demonstration_set(folder: str | Path) -> list[Demonstration]:
    """Every demonstration (`*.npz`) in `folder`, by file name; each checked as
    `load_demonstration` does. Raises DemonstrationError naming the folder when it holds none."""
    folder = Path(folder)
    if not folder.is_dir():
        raise _fail(folder, "not a folder of demonstrations")
    files = sorted(folder.glob("*.npz"))
    if not files:
        raise _fail(folder, "holds no demonstration (*.npz)")
    return [load_demonstration(f) for f in files]
