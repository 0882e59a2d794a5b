"""Cameras in the cell (002 sec. 2): `sensors.cameras` parsed with file:line:col errors, the
`camera` capability only where a cell has one, frames rendered on demand with metric depth that
back-projects onto the part's true surface, and a tree that needs a camera refused on a cell
without one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pegbt.core.diagnostics import InputError
from pegbt.core.pose import Pose
from pegbt.sim import cell_capabilities, load_cell
from pegbt.sim.cellfile import load_cell_config
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.runs.cell_choice import open_cell

CELL = """\
pegcell: 1
name: with_camera
fixture:
  kind: large_hole
  hole: {shape: round, size: "38 mm", depth: "40 mm"}
  size: ["110 mm", "110 mm"]
peg: {size: "36 mm"}
success: {depth: "38 mm"}
sensors:
  perception: {kind: camera}
  cameras:
CAMERAS"""
GOOD = """\
    - position: ["500 mm", "-120 mm", "420 mm"]
      target: ["500 mm", "0 mm", "100 mm"]
      resolution: [160, 120]
      fovy: "30 deg"
"""
TREE = str(Path(__file__).resolve().parents[2] / "trees" / "vision_adjust_insertion.yaml")
CLEAN = {"sensors.cameras": [{"position": [0.5, -0.12, 0.42], "target": [0.5, 0, 0.1], "resolution": [160, 120],
                              "fovy": "30 deg", "depth_noise": 0, "rgb_noise": 0}]}  # fmt: skip


def _errors(tmp_path, cameras: str) -> list[str]:
    path = tmp_path / "cell.yaml"
    path.write_text(CELL.replace("CAMERAS", cameras))
    with pytest.raises(InputError) as info:
        load_cell_config(path)
    return [str(d).replace(str(tmp_path), "DIR") for d in info.value.diagnostics]


def test_a_camera_loads_and_makes_the_camera_capability(tmp_path):
    path = tmp_path / "cell.yaml"
    path.write_text(CELL.replace("CAMERAS", GOOD))
    config = load_cell_config(path)
    (camera,) = config.cameras
    assert (camera.width, camera.height, camera.mount) == (160, 120, "fixed")
    assert camera.fovy == pytest.approx(np.radians(30.0))
    assert config.perception.kind == "camera"
    assert "camera" in cell_capabilities(config)
    assert "camera" not in cell_capabilities(load_cell_config("round_hole"))


def test_camera_errors_point_where_the_file_wrote_them(tmp_path):
    bad = GOOD.replace('fovy: "30 deg"', 'fovy: "30 deg"\n      mount: elbow\n      depth_range: ["2 m", "1 m"]')
    bad = bad.replace("target", "targte")
    assert _errors(tmp_path, bad) == [
        "DIR/cell.yaml:13:7: sensors.cameras: unknown parameter 'targte' (did you mean 'target'?)",
        "DIR/cell.yaml:16:14: sensors.cameras: mount: 'elbow' is not one of fixed, wrist",
    ]
    assert _errors(tmp_path, GOOD.replace('fovy: "30 deg"', 'depth_range: ["2 m", "1 m"]')) == [
        "DIR/cell.yaml:15:20: depth_range: near 2 m is not below far 1 m"
    ]
    one = "DIR/cell.yaml:16:7: cameras: one camera per cell so far (the `camera` capability)"
    assert _errors(tmp_path, GOOD + GOOD) == [one]
    assert _errors(tmp_path, "    []\n") == ["DIR/cell.yaml:10:22: perception kind camera needs a camera"]


def test_frames_are_rendered_on_demand_with_metric_depth_on_the_true_surface():
    cell = load_cell("large_hole", {**CLEAN, "random.hole_tilt": ["4 deg", "4 deg"]})
    episode = cell.episode(3)
    try:
        camera = episode.capabilities["camera"]
        assert camera._renderer is None  # nothing rendered until a leaf asks
        tcp = episode.capabilities["arm"].tcp_pose()
        episode.set_tcp_pose(Pose(tcp.position + np.array([0.0, 0.08, 0.06]), tcp.quaternion))
        frame = camera.frame()
        assert frame.rgb.shape == (120, 160, 3) and frame.rgb.dtype == np.uint8
        assert frame.depth.shape == (120, 160)
        assert np.allclose(frame.pose.position, [0.5, -0.12, 0.42])
        assert frame.pose.z_axis @ (np.array([0.5, 0.0, 0.1]) - frame.pose.position) > 0  # +z along the view
        # pixels back-projected with the intrinsics and the pose land on the true top face
        hole = episode.task.true_hole_pose()
        vs, us = np.nonzero(frame.depth > 0)
        z = frame.depth[vs, us]
        k = frame.intrinsics
        points = np.column_stack([(us - k[0, 2]) * z / k[0, 0], (vs - k[1, 2]) * z / k[1, 1], z])
        local = (points @ frame.pose.rotation.T + frame.pose.position - hole.position) @ hole.rotation
        on_top = (np.abs(local[:, 2]) < 0.002) & (np.hypot(local[:, 0], local[:, 1]) > 0.025)
        assert on_top.sum() > 2000
        # the tilted face included; the few beyond are the pixels at the plate's edges, on its sides
        assert np.percentile(np.abs(local[on_top, 2]), 98) < 1e-5
        assert (local[:, 2] < -0.01).sum() > 100  # and the bore is seen, deeper
        again = camera.frame()
        assert np.array_equal(again.depth, frame.depth)  # no noise in this cell: the same scene, the same depth
    finally:
        episode.close()
    assert camera._renderer is None


def test_a_wrist_camera_moves_with_the_peg():
    camera = {"mount": "wrist", "position": [0.05, 0, 0.1], "target": [0, 0, -0.05], "resolution": [32, 24]}
    wrist = {"sensors.cameras": [camera]}
    episode = load_cell("large_hole", wrist).episode(0)
    try:
        camera, arm = episode.capabilities["camera"], episode.capabilities["arm"]
        before = camera.frame().pose
        tcp = arm.tcp_pose()
        episode.set_tcp_pose(Pose(tcp.position + np.array([0.0, 0.0, 0.03]), tcp.quaternion))
        after = camera.frame().pose
        assert np.allclose(after.position - before.position, [0.0, 0.0, 0.03], atol=1e-6)
        assert np.allclose(before.position, tcp.transform_point(np.array([0.05, 0, 0.1])), atol=1e-6)
    finally:
        episode.close()


def test_a_tree_that_needs_a_camera_is_refused_on_a_cell_without_one():
    tree = load_tree(TREE)
    with pytest.raises(InputError) as refused:
        run_episode(tree, open_cell("round_hole"), 0)
    assert [str(d) for d in refused.value.diagnostics] == [
        f"{TREE}:18:7: LocateHole needs an RGB-D camera, but cell 'round_hole' has none"
    ]


def test_a_camera_cell_has_no_hole_estimate_until_a_leaf_provides_one():
    episode = load_cell("large_hole").episode(0)
    try:
        assert "perception" not in episode.capabilities and "camera" in episode.capabilities
    finally:
        episode.close()
