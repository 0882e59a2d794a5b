"""Stepping one episode's physics, one control period per call with `mj_step(model, data, nstep)`
(docs/design.md, "The loop": no Python between two physics steps), and the fault monitor: a NaN
state, a MuJoCo warning or a contact deeper than the cell's bound sets a reason that ends the
episode instead of raising (docs/design.md, "Cells").

An embodiment whose torques are Python's (`sim.joint_arm`) gives `StepController`s: then each
physics step is `mj_step1`, each controller's `before_step` on the state just computed, then
`mj_step2`, in this episode alone (no global mujoco callback, which every episode in the process
would share); their `fault` (a joint, singularity or reach limit) ends the episode as a physics
fault does."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol

import mujoco
import numpy as np

from pegbt.sim.config import CellConfig

WARNINGS = [w for w in mujoco.mjtWarning.__members__.values() if int(w) != int(mujoco.mjtWarning.mjNWARNING)]
FAULTS = ("nan", "warning", "penetration")  # what `MujocoEpisode.inject_fault` can break


class StepController(Protocol):
    def before_step(self) -> None:
        """Set the controls for the step about to be taken, from the state `mj_step1` computed."""
        ...

    def fault(self) -> str | None:
        """Why the embodiment cannot go on (checked after each period), or None."""
        ...


class SimClock:
    """An episode's clock: simulation time."""

    def __init__(self, data: mujoco.MjData) -> None:
        self._data = data

    @property
    def time(self) -> float:
        return float(self._data.time)


class Physics:
    """Steps the episode and remembers the first fault; after one, the world stands still."""

    def __init__(
        self, model: mujoco.MjModel, data: mujoco.MjData, config: CellConfig, controllers: Sequence[StepController] = ()
    ) -> None:
        self.model, self.data, self.controllers = model, data, tuple(controllers)
        self._qpos, self._qvel, self._warnings = data.qpos, data.qvel, data.warning  # views, never reallocated
        self.nstep = max(1, round(config.control_period / config.physics.timestep))
        # a soft sleeve is meant to be pressed into: beyond it a contact reaches the core
        sleeve = config.peg.compliance
        allowance = sleeve.thickness if sleeve.kind == "sleeve" else 0.0
        self.penetration_limit = config.physics.penetration_limit + allowance
        self.monitor_substeps = False  # step one physics step at a time to see transient depths
        self.max_penetration = 0.0  # deepest contact seen, m
        self.fault: str | None = None  # why the physics cannot go on: `physics: ...`

    def step(self) -> None:
        """Advance by one control period, then look for a fault."""
        m, d, controllers = self.model, self.data, self.controllers
        if controllers:
            for _ in range(self.nstep):
                mujoco.mj_step1(m, d)
                for controller in controllers:
                    controller.before_step()
                mujoco.mj_step2(m, d)
                if self.monitor_substeps:
                    self.penetration()
        elif self.monitor_substeps:
            for _ in range(self.nstep):
                mujoco.mj_step(m, d)
                self.penetration()
        else:
            mujoco.mj_step(m, d, self.nstep)
        self.fault = self._fault()

    def penetration(self) -> float:
        """The deepest contact now (m), kept in `max_penetration`."""
        d = self.data
        ncon = d.ncon
        depth = -float(d.contact.dist[:ncon].min()) if ncon else 0.0
        if depth > self.max_penetration:
            self.max_penetration = depth
        return depth

    def _fault(self) -> str | None:
        qpos, qvel, warnings = self._qpos, self._qvel, self._warnings
        # Checked after every control period, so cheaply: a NaN or inf anywhere makes the sums
        # non-finite; only then (or when finite values overflowed the sum) look element-wise.
        if not math.isfinite(float(qpos.sum()) + float(qvel.sum())) and not (
            np.isfinite(qpos).all() and np.isfinite(qvel).all()
        ):
            return "physics: state is not finite (NaN or inf in qpos/qvel)"
        if warnings.number.any():
            for w in WARNINGS:
                if warnings[w].number:
                    return f"physics: MuJoCo warning {w.name.removeprefix('mjWARN_')} (info {warnings[w].lastinfo})"
        depth, limit = self.penetration(), self.penetration_limit
        if depth > limit:
            return f"physics: penetration {depth * 1e3:.3f} mm beyond the {limit * 1e3:.3f} mm bound"
        for controller in self.controllers:
            fault = controller.fault()
            if fault is not None:
                return fault
        return None
