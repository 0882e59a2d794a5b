"""The visual-servo workflow of 002 Fig. 2 on one RGB-D frame: detect the hole region, fit its
circle (sec. 2.2), take the normal of the surface round it from depth (sec. 2.3), and place the
hole frame on that surface.

The Hough fit votes on whole pixels (about a millimetre here) and sees an ellipse where the
camera looks obliquely, so its circle is refined in metres: the pixels near it whose depth lies
behind the surface are the bore, the rays through the bore's outline meet the surface plane on
the rim, and a least-squares circle through those rim points gives the centre and diameter."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import Pose, quat_between
from pegbt.core.rgbd import RGBDFrame
from pegbt.skills.vision.circle import Circle, fit_circle
from pegbt.skills.vision.detect import detect_holes
from pegbt.skills.vision.normal import back_project, local_normals, plane_normal, principal_normal
from pegbt.skills.vision.opencv import cv2

ANNULUS = (1.2, 2.2)  # the surface round the hole, in radii of the fitted circle
PLANE_TOLERANCE = 0.002  # m: annulus points farther off the surface belong to something else (the peg)
BEHIND = 0.001  # m: a pixel this far behind the surface is in the bore


@dataclass(frozen=True)
class HoleLocation:
    """A located hole: the `hole` frame in world (+z out of the hole), its diameter (m), the
    circle in the image, and a confidence in [0, 1] (the circle's edge support times the share
    of the surrounding points that lie on one plane)."""

    pose: Pose
    diameter: float
    circle: Circle
    confidence: float


class NotFound(Exception):
    """No hole in the frame, with the reason."""


def _surface(frame: RGBDFrame, circle: Circle) -> tuple[np.ndarray, np.ndarray, float]:
    """The annulus round `circle`: its mask, a point on its plane and the share of its points
    within PLANE_TOLERANCE of that plane (after one refit without the others)."""
    rows, cols = frame.depth.shape
    vs, us = np.mgrid[0:rows, 0:cols]
    distance = np.hypot(us - circle.u, vs - circle.v)
    mask = (distance >= ANNULUS[0] * circle.radius) & (distance <= ANNULUS[1] * circle.radius) & (frame.depth > 0)
    if mask.sum() < 20:
        raise NotFound("too little depth round the circle")
    points = back_project(frame.depth, frame.intrinsics, us[mask], vs[mask])
    keep = np.ones(len(points), dtype=bool)
    for _ in range(2):  # fit, drop what lies off the plane, fit again
        normal = plane_normal(points[keep])
        offset = np.abs((points - points[keep].mean(axis=0)) @ normal)
        keep = offset < PLANE_TOLERANCE
        if keep.sum() < 20:
            raise NotFound("no plane round the circle")
    on_plane = mask.copy()
    on_plane[mask] = keep
    return on_plane, points[keep].mean(axis=0), float(keep.mean())


def locate_hole(frame: RGBDFrame, diameter: tuple[float, float]) -> HoleLocation:
    """The hole in `frame` whose diameter lies in `diameter` (m, low and high), the most
    confident when there are several; raises NotFound with the reason when there is none."""
    seen = frame.depth[frame.depth > 0]
    if seen.size == 0:
        raise NotFound("the camera sees nothing within its depth range")
    focal = frame.intrinsics[1, 1]
    near, far = np.percentile(seen, [2, 98])
    radius_px = (focal * diameter[0] / 2 / far, focal * diameter[1] / 2 / near)
    regions = detect_holes(frame.depth, frame.intrinsics, 0.5 * radius_px[0], 1.3 * radius_px[1])
    if not regions:
        raise NotFound("no hole region in the depth image")
    grey = cv2().cvtColor(frame.rgb, cv2().COLOR_RGB2GRAY)
    best: HoleLocation | None = None
    reasons = []
    for region in regions:
        circle = fit_circle(grey, region)
        if circle is None:
            reasons.append("no circle fits a region")
            continue
        try:
            mask, point, inliers = _surface(frame, circle)
        except NotFound as exc:
            reasons.append(str(exc))
            continue
        normal = principal_normal(local_normals(frame.depth, frame.intrinsics, mask))
        try:
            centre, size = _rim_circle(frame, circle, normal, point)
        except NotFound as exc:
            reasons.append(str(exc))
            continue
        if not diameter[0] <= size <= diameter[1]:
            reasons.append(f"a {size * 1e3:.1f} mm circle, outside the diameters sought")
            continue
        location = HoleLocation(_world_pose(frame, centre, normal), size, circle, circle.support * inliers)
        if best is None or location.confidence > best.confidence:
            best = location
    if best is None:
        raise NotFound("; ".join(dict.fromkeys(reasons)))
    return best


def _rays(intrinsics: np.ndarray, us: np.ndarray, vs: np.ndarray) -> np.ndarray:
    """Directions (n, 3) in the optical frame through pixels (us, vs), z = 1."""
    pixels = np.column_stack([us, vs, np.ones(len(us))])
    return np.linalg.solve(intrinsics, pixels.T).T


def _rim_circle(frame: RGBDFrame, circle: Circle, normal: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, float]:
    """The hole's centre (optical frame) and diameter from the bore's outline near `circle`,
    carried onto the surface plane (`normal`, `point`) and fitted with a circle (Kasa's
    algebraic least squares, then again without the points more than a millimetre off)."""
    cv = cv2()
    rows, cols = frame.depth.shape
    vs, us = np.mgrid[0:rows, 0:cols]
    near = np.hypot(us - circle.u, vs - circle.v) <= 1.5 * circle.radius
    rays = _rays(frame.intrinsics, us.ravel(), vs.ravel()).reshape(rows, cols, 3)
    behind = near & ((frame.depth == 0) | ((rays * frame.depth[..., None]) @ normal - point @ normal < -BEHIND))
    bore = behind.astype(np.uint8)
    outline = (bore - cv.erode(bore, np.ones((3, 3), np.uint8))).astype(bool)
    if outline.sum() < 12:
        raise NotFound("no bore behind the surface at the circle")
    ray = rays[outline]
    rim = ray * ((normal @ point) / (ray @ normal))[:, None]  # on the surface plane
    x = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    axes = np.column_stack([x, np.cross(normal, x)])
    flat = (rim - point) @ axes
    keep = np.ones(len(flat), dtype=bool)
    for _ in range(2):
        a = np.column_stack([2 * flat[keep], np.ones(keep.sum())])
        solution = np.linalg.lstsq(a, (flat[keep] ** 2).sum(axis=1), rcond=None)[0]
        middle, radius = solution[:2], float(np.sqrt(solution[2] + solution[:2] @ solution[:2]))
        keep = np.abs(np.linalg.norm(flat - middle, axis=1) - radius) < 0.001
        if keep.sum() < 12:
            raise NotFound("the bore's outline is no circle")
    return point + axes @ middle, 2.0 * radius


def _world_pose(frame: RGBDFrame, centre: np.ndarray, normal: np.ndarray) -> Pose:
    """The hole frame in world from its centre and normal in the optical frame: +z the normal
    (out of the hole, towards the camera), turned from world z by the least rotation (a round
    hole has no x of its own)."""
    axis = frame.pose.rotation @ normal
    return Pose(frame.pose.transform_point(centre), quat_between(np.array([0.0, 0.0, 1.0]), axis))
