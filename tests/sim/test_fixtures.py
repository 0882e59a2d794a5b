"""Fixture geometry, read back from the compiled model by casting rays down onto the top face:
no gaps between a hole's pieces and the plate, the bore and its key slot open to the bottom,
and the chamfer where the cell file puts it."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from pegbt.sim.cellfile import load_cell_config
from pegbt.sim.config import FixtureConfig, HoleConfig
from pegbt.sim.fixtures import add_fixture, cell_half

STEP = 5e-4  # ray spacing, m: a quarter of the ~2 mm wedge gaps the box rings used to leave
EDGE = 5e-5  # rays this close to an edge of the opening may hit either side: not checked
MIXED_HOLES = [  # cranfield's other holes with chamfers, one square hole shallower (its own bottom)
    {"shape": "round", "size": "20.3 mm", "depth": "30 mm", "x": "40 mm", "y": "25 mm", "chamfer": "0.5 mm"},
    {"shape": "square", "size": "20.3 mm", "depth": "30 mm", "x": "-40 mm", "y": "-30 mm", "chamfer": "1 mm"},
    {"shape": "square", "size": "20.3 mm", "depth": "20 mm", "x": "40 mm", "y": "-30 mm"},
]


def _surface(fixture: FixtureConfig, points: np.ndarray) -> np.ndarray:
    """Height (fixture frame) where a ray cast straight down from above each (x, y) first hits."""
    spec = mujoco.MjSpec()
    add_fixture(spec, fixture, np.array([1.0, 0.0, 0.0, 0.0]))
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    top = np.asarray(fixture.position) + np.array([0.0, 0.0, 0.01])
    down, geom = np.array([0.0, 0.0, -1.0]), np.zeros(1, np.int32)
    starts = top + np.column_stack([points, np.zeros(len(points))])
    return np.array([0.01 - mujoco.mj_ray(model, data, p, down, None, True, -1, geom) for p in starts])


def _expected(hole: HoleConfig, sides: int, x: float, y: float) -> float | None:
    """The designed height: the bore is the polygon with `sides` sides tangent to the hole's
    circle, a 45 deg chamfer of leg `hole.chamfer` around it, and the key slot along +x; None
    next to an edge of the opening."""
    x, y = x - hole.x, y - hole.y
    reach = max(math.cos(2 * math.pi * k / sides) * x + math.sin(2 * math.pi * k / sides) * y for k in range(sides))
    reach -= hole.size / 2  # how far outside the bore's polygon
    slot, back = hole.key_width / 2, hole.size / 2 + hole.key_depth
    if hole.key_width > 0 and x > 0 and min(abs(abs(y) - slot), abs(x - back)) < EDGE:
        return None
    if abs(reach) < EDGE:
        return None
    if reach < 0 or (hole.key_width > 0 and 0 < x < back and abs(y) < slot):
        return -hole.depth
    return min(0.0, reach - hole.chamfer)


@pytest.mark.parametrize(
    ("name", "overrides"),
    [
        ("round_hole", {}),
        ("round_hole", {"fixture.hole.chamfer": "1 mm"}),
        ("keyhole", {"fixture.hole.chamfer": "1 mm"}),
        ("cranfield", {"fixture.hole.chamfer": "1 mm", "fixture.other_holes": MIXED_HOLES}),
    ],
)
def test_top_face_has_no_gaps_and_the_opening_is_as_designed(name, overrides):
    fixture = load_cell_config(name, overrides).fixture
    for hole in fixture.holes:
        c = cell_half(hole) + 1e-3  # a little of the plate around the cell too
        grid = np.arange(-c, c, STEP) + 0.37 * STEP  # off the pieces' edges, which rays may slip through
        points = np.array([(hole.x + x, hole.y + y) for x in grid for y in grid])
        sides = fixture.ring_boxes if hole.shape == "round" else 4
        want = np.array([_expected(hole, sides, x, y) for x, y in points], dtype=float)
        got = _surface(fixture, points)
        checked = ~np.isnan(want)
        assert checked.mean() > 0.95
        wrong = np.abs(got - want)[checked] > 1e-5
        assert not wrong.any(), (
            f"{name}: {points[checked][wrong][:5]} at {got[checked][wrong][:5]}, not {want[checked][wrong][:5]}"
        )


def test_a_plate_of_many_holes_is_refused_by_what_it_would_cost_before_it_compiles() -> None:
    """10,000 small holes passed `cell validate` and then never started; the bores' convex
    pieces (holes x ring_boxes) are bounded at the file, and the limit names both factors."""
    from pegbt.core.diagnostics import InputError
    from pegbt.sim.cellfile import MAX_BORE_PIECES

    hole = {"shape": "round", "size": "1 mm", "depth": "5 mm", "x": "0 mm", "y": "0 mm"}
    many = [hole] * (MAX_BORE_PIECES // 32)  # with the main hole: one ring of 32 too many
    with pytest.raises(InputError, match=rf"{len(many) + 1} holes x 32 ring_boxes = 1,056 convex pieces, more than"):
        load_cell_config("cranfield", {"fixture.other_holes": many})
    at_the_limit = {"fixture.other_holes": many[:-1], "fixture.size": ["2 m", "2 m"]}
    load_cell_config("cranfield", at_the_limit)
