"""MjSpec builders for fixtures (plates with holes) and pegs, from `sim.config` parameters.

A hole's walls are convex pieces (docs/design.md, "Cells": meshes collide by their convex hull,
so a bore must be built from convex pieces). A fixture is one plate: every hole owns a square
cell of the plate, cut into one piece per side of the bore's polygon, and the rest of the plate
is filled with boxes around those cells.

The builders return handles, the spec elements they created: with `sim.embodiment`, this is the
only module that spells an element's name; `sim.handles` turns the handles into ids.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.sim.config import FixtureConfig, HandConfig, HoleConfig, PegCompliance, PegConfig

WALL = 0.006  # m of material between a bore (or its key slot) and its cell's edge
SEAM = 1.02  # pieces span this much more than their share of the circle: seams hide in the neighbour
SLIVER = 1e-9  # m^2: a piece the slot leaves with less plan area is dropped (no hull for a flat one)
FIXTURE_RGBA = (0.62, 0.64, 0.68, 1.0)
PEG_RGBA = (0.85, 0.45, 0.15, 1.0)
STAND_RAIL = (0.03, 0.003, 0.01)  # m, half sizes: a rail under each of a hand-held part's two edges

Polygon = list[np.ndarray]  # convex, counter-clockwise, in the fixture's top-face plane


@dataclass(frozen=True)
class FixtureHandles:
    body: mujoco.MjsBody
    holes: tuple[mujoco.MjsSite, ...]  # each hole's `hole` frame, in the order of FixtureConfig.holes
    free: mujoco.MjsJoint | None = None  # a held fixture's free joint


@dataclass(frozen=True)
class PegHandles:
    body: mujoco.MjsBody  # its frame is `tcp`
    tcp: mujoco.MjsSite
    wrist: mujoco.MjsSite  # where the force/torque sensor sits


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in the fixture frame."""

    centre: tuple[float, float, float]
    half: tuple[float, float, float]


def cell_half(hole: HoleConfig) -> float:
    """Half side of the square cell a hole occupies in its plate."""
    reach = hole.size / 2 + (hole.key_depth if hole.key_width > 0 else 0.0)
    return reach + WALL


def _slab(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float) -> Box:
    return Box(((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2), ((x1 - x0) / 2, (y1 - y0) / 2, (z1 - z0) / 2))


def _clip(poly: Polygon, normal: np.ndarray, offset: float) -> Polygon:
    """The part of a convex polygon where normal . p >= offset (Sutherland-Hodgman, one edge)."""
    out: Polygon = []
    for a, b in zip(poly, poly[1:] + poly[:1], strict=True):
        da, db = normal @ a - offset, normal @ b - offset
        if da >= 0:
            out.append(a)
        if da * db < 0:
            out.append(a + (b - a) * da / (da - db))
    return out


def _area(poly: Polygon) -> float:
    return 0.5 * sum(a[0] * b[1] - a[1] * b[0] for a, b in zip(poly, poly[1:] + poly[:1], strict=True))


def _sector(c: float, sides: int, k: int, inradius: float) -> tuple[Polygon, np.ndarray]:
    """Side k of a bore that is a regular polygon with `sides` sides tangent to a circle of radius
    `inradius`: the hole's square cell between the rays through the side's ends, outside the
    side. Each sector reaches a little past its rays into its neighbours, so the sectors tile the
    cell without gaps (a ring of boxes leaves wedges between their outer ends); the overlap never
    narrows the bore, since a side extended past its end lies behind the neighbouring side.
    Returns the plan polygon and the side's outward normal."""
    theta, half = 2 * math.pi * k / sides, SEAM * math.pi / sides
    square = [np.array(p) for p in ((-c, -c), (c, -c), (c, c), (-c, c))]
    poly = _clip(square, np.array([-math.sin(theta - half), math.cos(theta - half)]), 0.0)
    poly = _clip(poly, np.array([math.sin(theta + half), -math.cos(theta + half)]), 0.0)
    normal = np.array([math.cos(theta), math.sin(theta)])
    return _clip(poly, normal, inradius), normal


def _around_slot(hole: HoleConfig, poly: Polygon, normal: np.ndarray) -> list[Polygon]:
    """A sector on the slot's side (+x) split along the slot's edges; the slot's back wall is a
    box (`_slot_back`)."""
    if hole.key_width <= 0 or normal[0] <= 0:
        return [poly]
    slot = hole.key_width / 2
    return [_clip(poly, np.array([0.0, 1.0]), slot), _clip(poly, np.array([0.0, -1.0]), slot)]


def _slot_back(hole: HoleConfig) -> Box:
    c, slot = cell_half(hole), hole.key_width / 2
    return _slab(hole.x + hole.size / 2 + hole.key_depth, hole.x + c, hole.y - slot, hole.y + slot, -hole.depth, 0.0)


def _extrude(poly: Polygon, normal: np.ndarray, inradius: float, hole: HoleConfig) -> np.ndarray:
    """Vertices of a sector's solid: the plan polygon from the bore's bottom up to the top face,
    less a 45 deg chamfer of leg `hole.chamfer` along the bore edge (the half-space
    normal . p - z >= inradius + chamfer). Vertices closer to the bore than the chamfer leg sit
    where the chamfer crosses their vertical edge; MuJoCo takes the convex hull."""
    chamfer = hole.chamfer
    verts = []
    for p in poly:
        verts.append((*p, -hole.depth))
        verts.append((*p, min(0.0, normal @ p - inradius - chamfer)))
    verts += [(*p, 0.0) for p in _clip(poly, normal, inradius + chamfer)]
    return np.unique(np.round(np.array(verts), 12), axis=0) + np.array([hole.x, hole.y, 0.0])


def hole_pieces(hole: HoleConfig, ring: int) -> list[np.ndarray]:
    """The convex pieces, as vertex arrays in the fixture frame, of a hole's cell: `ring` sides
    around a round bore, four around a square one (a square is the 4-sided case). The chamfer
    skips a key slot's edges: a key goes in aligned."""
    sides = ring if hole.shape == "round" else 4
    inradius, c = hole.size / 2, cell_half(hole)
    pieces = []
    for k in range(sides):
        poly, normal = _sector(c, sides, k, inradius)
        for part in _around_slot(hole, poly, normal):
            if len(part) >= 3 and _area(part) > SLIVER:
                pieces.append(_extrude(part, normal, inradius, hole))
    return pieces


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
    """Everything of the plate but the holes' pieces: filler, slot back walls, bottoms, floor."""
    depth = max(h.depth for h in fixture.holes)
    boxes = _filler(fixture, depth)
    for hole in fixture.holes:
        if hole.key_width > 0:
            boxes.append(_slot_back(hole))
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


def add_fixture(spec: mujoco.MjSpec, fixture: FixtureConfig, quat: np.ndarray, held: bool = False) -> FixtureHandles:
    """Add the fixture at its configured position and the given orientation. A compliant mount
    is three slides and three hinges with springs at the fixture's base: a second arm holding
    it. `held`: a real second arm holds it (`sim.holder`): the fixture is free, its weight
    carried by that arm, its mount springs unused. Each hole gets a site `hole<i>` in the `hole`
    frame (docs/design.md, "Frames, units, signs")."""
    body = spec.worldbody.add_body(name="fixture", pos=list(fixture.position), quat=list(quat))
    free = None
    if held:
        body.gravcomp = 1.0  # the part's weight cancelled: the holder's eq. 15 law sees only the push
        free = body.add_freejoint(name="fixture_free")
    elif fixture.mount == "compliant":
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
    if held or fixture.mount == "compliant":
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
            rgba=list(FIXTURE_RGBA),
        )
    pieces = [v for hole in fixture.holes for v in hole_pieces(hole, fixture.ring_boxes)]
    for i, verts in enumerate(pieces):
        spec.add_mesh(name=f"fixture_piece{i}_mesh", uservert=verts.ravel().tolist())
        body.add_geom(
            name=f"fixture_piece{i}",
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=f"fixture_piece{i}_mesh",
            rgba=list(FIXTURE_RGBA),
        )
    if fixture.handle_size > 0:  # coaxial with the hole, below the floor
        body.add_geom(
            name="fixture_handle",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            pos=[0.0, 0.0, -part_thickness(fixture) - fixture.handle_length / 2],
            size=[fixture.handle_size / 2, fixture.handle_length / 2, 0],
            rgba=list(FIXTURE_RGBA),
        )
    holes = tuple(
        body.add_site(name=f"hole{i}", pos=[hole.x, hole.y, 0.0], size=[0.002, 0, 0], rgba=[0, 0.6, 0, 0.3])
        for i, hole in enumerate(fixture.holes)
    )
    return FixtureHandles(body, holes, free)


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


def peg_reach(peg: PegConfig) -> float:
    """How far the peg reaches from its own axis (corner or radius, plus a key tab): a peg
    tilted by t needs its tip this times sin t above a face to start clear of it."""
    return peg.size / 2 * (1.0 if peg.shape == "round" else math.sqrt(2)) + peg.key_height


SLEEVE_MASS = 4.0  # kg: measured: a tilted peg's rim pressed on a face yields at the declared stiffness
SLEEVE_IMPEDANCE = 0.9


def _soften(geom: mujoco.MjsGeom, sleeve: PegCompliance) -> None:
    """A soft contact layer (000's silicone sleeve): MuJoCo's solref in its direct form
    (-stiffness, -damping), an acceleration per metre of penetration, set from the declared
    stiffness (the geometric mean of its range) through the mass a contact moves; a constant
    impedance (solimp dmin = dmax) keeps it linear. The peg's geoms take priority, so every
    contact of the peg uses them (docs/design.md, "Decisions": the soft peg)."""
    softness = (1.0 - SLEEVE_IMPEDANCE) / SLEEVE_IMPEDANCE  # MuJoCo's regularisation per unit impedance
    stiffness = math.sqrt(sleeve.stiffness[0] * sleeve.stiffness[1]) * softness / SLEEVE_MASS
    damping = 2.0 * sleeve.damping_ratio * math.sqrt(stiffness)
    geom.solref = [-stiffness, -damping]
    geom.solimp = [SLEEVE_IMPEDANCE, SLEEVE_IMPEDANCE, 0.001, 0.5, 2.0]
    geom.priority = 1


def add_peg(spec: mujoco.MjSpec, parent: mujoco.MjsBody, peg: PegConfig) -> PegHandles:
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
    if peg.compliance.kind == "sleeve":
        for geom in body.geoms:
            _soften(geom, peg.compliance)
    r2 = (peg.size / 2) ** 2
    body.mass = peg.mass
    body.ipos = [0, 0, peg.length / 2]
    body.inertia = [peg.mass * (3 * r2 + peg.length**2) / 12] * 2 + [peg.mass * r2 / 2]
    body.explicitinertial = True
    tcp = body.add_site(name="tcp", size=[0.002, 0, 0])
    wrist = body.add_site(name="wrist", pos=[0, 0, peg.grasp_length], size=[0.003, 0, 0])
    return PegHandles(body, tcp, wrist)


def add_free_peg(spec: mujoco.MjSpec, peg: PegConfig) -> PegHandles:
    """The peg as a free body in the world, for a hand to hold by friction: it carries its own
    weight (no gravity compensation). The episode places it."""
    handles = add_peg(spec, spec.worldbody, peg)
    handles.body.add_freejoint(name="peg_free")
    handles.body.gravcomp = 0.0
    return handles


TABLE_THICKNESS = 0.02


def part_thickness(fixture: FixtureConfig) -> float:
    """From the top face down to the plate's underside."""
    return max(h.depth for h in fixture.holes) + fixture.floor


def add_part_stand(spec: mujoco.MjSpec, fixture: FixtureConfig) -> tuple[mujoco.MjsGeom, ...]:
    """Two static rails under the plate's -y and +y edges, `stand_drop` below its assembly
    pose, on which a hand-held part starts: the hand reaches its handle from below between
    them, and lifts the part straight up (001 Fig. 1: the left hand grasps and lifts the part)."""
    x, y, z = fixture.position
    top = z - fixture.stand_drop - part_thickness(fixture)
    return tuple(
        spec.worldbody.add_geom(
            name=f"part_stand{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[STAND_RAIL[0], STAND_RAIL[1], STAND_RAIL[2]],
            pos=[x, y + side * (fixture.size_y / 2 - STAND_RAIL[1]), top - STAND_RAIL[2]],
            rgba=[0.55, 0.45, 0.35, 1.0],
        )
        for i, side in enumerate((-1.0, 1.0))
    )


def add_table(spec: mujoco.MjSpec, hand: HandConfig) -> mujoco.MjsGeom:
    """A static table top with its surface at the peg stand, for a hand cell's peg to stand and
    be put down on."""
    x, y, z = hand.peg_stand
    return spec.worldbody.add_geom(
        name="table",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[hand.table_size[0] / 2, hand.table_size[1] / 2, TABLE_THICKNESS / 2],
        pos=[x, y, z - TABLE_THICKNESS / 2],
        rgba=[0.55, 0.45, 0.35, 1.0],
    )
