"""MjSpec builders for fixtures (plates with holes) and pegs, from `sim.config` parameters.

Holes are walls of convex boxes (DESIGN 6: meshes collide by their convex hull, so a bore must
be built from convex pieces). A fixture is one plate: every hole owns a square cell of the plate,
and the rest of the plate is filled with boxes around those cells.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from sim.config import FixtureConfig, HoleConfig, PegConfig

WALL = 0.006  # m of material between a bore (or its key slot) and its cell's edge
FIXTURE_RGBA = (0.62, 0.64, 0.68, 1.0)
PEG_RGBA = (0.85, 0.45, 0.15, 1.0)


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in the fixture frame, unless `yaw` turns it about z."""

    centre: tuple[float, float, float]
    half: tuple[float, float, float]
    yaw: float = 0.0


def cell_half(hole: HoleConfig) -> float:
    """Half side of the square cell a hole occupies in its plate."""
    reach = hole.size / 2 + (hole.key_depth if hole.key_width > 0 else 0.0)
    return reach + WALL


def _slab(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float) -> Box:
    return Box(((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2), ((x1 - x0) / 2, (y1 - y0) / 2, (z1 - z0) / 2))


def _round_walls(hole: HoleConfig, boxes: int) -> list[Box]:
    """A bore of radius R as `boxes` boxes whose inner faces are tangent to the circle; each box
    reaches out to the cell's square edge. With half-width R tan(pi/N) neighbours meet exactly at
    their inner corners; a little more hides the seam inside the neighbour."""
    radius = hole.size / 2
    half_cell = cell_half(hole)
    half_width = radius * math.tan(math.pi / boxes) * 1.02
    slot = hole.key_width / 2 if hole.key_width > 0 else None
    walls: list[Box] = []
    slot_reach = 0.0
    for k in range(boxes):
        angle = 2 * math.pi * k / boxes
        c, s = math.cos(angle), math.sin(angle)
        outer = half_cell / max(abs(c), abs(s))
        corners_y = [r * s + d * c for r in (radius, outer) for d in (-half_width, half_width)]
        if slot is not None and c > 0 and min(corners_y) < slot and max(corners_y) > -slot:
            slot_reach = max(slot_reach, max(abs(y) for y in corners_y))
            continue
        mid = (radius + outer) / 2
        walls.append(
            Box((mid * c, mid * s, -hole.depth / 2), ((outer - radius) / 2, half_width, hole.depth / 2), angle)
        )
    if slot is not None:
        walls += _slot_walls(hole, slot, slot_reach, half_cell)
    return [Box((b.centre[0] + hole.x, b.centre[1] + hole.y, b.centre[2]), b.half, b.yaw) for b in walls]


def _slot_walls(hole: HoleConfig, slot: float, reach: float, half_cell: float) -> list[Box]:
    """Side walls and back wall of a key slot along the hole's +x, replacing the ring boxes the
    slot cut away. Their inner ends sit on the bore circle at the slot edge, so they never
    narrow the bore."""
    radius = hole.size / 2
    start = math.sqrt(radius**2 - slot**2)
    back = radius + hole.key_depth
    z0, z1 = -hole.depth, 0.0
    return [
        _slab(start, half_cell, slot, max(reach, slot + WALL), z0, z1),
        _slab(start, half_cell, -max(reach, slot + WALL), -slot, z0, z1),
        _slab(back, half_cell, -slot, slot, z0, z1),
    ]


def _square_walls(hole: HoleConfig) -> list[Box]:
    a, c = hole.size / 2, cell_half(hole)
    z0 = -hole.depth
    local = [
        _slab(a, c, -c, c, z0, 0.0),
        _slab(-c, -a, -c, c, z0, 0.0),
        _slab(-a, a, a, c, z0, 0.0),
        _slab(-a, a, -c, -a, z0, 0.0),
    ]
    return [Box((b.centre[0] + hole.x, b.centre[1] + hole.y, b.centre[2]), b.half) for b in local]


def _filler(fixture: FixtureConfig, depth: float) -> list[Box]:
    """The plate minus the holes' cells, as rectangles: cut the plate into x-strips at every
    cell edge, then fill each strip where no cell covers it."""
    hx, hy = fixture.size_x / 2, fixture.size_y / 2
    cells = [(h.x - cell_half(h), h.x + cell_half(h), h.y - cell_half(h), h.y + cell_half(h)) for h in fixture.holes]
    xs = sorted({-hx, hx, *(v for c in cells for v in c[:2])})
    boxes = []
    for x0, x1 in itertools.pairwise(xs):
        blocked = sorted((c[2], c[3]) for c in cells if c[0] < (x0 + x1) / 2 < c[1])
        y = -hy
        for y0, y1 in [*blocked, (hy, hy)]:
            if y0 > y:
                boxes.append(_slab(x0, x1, y, y0, -depth, 0.0))
            y = max(y, y1)
    return boxes


def fixture_boxes(fixture: FixtureConfig) -> list[Box]:
    depth = max(h.depth for h in fixture.holes)
    boxes = _filler(fixture, depth)
    for hole in fixture.holes:
        boxes += _round_walls(hole, fixture.ring_boxes) if hole.shape == "round" else _square_walls(hole)
        if hole.depth < depth:  # a shallower hole gets its own bottom
            c = cell_half(hole)
            boxes.append(_slab(hole.x - c, hole.x + c, hole.y - c, hole.y + c, -depth, -hole.depth))
    boxes.append(
        _slab(
            -fixture.size_x / 2,
            fixture.size_x / 2,
            -fixture.size_y / 2,
            fixture.size_y / 2,
            -depth - fixture.floor,
            -depth,
        )
    )
    return boxes


def yaw_quat(angle: float) -> list[float]:
    return [math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)]


def add_fixture(spec: mujoco.MjSpec, fixture: FixtureConfig, quat: np.ndarray) -> mujoco.MjsBody:
    """Add the fixture at its configured position and the given orientation. A compliant mount
    is three slides and three hinges with springs at the fixture's base: a second arm holding
    it. Each hole gets a site `hole<i>` in the `hole` frame (DESIGN 3)."""
    body = spec.worldbody.add_body(name="fixture", pos=list(fixture.position), quat=list(quat))
    if fixture.mount == "compliant":
        body.gravcomp = 1.0  # the holding arm carries the fixture's weight
        lin_k, rot_k = fixture.mount_stiffness
        lin_d, rot_d = fixture.mount_damping
        for i, axis in enumerate(np.eye(3)):
            body.add_joint(
                name=f"mount_slide{i}",
                type=mujoco.mjtJoint.mjJNT_SLIDE,
                axis=list(axis),
                stiffness=lin_k,
                damping=lin_d,
            )
        for i, axis in enumerate(np.eye(3)):
            body.add_joint(
                name=f"mount_hinge{i}",
                type=mujoco.mjtJoint.mjJNT_HINGE,
                axis=list(axis),
                stiffness=rot_k,
                damping=rot_d,
            )
        depth = max(h.depth for h in fixture.holes) + fixture.floor
        inertia = fixture.mass * (fixture.size_x**2 + fixture.size_y**2 + depth**2) / 12
        body.mass, body.ipos, body.inertia = fixture.mass, [0, 0, -depth / 2], [inertia] * 3
        body.explicitinertial = True
    for i, box in enumerate(fixture_boxes(fixture)):
        body.add_geom(
            name=f"fixture_box{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=list(box.centre),
            size=list(box.half),
            quat=yaw_quat(box.yaw),
            rgba=list(FIXTURE_RGBA),
        )
    for i, hole in enumerate(fixture.holes):
        body.add_site(name=f"hole{i}", pos=[hole.x, hole.y, 0.0], size=[0.002, 0, 0], rgba=[0, 0.6, 0, 0.3])
    return body


def _frustum(spec: mujoco.MjSpec, name: str, peg: PegConfig) -> None:
    """A convex mesh for the chamfered tip: a frustum from the tip face up to full section."""
    sides = 32 if peg.shape == "round" else 4
    phase = 0.0 if peg.shape == "round" else math.pi / 4
    full = peg.size / 2 if peg.shape == "round" else peg.size / math.sqrt(2)
    verts = []
    for z, r in ((0.0, full - peg.chamfer * (1 if peg.shape == "round" else math.sqrt(2))), (peg.chamfer, full)):
        for k in range(sides):
            a = phase + 2 * math.pi * k / sides
            verts += [r * math.cos(a), r * math.sin(a), z]
    spec.add_mesh(name=name, uservert=verts)


def add_peg(spec: mujoco.MjSpec, parent: mujoco.MjsBody, peg: PegConfig) -> mujoco.MjsBody:
    """The peg as a body whose frame is `tcp`: origin at the tip, +z up the peg. Its wrist
    site, where the force/torque sensor sits, is at the grasp."""
    body = parent.add_body(name="peg")
    body.gravcomp = 1.0  # the arm carries the payload; the wrist sensor still feels its weight
    shaft = peg.length - peg.chamfer
    geom_type = mujoco.mjtGeom.mjGEOM_CYLINDER if peg.shape == "round" else mujoco.mjtGeom.mjGEOM_BOX
    size = [peg.size / 2, shaft / 2, 0] if peg.shape == "round" else [peg.size / 2, peg.size / 2, shaft / 2]
    body.add_geom(name="peg_shaft", type=geom_type, size=size, pos=[0, 0, peg.chamfer + shaft / 2], rgba=list(PEG_RGBA))
    if peg.chamfer > 0:
        _frustum(spec, "peg_tip_mesh", peg)
        body.add_geom(name="peg_tip", type=mujoco.mjtGeom.mjGEOM_MESH, meshname="peg_tip_mesh", rgba=list(PEG_RGBA))
    if peg.key_width > 0:
        inner = peg.size / 2 - 0.002  # sunk into the shaft so there is no seam
        outer = peg.size / 2 + peg.key_height
        body.add_geom(
            name="peg_key",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[(outer - inner) / 2, peg.key_width / 2, (peg.key_length - peg.chamfer) / 2],
            pos=[(outer + inner) / 2, 0, peg.chamfer + (peg.key_length - peg.chamfer) / 2],
            rgba=[0.8, 0.1, 0.1, 1],
        )
    r2 = (peg.size / 2) ** 2
    body.mass = peg.mass
    body.ipos = [0, 0, peg.length / 2]
    body.inertia = [peg.mass * (3 * r2 + peg.length**2) / 12] * 2 + [peg.mass * r2 / 2]
    body.explicitinertial = True
    body.add_site(name="tcp", size=[0.002, 0, 0])
    body.add_site(name="wrist", pos=[0, 0, peg.grasp_length], size=[0.003, 0, 0])
    return body
