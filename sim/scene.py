"""The parts of a MuJoCo episode as a viewer draws them: each body's geoms (boxes, cylinders,
capsules, spheres, ellipsoids, planes, meshes) in the body's frame, read from the episode's own
compiled model (after the seeded randomisation moved the hole), and the world poses of the
bodies that move. Plain lists and numbers, so that they go into a trace as they are and a
recording can be rebuilt from the trace alone (pegbt.trees.watching.scene_trace, pegbt.trees.watching.rerun_log)."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

# Rounding of what a viewer reads: 0.1 um and 1e-7 of a unit quaternion are far below a pixel,
# and short numbers keep the trace small (the physics is never rounded).
POSITION_DIGITS = 7
SHAPES = {
    mujoco.mjtGeom.mjGEOM_PLANE: "plane",
    mujoco.mjtGeom.mjGEOM_SPHERE: "sphere",
    mujoco.mjtGeom.mjGEOM_CAPSULE: "capsule",
    mujoco.mjtGeom.mjGEOM_ELLIPSOID: "ellipsoid",
    mujoco.mjtGeom.mjGEOM_CYLINDER: "cylinder",
    mujoco.mjtGeom.mjGEOM_BOX: "box",
    mujoco.mjtGeom.mjGEOM_MESH: "mesh",
}


def numbers(values: np.ndarray) -> list[float]:
    """`values` flat, rounded for a viewer."""
    return np.round(np.ravel(values).astype(float), POSITION_DIGITS).tolist()


def body_name(model: mujoco.MjModel, body: int) -> str:
    return mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body) or f"body{body}"


def drawn_bodies(model: mujoco.MjModel) -> list[int]:
    """The bodies with a geom a viewer draws (MuJoCo's default visible groups 0-2)."""
    return sorted({int(model.geom_bodyid[g]) for g in range(model.ngeom) if model.geom_group[g] <= 2})


def moving_bodies(model: mujoco.MjModel, bodies: list[int]) -> list[int]:
    """Those of `bodies` not welded to the world (a joint or a mocap body somewhere above them)."""
    return [b for b in bodies if model.body_weldid[b] != 0 or model.body_mocapid[b] >= 0]


def geoms(model: mujoco.MjModel) -> list[dict[str, Any]]:
    """Every drawn geom: its body, shape, MuJoCo size, pose in the body frame (x y z, w x y z),
    colour (rgba 0-1) and, for a mesh, its vertices and triangles in the geom frame."""
    drawn = []
    for g in range(model.ngeom):
        shape = SHAPES.get(mujoco.mjtGeom(int(model.geom_type[g])))
        if shape is None or model.geom_group[g] > 2:
            continue
        geom: dict[str, Any] = {
            "body": body_name(model, int(model.geom_bodyid[g])),
            "shape": shape,
            "size": numbers(model.geom_size[g]),
            "pose": numbers(np.concatenate([model.geom_pos[g], model.geom_quat[g]])),
            "rgba": numbers(_colour(model, g)),
        }
        if shape == "mesh":
            mesh = int(model.geom_dataid[g])
            start, count = int(model.mesh_vertadr[mesh]), int(model.mesh_vertnum[mesh])
            faces, nfaces = int(model.mesh_faceadr[mesh]), int(model.mesh_facenum[mesh])
            geom["vertices"] = numbers(model.mesh_vert[start : start + count])
            geom["triangles"] = [int(i) for i in np.ravel(model.mesh_face[faces : faces + nfaces])]
        drawn.append(geom)
    return drawn


def _colour(model: mujoco.MjModel, geom: int) -> np.ndarray:
    """The geom's colour: its material's when it has one and its own rgba is MuJoCo's default."""
    material = int(model.geom_matid[geom])
    if material >= 0 and np.allclose(model.geom_rgba[geom], [0.5, 0.5, 0.5, 1.0]):
        return np.asarray(model.mat_rgba[material])
    return np.asarray(model.geom_rgba[geom])


def body_poses(data: mujoco.MjData, bodies: list[int]) -> list[list[float]]:
    """The world pose of each of `bodies` now: x y z, w x y z."""
    return [numbers(np.concatenate([data.xpos[b], data.xquat[b]])) for b in bodies]
