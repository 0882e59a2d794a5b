"""What a recording of an episode needs beyond the trace's status records and samples, recorded
into the same trace so that `pegbt report TRACE --rerun OUT.rrd` rebuilds the recording from the
file alone (docs/guide/rerun.md). Only when asked (`pegbt run --rerun`): off, no observer is
attached and nothing is read.

Records, beside TraceRecorder's (each with "seed" and "t"):

- `{"type": "scene"}` once, at the start: the tree as a graph (`nodes`: path, name, kind;
  `edges`: parent path, child path), the guards' force limits (`guards`: path, max_force),
  and on a MuJoCo cell its drawn geoms (pegbt.sim.scene.geoms), the bodies that move
  (`moving`), the poses of those that do not (`fixed`: name -> pose) and its `cameras`.
- `{"type": "frame"}` whenever the world has moved (as a sample): `poses` of the moving bodies
  (x y z, w x y z, in `moving`'s order), the true `hole` and the `perceived` hole frames, and the
  arm's `command` in force (`{"twist" | "wrench": six components in world}`).
- `{"type": "blackboard"}` after a tick that changed entries: `set` (key -> text), `removed`.
- `{"type": "image"}` after a tick in which a leaf took a camera frame: its `camera`, `width`,
  `height`, `intrinsics` (3x3 rows), optical-frame `pose` and `rgb` (zlib, then base64).

Reading the truth here is allowed: observers may, skills never may (pegbt.trees.engine.observers).
"""

from __future__ import annotations

import base64
import copy
import zlib
from typing import Any

import numpy as np
from py_trees.behaviour import Behaviour

from pegbt.trees.engine.observers import Observer, Run, perceived_hole

__all__ = ["SCENE_RECORDS", "SceneRecorder", "blackboard_text"]

SCENE_RECORDS = ("scene", "frame", "blackboard", "image")  # the record types this observer adds to a trace
IMAGE_COMPRESSION = 6  # zlib level of a frame's pixels: most of the size away at a fraction of 9's time
TEXT_LIMIT = 200  # characters of a blackboard value kept: a viewer's table cell, not a dump


def blackboard_text(value: Any) -> str:
    """A blackboard value as a table shows it: numbers short, arrays as lists, long text cut."""
    if isinstance(value, float):
        text = f"{value:.6g}"
    elif isinstance(value, np.ndarray):
        text = np.array2string(value, precision=4, separator=", ", threshold=12)
    elif type(value).__repr__ is object.__repr__:  # an object's address says nothing and differs per run
        text = f"<{type(value).__name__}>"
    else:
        text = repr(value)
    return text if len(text) <= TEXT_LIMIT else text[: TEXT_LIMIT - 1] + "…"


_ABSENT = object()


def _row(pose: Any) -> np.ndarray:
    """A pose as one row: x y z, w x y z."""
    return np.hstack([pose.position, pose.quaternion])[None]


def _snapshot(value: Any) -> Any:
    """What `value` is now, kept to tell a later change: arrays and containers are copied (a
    leaf may change them in place), anything else is kept as it is."""
    if isinstance(value, np.ndarray):
        return value.copy()
    if isinstance(value, list | dict | set):
        return copy.deepcopy(value)
    return value


def _differs(kept: Any, value: Any) -> bool:
    """Whether `value` is not what was recorded: read cheaply every tick, so the entry's text is
    made only when it changed."""
    if kept is _ABSENT:
        return True
    if isinstance(kept, np.ndarray) or isinstance(value, np.ndarray):
        same = isinstance(kept, np.ndarray) and isinstance(value, np.ndarray) and kept.shape == value.shape
        return not (same and np.array_equal(kept, value))
    if kept is value and not isinstance(value, list | dict | set):
        return False
    try:
        return bool(kept != value)
    except Exception:  # noqa: BLE001 - a value that cannot be compared counts as changed
        return True


def _below(behaviour: Behaviour) -> list[Behaviour]:
    """The behaviours directly below `behaviour`: a guard's or a precondition's condition, then
    its children."""
    condition = getattr(behaviour, "condition", None)
    return [*([condition] if isinstance(condition, Behaviour) else []), *behaviour.children]


def _walk(behaviour: Behaviour) -> list[Behaviour]:
    return [behaviour, *(b for child in _below(behaviour) for b in _walk(child))]


def tree_graph(root: Behaviour) -> tuple[list[dict[str, str]], list[list[str]]]:
    """The nodes (those with a path, as status records name them), in the file's order, and the
    parent-child edges of a built tree; a wrapper without a path (inside a decorated node) is
    passed through to the nearest ancestor with one."""
    nodes: list[dict[str, str]] = []
    edges: list[list[str]] = []

    def visit(behaviour: Behaviour, parent: str | None) -> None:
        path = getattr(behaviour, "pegbt_path", None)
        if path is not None:
            nodes.append({"path": path, "name": path.rsplit("/", 1)[-1], "kind": type(behaviour).__name__})
            if parent is not None:
                edges.append([parent, path])
            parent = path
        for child in _below(behaviour):
            visit(child, parent)

    visit(root, None)
    return nodes, edges


class SceneRecorder(Observer[Any]):
    """Appends the records above to `records` (the episode's TraceRecorder's list, so that they
    interleave with its samples in time)."""

    def __init__(self, records: list[dict[str, Any]]) -> None:
        self.records = records
        self._run: Run[Any] | None = None
        self._bodies: list[int] = []
        self._data: Any = None  # a MuJoCo episode's data; None on a cell without parts (the clock)
        self._blackboard: dict[Any, Any] = {}  # each entry as last recorded (_snapshot)
        self._frames: dict[str, Any] = {}  # camera name -> the last frame recorded

    def episode_started(self, run: Run[Any]) -> None:
        self._run = run
        nodes, edges = tree_graph(run.root)
        guards = []  # the leaves that bound the wrist force (ForceBelow), as their arguments say
        for behaviour in _walk(run.root):
            path, args = getattr(behaviour, "pegbt_path", None), getattr(behaviour, "args", None) or {}
            if path is not None and "max_force" in args:
                guards.append({"path": path, "max_force": float(args["max_force"])})
        scene: dict[str, Any] = {"type": "scene", **self._stamp(), "nodes": nodes, "edges": edges, "guards": guards}
        model = getattr(run.episode, "model", None)
        if model is not None:  # a MuJoCo cell's: the clock cell has the tree alone
            from pegbt.sim import scene as parts

            self._data = run.episode.data
            drawn = parts.drawn_bodies(model)
            self._bodies = parts.moving_bodies(model, drawn)
            fixed = [b for b in drawn if b not in self._bodies]
            scene["geoms"] = parts.geoms(model)
            scene["moving"] = [parts.body_name(model, b) for b in self._bodies]
            poses = parts.body_poses(run.episode.data, fixed)
            scene["fixed"] = {parts.body_name(model, b): pose for b, pose in zip(fixed, poses, strict=True)}
            scene["cameras"] = [c.config.name for c in getattr(run.episode, "cameras", ())]
        self.records.append(scene)
        self.advanced(run)
        self.tick_ended(run.ctx.clock.time)  # the blackboard as the tree starts

    def _stamp(self) -> dict[str, Any]:
        assert self._run is not None  # set by episode_started
        return {"seed": self._run.seed, "t": self._run.ctx.clock.time}

    def advanced(self, run: Run[Any]) -> None:
        episode = run.episode
        if self._data is None:
            return
        rows = [self._data.xpos[self._bodies], self._data.xquat[self._bodies]]  # one rounding for the lot
        hole = episode.task.true_hole_pose()
        perceived = perceived_hole(run)
        poses = [np.hstack(rows), *(_row(p) for p in (hole, perceived) if p is not None)]
        command = getattr(episode.capabilities.get("arm"), "last_command", None)
        if command is not None:
            _, values, axes = command
            poses.append(np.concatenate([axes @ values[:3], axes @ values[3:], [0.0]])[None])  # a row of 7
        from pegbt.sim.scene import POSITION_DIGITS

        table = np.round(np.vstack(poses), POSITION_DIGITS).tolist()
        count = len(self._bodies)
        frame: dict[str, Any] = {"type": "frame", **self._stamp(), "poses": table[:count], "hole": table[count]}
        if perceived is not None:
            frame["perceived"] = table[count + 1]
        if command is not None:
            frame["command"] = {command[0]: table[-1][:6]}
        self.records.append(frame)

    def tick_ended(self, now: float) -> None:
        assert self._run is not None  # set by episode_started
        blackboard = self._run.ctx.blackboard
        changed = {}
        for key, value in blackboard.items():
            if _differs(self._blackboard.get(key, _ABSENT), value):
                self._blackboard[key] = _snapshot(value)
                changed[str(key)] = blackboard_text(value)
        removed = [key for key in self._blackboard if key not in blackboard]
        for key in removed:
            del self._blackboard[key]
        if changed or removed:
            self.records.append({"type": "blackboard", **self._stamp(), "set": changed, "removed": removed})
        for camera in getattr(self._run.episode, "cameras", ()):
            frame = camera.last_frame
            if frame is not None and frame is not self._frames.get(camera.config.name):
                self._frames[camera.config.name] = frame
                self.records.append(self._image(camera.config.name, frame))

    def _image(self, name: str, frame: Any) -> dict[str, Any]:
        height, width = frame.rgb.shape[:2]
        pixels = zlib.compress(np.ascontiguousarray(frame.rgb, np.uint8).tobytes(), IMAGE_COMPRESSION)
        return {
            "type": "image",
            **self._stamp(),
            "camera": name,
            "width": width,
            "height": height,
            "intrinsics": np.asarray(frame.intrinsics, float).tolist(),
            "pose": np.round(_row(frame.pose)[0], 9).tolist(),  # as exact as the intrinsics: it places pixels
            "rgb": base64.b64encode(pixels).decode("ascii"),
        }
