"""Episodes as a Rerun recording (`pegbt run --rerun OUT.rrd`, `pegbt report TRACE --rerun
OUT.rrd`, `--rerun-connect URL`; docs/guide/rerun.md). The only module that imports rerun-sdk
(the `pegbt[rerun]` extra), and only when a recording is asked for.

One recording per batch, every episode under its own entity, `/episode/<seed>` (in a sweep
`/episode/<point>-<seed>`), on one timeline, `sim_time`, which starts at 0 in every episode;
the recording's properties name each episode with its outcome (`episode_<seed>`, in a sweep
`episode_<point>_<seed>`: seed, point, status, reason), and the blueprint gives each episode a
tab. Under an episode:

- `cell/<body>` the parts, moved by their true poses, each geom drawn from the MuJoCo model;
  `cell/hole/true` and `cell/hole/perceived` the two hole frames as axes; `cell/tcp_path` the
  tool's path; `cell/camera/<name>` a camera with its frames and `holes`, the true and the
  perceived hole centre projected into them;
- `wrench/force` (fx fy fz, N) and `wrench/torque` (tx ty tz, N m) as the wrist measures them
  (the tcp frame), `wrench/force_norm` the norm beside the tree's guard limit, `depth` (mm),
  `command/twist` or `command/wrench` the arm's command in force, in world;
- `tree` the behaviour tree as a graph, each node coloured by its status and the running path
  drawn larger, with a `status` column per node; `tree/log` every status change;
  `blackboard` the entries as a table; `outcome` how the episode ended.

Everything comes from trace records (pegbt.trees.watching.scene_trace, pegbt.trees.engine.observers'
TraceRecorder), so a recording made while the batch runs and one rebuilt from its trace are
the same data.
"""

from __future__ import annotations

import base64
import contextlib
import os
import zlib
from collections import defaultdict
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.trees.engine.loader import MAX_DEPTH, MAX_NODES
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.results.results_file import episode_records
from pegbt.trees.runs.grid import Grid

__all__ = ["APPLICATION_ID", "STATUS_COLOURS", "TIMELINE", "RerunLog", "entity", "episode_key", "rerun_from_trace"]

APPLICATION_ID = "pegbt"
TIMELINE = "sim_time"
STATUS_COLOURS = {  # py_trees' status names; INVALID: not started, or stopped
    "INVALID": (150, 150, 150),
    "RUNNING": (255, 200, 0),
    "SUCCESS": (40, 180, 70),
    "FAILURE": (220, 50, 50),
}
RUNNING_RADIUS, IDLE_RADIUS = 12.0, 6.0  # graph node radii (ui points): the running path drawn larger
HOLE_AXES = 0.04  # m, the axes drawn at each hole frame: long enough to stand out of the part
EYE_OFFSET = np.array([0.12, -0.22, 0.12])  # m, where the 3D view's eye starts, from the hole
NODE_SPACING = (110.0, 70.0)  # graph units between neighbouring leaves, between depths
PATH_RADIUS = 0.0004  # m, the line of the tool's path
FORCE_SERIES, TORQUE_SERIES = ["fx", "fy", "fz"], ["tx", "ty", "tz"]
TWIST_SERIES = ["vx", "vy", "vz", "wx", "wy", "wz"]
WRENCH_SERIES = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
CONNECT_TIMEOUT_S = 5.0  # to reach the viewer of --rerun-connect before any work
FLUSH_TIMEOUT_S = 60.0  # for the viewer to take the last of the recording; the file is moved into place anyway


def episode_key(seed: int, point: int | None) -> str:
    return str(seed) if point is None else f"{point}-{seed}"


def entity(key: str, *parts: str) -> str:
    return "/".join(("episode", key, *parts))


def _xyzw(pose: Sequence[float]) -> list[float]:
    """MuJoCo's w x y z as Rerun's x y z w."""
    return [pose[4], pose[5], pose[6], pose[3]]


def _rgba(values: Sequence[float]) -> list[int]:
    return [round(255 * min(max(v, 0.0), 1.0)) for v in values]


class RerunLog:
    """A recording being written to `save` (an .rrd file) and/or streamed to a viewer at
    `connect` (a `rerun+http://HOST:PORT/proxy` URL); `add` logs one episode's records."""

    def __init__(self, name: str, save: str | Path | None = None, connect: str | None = None) -> None:
        try:
            import rerun as rr
            import rerun.blueprint as rrb
        except ImportError:
            raise InputError([Diagnostic("--rerun", 0, 0, "needs rerun-sdk: pip install 'pegbt[rerun]'")]) from None
        self.rr, self.rrb = rr, rrb
        self._connect = connect
        self.stream = rr.RecordingStream(APPLICATION_ID, send_properties=True)
        sinks: list[Any] = []
        # the file is written beside its name and moved there on close (also after Ctrl-C, with
        # the episodes finished), so that the name never holds half a recording
        self._save = Path(save) if save is not None else None
        self._temporary = self._save and self._save.with_name(f".{self._save.name}.{os.getpid()}.tmp")
        if self._save is not None and self._temporary is not None:
            try:
                self._save.parent.mkdir(parents=True, exist_ok=True)
                sinks.append(rr.FileSink(str(self._temporary)))
            except (OSError, RuntimeError) as exc:  # rerun's own file errors are RuntimeErrors
                raise InputError([Diagnostic(str(self._save), 0, 0, f"cannot write: {_why(exc)}")]) from None
        if connect is not None:
            _check_listening(connect)
            try:
                sinks.append(rr.GrpcSink(connect))
            except RuntimeError as exc:
                raise InputError([Diagnostic("--rerun-connect", 0, 0, f"{connect}: {exc}")]) from None
        self.stream.set_sinks(*sinks)
        self.stream.send_recording_name(name)
        self.tabs: list[Any] = []

    def close(self) -> None:
        """Finish the recording: the file moved into place even when the viewer is gone (its
        error raised after, as an InputError)."""
        problem = None
        try:
            if len(self.tabs) > 1:
                self._send_blueprint()
            self.stream.flush(timeout_sec=FLUSH_TIMEOUT_S if self._connect else 1e38)
        except RuntimeError as exc:  # a viewer that went away, or one too slow to take it all
            where = f"--rerun-connect {self._connect}" if self._connect else f"--rerun {self._save}"
            problem = Diagnostic(where, 0, 0, str(exc))
        # the flushed file moved into place before the viewer's sink is let go (rerun-sdk may
        # wait on a viewer that stopped answering); the file sink keeps its descriptor for the end
        if self._save is not None and self._temporary is not None:
            try:
                os.replace(self._temporary, self._save)
            except OSError as exc:
                self.stream.disconnect()
                raise InputError([Diagnostic(str(self._save), 0, 0, f"cannot write: {exc.strerror}")]) from None
        self.stream.disconnect()
        if problem is not None:
            raise InputError([problem])

    def __enter__(self) -> RerunLog:
        return self

    def abandon(self) -> None:
        """Stop without writing the file: nothing it would hold is worth keeping."""
        self.stream.disconnect()
        if self._temporary is not None:
            self._temporary.unlink(missing_ok=True)

    def __exit__(self, kind: type[BaseException] | None, *_exc: object) -> None:
        if kind is None or issubclass(kind, KeyboardInterrupt):  # Ctrl-C keeps the episodes finished
            self.close()
        else:  # a bad record: no recording of half the input
            self.abandon()

    # -- one episode ----------------------------------------------------------------------------

    def sink(self, points: Grid | None, drop: bool) -> _EpisodeSink:
        """This recording as a batch's sink: each finished episode's trace records (with its
        combination's place in `points`), dropped from the episode after when `drop` (no trace
        writer comes after it)."""
        return _EpisodeSink(self, points, drop)

    def add(self, records: Iterable[dict[str, Any]], point: int | None = None) -> None:
        """Log one episode from its trace records (status, sample, scene, frame, blackboard,
        image, episode), then send the blueprint with its tab added."""
        by_type: dict[str, list[dict[str, Any]]] = defaultdict(list)
        for record in records:
            by_type[record.get("type", "")].append(record)
        seeds = {r["seed"] for rs in by_type.values() for r in rs if "seed" in r}
        if len(seeds) != 1:
            raise ValueError(f"one episode's records, got seeds {sorted(seeds)}")
        seed = seeds.pop()
        key = episode_key(seed, point)
        scene = by_type["scene"][0] if by_type["scene"] else {}
        self._cell(key, scene, by_type["frame"], by_type["sample"])
        self._signals(key, scene, by_type["sample"], by_type["frame"])
        self._tree(key, scene, by_type["status"])
        self._blackboard(key, by_type["blackboard"])
        self._images(key, by_type["image"], by_type["frame"])
        self._outcome(key, seed, point, by_type["episode"])
        self.tabs.append(self._layout(key, scene, bool(by_type["sample"]), by_type["frame"]))
        if len(self.tabs) == 1:  # a live viewer lays out the first episode as it arrives; close() adds the rest
            self._send_blueprint()

    def _send_blueprint(self) -> None:
        rrb = self.rrb  # the side panels folded away: the views need the room, the time panel stays
        self.stream.send_blueprint(
            rrb.Blueprint(
                rrb.Tabs(*self.tabs),
                rrb.BlueprintPanel(state="collapsed"),
                rrb.SelectionPanel(state="collapsed"),
                rrb.TimePanel(state="collapsed"),
            )
        )

    def _times(self, records: Sequence[dict[str, Any]]) -> Any:
        return self.rr.TimeColumn(TIMELINE, duration=np.array([r["t"] for r in records], float))

    def _cell(
        self, key: str, scene: dict[str, Any], frames: list[dict[str, Any]], samples: list[dict[str, Any]]
    ) -> None:
        rr, log = self.rr, self.stream.log
        log(entity(key, "cell"), rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        counts: dict[str, int] = defaultdict(int)
        for geom in scene.get("geoms", ()):
            index = counts[geom["body"]]
            counts[geom["body"]] += 1
            path = entity(key, "cell", geom["body"], f"geom{index}")
            pose = geom["pose"]
            log(path, rr.Transform3D(translation=pose[:3], quaternion=_xyzw(pose)), static=True)
            log(path, _shape(rr, geom), static=True)
        for body, pose in scene.get("fixed", {}).items():
            log(entity(key, "cell", body), rr.Transform3D(translation=pose[:3], quaternion=_xyzw(pose)), static=True)
        moved = [f for f in frames if "poses" in f]
        moving = scene.get("moving", ())
        if any(len(f["poses"]) != len(moving) for f in moved):
            raise ValueError(f"a frame's poses are not one per moving body of the scene ({len(moving)})")
        for index, body in enumerate(moving):
            poses = np.array([f["poses"][index] for f in moved], float)
            self._poses(entity(key, "cell", body), moved, poses)
        for which in ("hole", "perceived"):
            held = [f for f in frames if which in f]
            if not held:
                continue
            path = entity(key, "cell", "hole", "true" if which == "hole" else "perceived")
            log(path, rr.TransformAxes3D(HOLE_AXES), static=True)
            self._poses(path, held, np.array([f[which] for f in held], float))
        tcp = [s["tcp"] for s in samples if "tcp" in s]
        if tcp:
            log(entity(key, "cell", "tcp_path"), rr.LineStrips3D([tcp], radii=PATH_RADIUS), static=True)

    def _poses(self, path: str, records: list[dict[str, Any]], poses: np.ndarray) -> None:
        if not len(records):
            return
        columns = self.rr.Transform3D.columns(translation=poses[:, :3], quaternion=poses[:, [4, 5, 6, 3]])
        self.stream.send_columns(path, indexes=[self._times(records)], columns=columns)

    def _series(self, path: str, records: list[dict[str, Any]], values: np.ndarray, names: list[str]) -> None:
        if not len(records):
            return
        self.stream.log(path, self.rr.SeriesLines(names=names), static=True)
        self.stream.send_columns(path, indexes=[self._times(records)], columns=self.rr.Scalars.columns(scalars=values))

    def _signals(
        self, key: str, scene: dict[str, Any], samples: list[dict[str, Any]], frames: list[dict[str, Any]]
    ) -> None:
        with_wrench = [s for s in samples if "wrench" in s]
        if with_wrench:
            wrench = np.array([s["wrench"] for s in with_wrench], float)
            self._series(entity(key, "wrench", "force"), with_wrench, wrench[:, :3], FORCE_SERIES)
            self._series(entity(key, "wrench", "torque"), with_wrench, wrench[:, 3:], TORQUE_SERIES)
            norm = np.linalg.norm(wrench[:, :3], axis=1)[:, None]
            limits = [g["max_force"] for g in scene.get("guards", ())]
            if limits:  # the tightest guard is the one that trips first
                norm = np.hstack([norm, np.full_like(norm, min(limits))])
            names = ["|F|", *(["guard limit"] if limits else [])]
            self._series(entity(key, "wrench", "force_norm"), with_wrench, norm, names)
        with_depth = [s for s in samples if "depth" in s]
        depth = np.array([[1e3 * s["depth"]] for s in with_depth], float)
        self._series(entity(key, "depth"), with_depth, depth, ["depth (mm)"])
        for kind, names in (("twist", TWIST_SERIES), ("wrench", WRENCH_SERIES)):
            held = [f for f in frames if kind in f.get("command", {})]
            values = np.array([f["command"][kind] for f in held], float)
            self._series(entity(key, "command", kind), held, values, names)

    def _tree(self, key: str, scene: dict[str, Any], statuses: list[dict[str, Any]]) -> None:
        """The graph, its nodes' statuses after every tick that changed one, and the changes."""
        rr, stream = self.rr, self.stream
        nodes = list(scene.get("nodes", ()))
        known = {n["path"] for n in nodes}
        for record in statuses:  # a trace without a scene: the nodes its status records name
            if record["path"] not in known:
                known.add(record["path"])
                nodes.append({"path": record["path"], "name": record["path"].rsplit("/", 1)[-1]})
        if not nodes:
            return
        ids = [n["path"] for n in nodes]
        path = entity(key, "tree")
        edges = scene.get("edges") or _edges_from_paths(ids)
        positions = _tree_layout(ids, edges)
        nodes = [{**n, "position": positions[n["path"]]} for n in nodes]
        stream.log(path, rr.GraphEdges([tuple(e) for e in edges], graph_type="directed"), static=True)
        state = dict.fromkeys(ids, "INVALID")
        self._graph(path, nodes, state, 0.0)
        for index, record in enumerate(statuses):
            state[record["path"]] = record["new"]
            reason = f": {record['reason']}" if record.get("reason") else ""
            level = "ERROR" if record["new"] == "FAILURE" else "INFO"
            text = f"{record['path']} {record.get('old', '?')} -> {record['new']}{reason}"
            stream.set_time(TIMELINE, duration=record["t"])
            stream.log(entity(key, "tree", "log"), rr.TextLog(text, level=level))
            if index + 1 == len(statuses) or statuses[index + 1]["t"] != record["t"]:  # the tick's last change
                self._graph(path, nodes, state, record["t"])
        stream.reset_time()

    def _graph(self, path: str, nodes: list[dict[str, Any]], state: dict[str, str], at: float) -> None:
        """The nodes as they stand at `at`; `status` holds each node's status by name."""
        status = [state[n["path"]] for n in nodes]
        self.stream.set_time(TIMELINE, duration=at)
        self.stream.log(
            path,
            self.rr.GraphNodes(
                [n["path"] for n in nodes],
                positions=[n["position"] for n in nodes],
                labels=[n["name"] for n in nodes],
                colors=[STATUS_COLOURS[s] for s in status],
                radii=[RUNNING_RADIUS if s == "RUNNING" else IDLE_RADIUS for s in status],
            ),
            self.rr.AnyValues(status=status),
        )

    def _blackboard(self, key: str, changes: list[dict[str, Any]]) -> None:
        entries: dict[str, str] = {}
        for change in changes:
            for name in change.get("removed", ()):
                entries.pop(name, None)
            entries.update(change.get("set", {}))
            rows = "\n".join(f"| `{name}` | {_cell_text(text)} |" for name, text in sorted(entries.items()))
            self.stream.set_time(TIMELINE, duration=change["t"])
            table = f"| entry | value |\n|---|---|\n{rows}\n" if rows else "(empty)\n"
            self.stream.log(entity(key, "blackboard"), self.rr.TextDocument(table, media_type="text/markdown"))
        self.stream.reset_time()

    def _images(self, key: str, images: list[dict[str, Any]], frames: list[dict[str, Any]]) -> None:
        rr, stream = self.rr, self.stream
        for image in images:
            path = entity(key, "cell", "camera", image["camera"])
            pose, width, height = image["pose"], image["width"], image["height"]
            pixels = np.frombuffer(_pixels(image["rgb"], width * height * 3), np.uint8)
            stream.set_time(TIMELINE, duration=image["t"])
            stream.log(  # one row per frame: where the camera was, its pinhole, the pixels
                path,
                rr.Transform3D(translation=pose[:3], quaternion=_xyzw(pose)),
                rr.Pinhole(
                    image_from_camera=image["intrinsics"], resolution=[width, height], camera_xyz=rr.ViewCoordinates.RDF
                ),
                rr.Image(pixels.reshape(height, width, 3), color_model="RGB"),
            )
            # the world as the tick that took the frame left it (a leaf that locates the hole
            # reports it in that tick): the next frame record, else the last
            after = next((f for f in frames if f["t"] > image["t"] + 1e-12), frames[-1] if frames else None)
            points, labels = [], []
            for which in ("hole", "perceived"):
                if after is not None and which in after:
                    uv = _project(image, after[which][:3])
                    if uv is not None:
                        points.append(uv)
                        labels.append("true hole" if which == "hole" else "perceived hole")
            if points:
                colours = [(40, 180, 70) if label == "true hole" else (255, 0, 255) for label in labels]
                stream.log(path + "/holes", rr.Points2D(points, labels=labels, colors=colours, radii=4.0))
        stream.reset_time()

    def _outcome(self, key: str, seed: int, point: int | None, ends: list[dict[str, Any]]) -> None:
        if not ends:
            return
        end = ends[-1]
        values = {"seed": seed, "status": end["status"], "reason": end["reason"]}
        if point is not None:
            values["point"] = point
        self.stream.send_property(f"episode_{key.replace('-', '_')}", self.rr.AnyValues(**values))
        text = f"**{end['status']}** (seed {seed}{'' if point is None else f', point {point}'})\n\n{end['reason']}\n"
        self.stream.log(entity(key, "outcome"), self.rr.TextDocument(text, media_type="text/markdown"), static=True)

    def _layout(self, key: str, scene: dict[str, Any], sampled: bool, frames: list[dict[str, Any]]) -> Any:
        rrb = self.rrb
        views: list[Any] = []
        left: list[Any] = []
        if scene.get("geoms"):
            eye = None
            hole = next((f["hole"] for f in frames if "hole" in f), None)
            if hole is not None:  # the view opens on the hole, from the front and above
                target = np.asarray(hole[:3], float)
                eye = rrb.EyeControls3D(position=target + EYE_OFFSET, look_target=target, eye_up=[0.0, 0.0, 1.0])
            left.append(rrb.Spatial3DView(origin=entity(key, "cell"), name="cell", eye_controls=eye))
        left += [
            rrb.Spatial2DView(origin=entity(key, "cell", "camera", name), name=f"camera {name}")
            for name in scene.get("cameras", ())
        ]
        if left:
            views.append(rrb.Vertical(*left))
        views.append(
            rrb.Vertical(
                rrb.GraphView(origin=entity(key, "tree"), name="tree"),
                rrb.Horizontal(
                    rrb.TextDocumentView(origin=entity(key, "blackboard"), name="blackboard"),
                    rrb.TextDocumentView(origin=entity(key, "outcome"), name="outcome"),
                ),
                rrb.TextLogView(origin=entity(key, "tree", "log"), name="status changes"),
                row_shares=[3, 1, 1],
            )
        )
        if sampled:
            plots = [
                rrb.TimeSeriesView(origin=entity(key, "wrench", "force_norm"), name="|F| and the guard limit (N)"),
                rrb.TimeSeriesView(origin=entity(key, "wrench", "force"), name="force, tcp frame (N)"),
                rrb.TimeSeriesView(origin=entity(key, "wrench", "torque"), name="torque, tcp frame (N m)"),
                rrb.TimeSeriesView(origin=entity(key, "depth"), name="insertion depth (mm)"),
            ]
            for kind in ("twist", "wrench"):
                if any(kind in f.get("command", {}) for f in frames):
                    origin = entity(key, "command", kind)
                    plots.append(rrb.TimeSeriesView(origin=origin, name=f"commanded {kind}, world"))
            views.append(rrb.Vertical(*plots))
        shares = [2, 3, 2][-len(views) :]  # the tree the widest
        return rrb.Horizontal(*views, column_shares=shares, name=f"episode {key}")


def _why(exc: BaseException) -> str:
    return exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)


def _check_listening(url: str) -> None:
    """Refuse, before any work, a viewer URL nothing listens at (rerun-sdk would only say so
    when the recording is flushed, seconds after the batch)."""
    import socket
    from urllib.parse import urlsplit

    parts = urlsplit(url)
    if parts.hostname is None or parts.port is None:  # the scheme's default port: left to rerun-sdk
        return
    try:
        socket.create_connection((parts.hostname, parts.port), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        message = f"{url}: no Rerun viewer listening ({_why(exc)}); start one with `rerun`"
        raise InputError([Diagnostic("--rerun-connect", 0, 0, message)]) from None


def _shape(rr: Any, geom: dict[str, Any]) -> Any:
    """The Rerun archetype of a MuJoCo geom (sizes as MuJoCo gives them: half sizes, radius and
    half length), in the geom's frame."""
    shape, size, colour = geom["shape"], geom["size"], [_rgba(geom["rgba"])]
    if shape == "box":
        return rr.Boxes3D(half_sizes=[size], colors=colour, fill_mode="solid")
    if shape == "cylinder":
        return rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], colors=colour, fill_mode="solid")
    if shape == "capsule":  # Rerun's capsule starts at its origin and runs along +z; MuJoCo's is centred
        return rr.Capsules3D(
            lengths=[2 * size[1]], radii=[size[0]], translations=[[0, 0, -size[1]]], colors=colour, fill_mode="solid"
        )
    if shape in ("sphere", "ellipsoid"):
        halves = [size[0]] * 3 if shape == "sphere" else size
        return rr.Ellipsoids3D(half_sizes=[halves], colors=colour, fill_mode="solid")
    if shape == "plane":  # size 0: an infinite plane, drawn 1 m across
        halves = [size[0] or 0.5, size[1] or 0.5, 1e-4]
        return rr.Boxes3D(half_sizes=[halves], colors=colour, fill_mode="solid")
    vertices = np.asarray(geom["vertices"], float).reshape(-1, 3)
    triangles = np.asarray(geom["triangles"], np.uint32).reshape(-1, 3)
    return rr.Mesh3D(vertex_positions=vertices, triangle_indices=triangles, albedo_factor=colour[0])


def _pixels(text: str, size: int) -> bytes:
    """An image record's pixels, decompressed no further than the `size` its shape gives."""
    pixels = zlib.decompressobj().decompress(base64.b64decode(text, validate=True), size + 1)
    if len(pixels) != size:
        raise ValueError(f"an image record's pixels are not its width x height x 3 ({size:,} bytes)")
    return pixels


def _project(image: dict[str, Any], point: Sequence[float]) -> list[float] | None:
    """Pixel of a world point in a frame (optical frame: +z along the view); None behind it."""
    pose = image["pose"]
    w, x, y, z = pose[3:]
    rotation = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    local = rotation.T @ (np.asarray(point, float) - np.asarray(pose[:3], float))
    if local[2] <= 0:
        return None
    u, v, s = np.asarray(image["intrinsics"], float) @ local
    return [float(u / s), float(v / s)]


def _tree_layout(ids: list[str], edges: list[list[str]]) -> dict[str, list[float]]:
    """A tidy top-down drawing of the tree, as a behaviour-tree editor draws it: the leaves
    side by side in the file's order, each parent centred over its children, a row per depth.
    The edges must form a tree over `ids` no larger than a loaded tree can be (ValueError)."""
    if len(ids) > MAX_NODES:
        raise ValueError(f"a tree of {len(ids):,} nodes: a tree has at most {MAX_NODES:,}")
    known = set(ids)
    children: dict[str, list[str]] = defaultdict(list)
    parent_of: dict[str, str] = {}
    for edge in edges:
        if len(edge) != 2 or not all(node in known for node in edge):
            raise ValueError(f"the scene's edge {edge} joins nodes it does not name")
        parent, child = edge
        if child in parent_of:
            raise ValueError(f"the scene's node {child} has two parents")
        parent_of[child] = parent
        children[parent].append(child)
    positions: dict[str, list[float]] = {}
    next_leaf = 0
    for root in (node for node in ids if node not in parent_of):
        # depth first, iteratively: a node is placed once all its children are
        stack: list[tuple[str, int, bool]] = [(root, 0, False)]
        while stack:
            node, depth, expanded = stack.pop()
            if depth >= MAX_DEPTH:
                raise ValueError(f"the tree is nested deeper than {MAX_DEPTH} levels")
            below = children[node]
            if expanded or not below:
                if below:
                    x = (positions[below[0]][0] + positions[below[-1]][0]) / 2
                else:
                    x, next_leaf = next_leaf * NODE_SPACING[0], next_leaf + 1
                positions[node] = [x, depth * NODE_SPACING[1]]
                continue
            stack.append((node, depth, True))
            stack.extend((child, depth + 1, False) for child in reversed(below))
    if len(positions) != len(known):  # a node never reached from a root sits on a cycle
        raise ValueError("the scene's edges hold a cycle: not a tree")
    return positions


def _edges_from_paths(paths: list[str]) -> list[list[str]]:
    """Parent-child edges from node paths alone (a trace recorded without a scene): each node's
    parent is the longest other path it continues (`/a/b` of `/a/b/c` and of `/a/b@guard`)."""
    known = set(paths)
    edges = []
    for path in paths:
        cuts = (i for i in range(len(path) - 1, 0, -1) if path[i] in "/@")
        parent = next((path[:i] for i in cuts if path[:i] in known), None)
        if parent is not None:
            edges.append([parent, path])
    return edges


def _cell_text(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def rerun_from_trace(
    trace: str | Path, save: str | Path | None, connect: str | None = None, seed: int | None = None
) -> int:
    """A recording of every episode of a trace (either form), or of those with `seed`;
    returns how many episodes. Each episode is logged when its last record (`episode`) is read
    and then let go: a trace is written an episode at a time, so only one is held."""
    from pegbt.trees.results.results_schema import loads, trace_record_problem
    from pegbt.trees.results.trace_file import trace_text

    text = trace_text(trace)
    header: dict[str, Any] = {}
    open_episodes: dict[tuple[int | None, int], list[dict[str, Any]]] = {}
    logged = 0
    with contextlib.ExitStack() as stack:
        log: RerunLog | None = None

        def add(key: tuple[int | None, int], records: list[dict[str, Any]]) -> None:
            nonlocal log, logged
            if log is None:  # opened at the first episode: a trace without one makes no file
                name = f"{Path(str(header.get('tree', 'pegbt'))).stem} on {header.get('cell', '?')}"
                log = stack.enter_context(RerunLog(name, save, connect))
            try:
                log.add(records, key[0])
            except (ValueError, KeyError, IndexError, zlib.error) as exc:  # records that fit their schema, not the tree
                why = f"a record lacks {exc}" if isinstance(exc, KeyError) else str(exc)
                raise InputError([Diagnostic(str(trace), 0, 0, f"episode {key[1]}: {why}")]) from None
            logged += 1

        lines = text.splitlines()
        for number, line in enumerate(lines, 1):
            try:
                record = loads(line)
            except ValueError:
                if number == len(lines) and not text.endswith("\n"):
                    break  # cut off mid-write: the episodes before it are whole
                raise InputError([Diagnostic(str(trace), number, 1, "not a trace record")]) from None
            problem = trace_record_problem(record)
            if problem:
                raise InputError([Diagnostic(str(trace), number, 1, f"not a trace record: {problem}")])
            if record.get("type") == "run":
                header = record
            elif "seed" in record and seed in (None, record["seed"]):
                key = (record.get("point"), record["seed"])
                open_episodes.setdefault(key, []).append(record)
                if record.get("type") == "episode":
                    add(key, open_episodes.pop(key))
        for key, records in open_episodes.items():  # cut off before its end: what it has
            add(key, records)
        if not logged:
            raise InputError([Diagnostic(str(trace), 0, 0, "holds no episode" + ("" if seed is None else f" {seed}"))])
    return logged


class _EpisodeSink:
    """`RerunLog.sink`."""

    def __init__(self, log: RerunLog, points: Grid | None, drop: bool) -> None:
        self.log, self.points, self.drop = log, points, drop

    def add(self, episode: EpisodeResult) -> None:
        point = self.points.place(episode.grid) if self.points and episode.grid else None
        self.log.add(episode_records(episode), point)
        if self.drop:
            episode.trace = []
