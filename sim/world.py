"""Assemble a cell's MjSpec (physics options, fixture, arm and peg) and compile it once per cell,
resolving the builders' handles into the ids its episodes use."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from pegbt.core.pose import quat_from_axis_angle, quat_from_tilt, quat_mul
from pegbt.sim.camera import add_camera
from pegbt.sim.config import CellConfig
from pegbt.sim.embodiments import add_embodiment
from pegbt.sim.fixtures import FixtureHandles, add_fixture, add_table
from pegbt.sim.floating_effector import ArmHandles
from pegbt.sim.handles import Ids, resolve_ids
from pegbt.sim.holder import HolderHandles, add_holder
from pegbt.sim.tool import ToolHandles
from pegbt.sim.ur5e import JointArmHandles

INTEGRATORS = {
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}
CONES = {"elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC, "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL}
SOLVERS = {"newton": mujoco.mjtSolver.mjSOL_NEWTON, "cg": mujoco.mjtSolver.mjSOL_CG, "pgs": mujoco.mjtSolver.mjSOL_PGS}


@dataclass(frozen=True)
class CellHandles:
    """What `build_spec` created, as spec elements."""

    fixture: FixtureHandles
    arm: ArmHandles | JointArmHandles  # as `embodiment.kind` says
    tool: ToolHandles  # the peg it carries or the hand holding it, with the wrist sensor
    holder: HolderHandles | None = None  # dual_ur5e, dual_arm_hands: the arm holding the fixture
    table: mujoco.MjsGeom | None = None  # where a hand cell's peg stands
    cameras: tuple[mujoco.MjsCamera, ...] = ()  # sensors.cameras, in the file's order


def fixture_quat(tilt: float, direction: float, yaw: float) -> np.ndarray:
    """Yaw about the fixture's own axis, then lean it by `tilt` towards `direction`: any
    inclination about the two horizontal axes (004)."""
    return quat_mul(quat_from_tilt(tilt, direction), quat_from_axis_angle([0, 0, 1.0], yaw))


def build_spec(cell: CellConfig) -> tuple[mujoco.MjSpec, CellHandles]:
    spec = mujoco.MjSpec()
    spec.modelname = cell.name
    spec.compiler.degree = False  # joint ranges (sim.ur5e) are in radians, as everything in pegbt
    opt, phys = spec.option, cell.physics
    opt.timestep = phys.timestep
    opt.integrator = INTEGRATORS[phys.integrator]
    opt.cone = CONES[phys.cone]
    opt.impratio = phys.impratio
    opt.solver = SOLVERS[phys.solver]
    # A broken state must stay broken so the episode can report it, not restart silently.
    opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
    main = spec.default.geom
    main.solref = list(phys.solref)
    main.solimp = [*phys.solimp, 0.5, 2.0]
    # sliding friction is drawn per episode from random.friction; this is its build-time value
    main.friction = [cell.random.friction.low, 0.005, 0.0001]
    main.margin = phys.margin
    main.condim = 4  # torsional friction keeps a peg pressed on a face from spinning freely
    fx = cell.fixture
    held = cell.embodiment.holds_fixture
    fixture = add_fixture(spec, fx, fixture_quat(fx.tilt, fx.tilt_direction, fx.yaw), held)
    arm, tool = add_embodiment(spec, cell)
    holder = add_holder(spec, cell, fixture) if held else None
    table = None if cell.hand is None else add_table(spec, cell.hand)
    spec.worldbody.add_light(name="key", pos=[0.3, -0.3, 0.8], dir=[-0.3, 0.3, -0.8])
    cameras = tuple(add_camera(spec, camera, tool.tcp.parent) for camera in cell.cameras)
    return spec, CellHandles(fixture, arm, tool, holder, table, cameras)


def build_model(cell: CellConfig) -> tuple[mujoco.MjModel, Ids]:
    """The compiled model and its ids, resolved while the spec that holds the handles lives."""
    spec, handles = build_spec(cell)
    model = spec.compile()
    return model, resolve_ids(model, handles)
