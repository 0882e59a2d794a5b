"""The hole's normal from depth (002 sec. 2.3): the depth of the region round the fitted circle
back-projected to a point cloud with the camera intrinsics, a least-squares plane fitted in the
neighbourhood of each point (its normal is the point's normal), and the principal component of
all those normals as the hole's normal. numpy only (open3d does not import here)."""

from __future__ import annotations

import numpy as np


def back_project(depth: np.ndarray, intrinsics: np.ndarray, us: np.ndarray, vs: np.ndarray) -> np.ndarray:
    """Points (n, 3) in the camera's optical frame (+z along the view) of pixels (us, vs)."""
    z = depth[vs, us]
    fx, fy, cx, cy = intrinsics[0, 0], intrinsics[1, 1], intrinsics[0, 2], intrinsics[1, 2]
    return np.column_stack([(us - cx) * z / fx, (vs - cy) * z / fy, z])


def plane_normal(points: np.ndarray) -> np.ndarray:
    """The unit normal of the least-squares plane through `points` (the direction of least
    spread), facing the camera at the origin."""
    centred = points - points.mean(axis=0)
    normal = np.linalg.svd(centred, full_matrices=False)[2][-1]
    return normal if normal @ points.mean(axis=0) < 0 else -normal


def local_normals(
    depth: np.ndarray, intrinsics: np.ndarray, mask: np.ndarray, half: int = 6, step: int = 4
) -> np.ndarray:
    """One normal per sampled pixel of `mask` (every `step`-th row and column): the plane of
    the valid points of `mask` in its (2 half + 1)^2 neighbourhood, where it holds enough."""
    normals = []
    rows, cols = depth.shape
    for v in range(half, rows - half, step):
        for u in range(half, cols - half, step):
            if not mask[v, u]:
                continue
            window = mask[v - half : v + half + 1, u - half : u + half + 1]
            if window.sum() < window.size * 0.6:
                continue
            vs, us = np.nonzero(window)
            normals.append(plane_normal(back_project(depth, intrinsics, us + u - half, vs + v - half)))
    return np.array(normals).reshape(-1, 3)


def principal_normal(normals: np.ndarray) -> np.ndarray:
    """The principal component of the normals (the leading eigenvector of their second moment,
    so opposite signs agree), facing the camera (-z in the optical frame)."""
    moment = normals.T @ normals / len(normals)
    normal = np.linalg.eigh(moment)[1][:, -1]
    return normal if normal[2] < 0 else -normal
