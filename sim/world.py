"""Assemble a cell's MjSpec: physics options, fixture, arm and peg; compile it once per cell."""

from __future__ import annotations

import mujoco

from core.pose import quat_from_axis_angle, quat_mul
from sim.config import CellConfig, FixtureConfig
from sim.embodiment import add_floating_arm
from sim.fixtures import add_fixture, add_peg

INTEGRATORS = {
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}
CONES = {"elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC, "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL}
SOLVERS = {"newton": mujoco.mjtSolver.mjSOL_NEWTON, "cg": mujoco.mjtSolver.mjSOL_CG, "pgs": mujoco.mjtSolver.mjSOL_PGS}


def fixture_quat(fixture: FixtureConfig, tilt_x: float, tilt_y: float, yaw: float):
    """Tilt about world x, then world y (004 inclines its lock about two axes), after the yaw."""
    qx = quat_from_axis_angle([1.0, 0, 0], tilt_x)
    qy = quat_from_axis_angle([0, 1.0, 0], tilt_y)
    qz = quat_from_axis_angle([0, 0, 1.0], yaw)
    return quat_mul(qy, quat_mul(qx, qz))


def build_spec(cell: CellConfig) -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.modelname = cell.name
    opt, phys = spec.option, cell.physics
    opt.timestep = phys.timestep
    opt.integrator = INTEGRATORS[phys.integrator]
    opt.cone = CONES[phys.cone]
    opt.impratio = phys.impratio
    opt.solver = SOLVERS[phys.solver]
    main = spec.default.geom
    main.solref = list(phys.solref)
    main.solimp = list(phys.solimp) + [0.5, 2.0]
    main.friction = [phys.friction, 0.005, 0.0001]
    main.margin = phys.margin
    main.condim = 4  # torsional friction keeps a peg pressed on a face from spinning freely
    fx = cell.fixture
    add_fixture(spec, fx, fixture_quat(fx, fx.tilt_x, fx.tilt_y, fx.yaw))
    ee = add_floating_arm(spec, cell.embodiment, cell.peg.grasp_length)
    add_peg(spec, ee, cell.peg)
    spec.worldbody.add_light(name="key", pos=[0.3, -0.3, 0.8], dir=[-0.3, 0.3, -0.8])
    return spec


def build_model(cell: CellConfig) -> mujoco.MjModel:
    return build_spec(cell).compile()
