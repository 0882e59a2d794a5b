"""Hole localisation (002 sec. 2) on a frame made analytically: a tilted plate with a round bore
seen by a pinhole camera. The normal from PCA of local plane normals (sec. 2.3), the detector and
the Hough circle (sec. 2.2) must give back the plate's pose."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pegbt.core.pose import Pose, quat_from_tilt
from pegbt.core.rgbd import RGBDFrame
from pegbt.skills.vision.locate import NotFound, locate_hole
from pegbt.skills.vision.normal import back_project, local_normals, plane_normal, principal_normal

pytest.importorskip("cv2")

WIDTH, HEIGHT, FOCAL = 320, 240, 450.0
K = np.array([[FOCAL, 0, (WIDTH - 1) / 2], [0, FOCAL, (HEIGHT - 1) / 2], [0, 0, 1.0]])


def _frame(hole: Pose, diameter: float, noise: float = 0.0, seed: int = 0) -> RGBDFrame:
    """A camera at the world origin looking down world -z (optical +z), a plate through `hole`
    normal to its z axis with a bore of `diameter`, 30 mm deep with a floor; ray-cast per pixel."""
    camera = Pose(np.zeros(3), np.array([0.0, 1.0, 0.0, 0.0]))  # half a turn about x: optical +z is world -z
    vs, us = np.mgrid[0:HEIGHT, 0:WIDTH]
    rays = np.stack([(us - K[0, 2]) / FOCAL, (vs - K[1, 2]) / FOCAL, np.ones_like(us, float)], axis=-1)
    world_rays = rays @ camera.rotation.T
    normal, origin = hole.z_axis, hole.position
    t_top = (origin @ normal) / (world_rays @ normal)
    top = world_rays * t_top[..., None]
    radial = np.linalg.norm((top - origin) - ((top - origin) @ normal)[..., None] * normal, axis=-1)
    inside = radial < diameter / 2
    floor = origin - 0.03 * normal
    t_floor = (floor @ normal) / (world_rays @ normal)
    depth = np.where(inside, t_floor, t_top)  # the optical z of a point is its ray parameter (z = 1 rays)
    rng = np.random.default_rng(seed)
    depth = depth + noise * rng.standard_normal(depth.shape)
    rgb = np.where(inside[..., None], 40, 150).astype(np.uint8).repeat(3, axis=-1)
    return RGBDFrame(rgb, depth, K, camera, 0.0)


def test_pca_of_local_normals_gives_the_plane_normal():
    hole = Pose(np.array([0.01, -0.005, -0.35]), quat_from_tilt(math.radians(6.0), 0.7))
    frame = _frame(hole, 0.0)  # no bore: all plate
    mask = np.ones(frame.depth.shape, bool)
    normals = local_normals(frame.depth, K, mask)
    assert len(normals) > 1000
    normal = frame.pose.rotation @ principal_normal(normals)
    assert math.degrees(math.acos(normal @ hole.z_axis)) < 0.01
    vs, us = np.nonzero(mask)
    assert frame.pose.rotation @ plane_normal(back_project(frame.depth, K, us, vs)) == pytest.approx(hole.z_axis)


@pytest.mark.parametrize(("diameter", "tilt"), [(0.038, 0.0), (0.038, 4.0), (0.02, 3.0)])
def test_the_hole_is_located_within_a_fraction_of_its_clearance(diameter, tilt):
    hole = Pose(np.array([0.012, 0.008, -0.34]), quat_from_tilt(math.radians(tilt), 2.0))
    located = locate_hole(_frame(hole, diameter, noise=0.0003), (0.5 * diameter, 1.5 * diameter))
    assert np.linalg.norm(located.pose.position - hole.position) < 3e-4
    assert math.degrees(math.acos(located.pose.z_axis @ hole.z_axis)) < 0.5
    assert located.diameter == pytest.approx(diameter, abs=0.0015)
    assert 0.5 < located.confidence <= 1.0


def test_no_hole_of_the_sizes_sought_is_an_error_with_the_reason():
    hole = Pose(np.array([0.0, 0.0, -0.34]), np.array([1.0, 0.0, 0.0, 0.0]))
    with pytest.raises(NotFound, match="no hole region"):
        locate_hole(_frame(hole, 0.038), (0.004, 0.008))
    with pytest.raises(NotFound, match="sees nothing"):
        locate_hole(RGBDFrame(np.zeros((8, 8, 3), np.uint8), np.zeros((8, 8)), K, hole, 0.0), (0.01, 0.05))
