"""The hole-region detector that stands where 002 puts YOLOv7-tiny (sec. 2.1): a classical one,
on depth. No trained detector runs offline here, and a bore is what depth shows best: a region
behind the surface around it, whatever the lighting or the part's colour. The dominant plane of
the point cloud (RANSAC, then least squares on its inliers) is the part's face; connected regions
of pixels lying behind it by more than a step, of a plausible size and round enough, are the
candidate holes, each returned as a box as a detector's would be."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pegbt.skills.vision.normal import back_project, plane_normal
from pegbt.skills.vision.opencv import cv2

RANSAC_TRIES = 60
RANSAC_TOLERANCE = 0.0015  # m from the plane that counts as on it


@dataclass(frozen=True)
class Region:
    """A detected hole region: its bounding box in pixels (x, y, width, height, as a detector's
    box), its area and how round it is (4 pi area / perimeter^2: 1 for a disc)."""

    x: int
    y: int
    width: int
    height: int
    area: float
    roundness: float


def dominant_plane(points: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """The plane (unit normal facing the camera, a point on it) that most of `points` lie on:
    the best of RANSAC_TRIES three-point planes, refitted by least squares on its inliers."""
    best = np.zeros(len(points), dtype=bool)
    for _ in range(RANSAC_TRIES):
        a, b, c = points[rng.choice(len(points), 3, replace=False)]
        normal = np.cross(b - a, c - a)
        if np.linalg.norm(normal) < 1e-12:
            continue
        normal /= np.linalg.norm(normal)
        inliers = np.abs((points - a) @ normal) < RANSAC_TOLERANCE
        if inliers.sum() > best.sum():
            best = inliers
    if best.sum() < 3:
        raise ValueError("no plane in the depth image")
    return plane_normal(points[best]), points[best].mean(axis=0)


def detect_holes(
    depth: np.ndarray,
    intrinsics: np.ndarray,
    min_radius_px: float,
    max_radius_px: float,
    min_step: float = 0.003,
    min_roundness: float = 0.6,
) -> list[Region]:
    """The candidate hole regions of a metric depth image (0: nothing seen), roundest first.
    `min_step` is how far (m) behind the face a pixel must lie to belong to a bore."""
    cv = cv2()
    rows, cols = depth.shape
    vs, us = np.mgrid[0:rows, 0:cols]
    seen = depth > 0
    if seen.sum() < 3:
        return []
    sample = seen & (vs % 3 == 0) & (us % 3 == 0)  # a ninth of the pixels find the plane as well
    # a fixed stream: the detector is a deterministic function of the frame
    normal, point = dominant_plane(back_project(depth, intrinsics, us[sample], vs[sample]), np.random.default_rng(0))
    points = back_project(depth, intrinsics, us[seen], vs[seen])
    behind = np.zeros(depth.shape, dtype=np.uint8)
    behind[seen] = (points - point) @ normal < -min_step  # the normal faces the camera
    count, labels, stats, _ = cv.connectedComponentsWithStats(behind, connectivity=8)
    regions = []
    for label in range(1, count):
        x, y, w, h, area = (int(v) for v in stats[label])
        if not min_radius_px <= math.sqrt(area / math.pi) <= max_radius_px:
            continue
        contours, _ = cv.findContours((labels == label).astype(np.uint8), cv.RETR_EXTERNAL, cv.CHAIN_APPROX_NONE)
        roundness = 4 * math.pi * area / max(cv.arcLength(contours[0], True), 1.0) ** 2
        if roundness >= min_roundness:
            regions.append(Region(x, y, w, h, float(area), float(roundness)))
    return sorted(regions, key=lambda r: -r.roundness)
