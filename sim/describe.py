"""`pegbt cell show`: a cell in words and millimetres. No mujoco import."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pegbt.sim.cellfile import load_cell_config
from pegbt.sim.config import CellConfig, EmbodimentConfig, HoleConfig, Range


def _mm(value: float) -> str:
    return f"{value * 1e3:g} mm"


def _deg(value: float) -> str:
    return f"{math.degrees(value):g} deg"


def _hole(hole: HoleConfig) -> str:
    text = f"{hole.shape} {_mm(hole.size)}, {_mm(hole.depth)} deep at ({_mm(hole.x)}, {_mm(hole.y)})"
    if hole.key_width > 0:
        text += f", key slot {_mm(hole.key_width)} wide reaching {_mm(hole.key_depth)}"
    if hole.chamfer > 0:
        text += f", {_mm(hole.chamfer)} chamfer"
    return text


def _range(r: Range, unit) -> str:
    return unit(r.low) if r.low == r.high else f"{unit(r.low)} .. {unit(r.high)}"


def describe_config(c: CellConfig) -> str:
    fx, peg, ft, per, ph, rnd = c.fixture, c.peg, c.force_sensor, c.perception, c.physics, c.random
    mount = (
        fx.mount
        if fx.mount == "rigid"
        else f"compliant ({fx.mount_stiffness[0]:g} N/m, {fx.mount_stiffness[1]:g} N m/rad)"
    )
    key = f", key tab {_mm(peg.key_width)} x {_mm(peg.key_height)}" if peg.key_width > 0 else ""
    bias = "zeroed" if ft.compensate_bias else f"bias {list(ft.bias)}"
    start = "true" if rnd.start_from == "hole" else "perceived"
    rows = [
        ("file", c.source),
        (
            "fixture",
            f"{fx.kind}, plate {_mm(fx.size_x)} x {_mm(fx.size_y)}, "
            f"tilt {_deg(fx.tilt)} towards {_deg(fx.tilt_direction)}, mount {mount}",
        ),
        ("target hole", _hole(c.target_hole)),
        *(("other hole", _hole(h)) for h in fx.holes[1:]),
        (
            "peg",
            f"{peg.shape} {_mm(peg.size)}, {_mm(peg.length)} long, chamfer {_mm(peg.chamfer)}, "
            f"{peg.mass * 1e3:g} g, grasped {_mm(peg.grasp_length)} up{key}",
        ),
        ("clearance", f"{_mm(c.target_hole.size - peg.size)} on the {'diameter' if peg.shape == 'round' else 'side'}"),
        ("embodiment", _embodiment(c.embodiment)),
        *(
            [
                (
                    "hand",
                    f"four fingers x 4 torque joints, fingertips {_mm(c.hand.tip_radius)} radius, friction "
                    f"{c.hand.tip_friction:g}, {c.hand.max_torque:g} N m a joint; the peg stands at "
                    f"({', '.join(_mm(v) for v in c.hand.peg_stand)})",
                )
            ]
            if c.hand is not None
            else []
        ),
        ("F/T sensor", f"noise {ft.noise[0]:g} N / {ft.noise[1]:g} N m, {ft.rate:g} Hz, filter {ft.filter}, {bias}"),
        (
            "perception",
            f"error {_mm(per.error_centre)} (centre) .. {_mm(per.error_edge)} (edge), at most {_mm(per.error_max)}",
        ),
        (
            "physics",
            f"dt {ph.timestep * 1e3:g} ms, {ph.integrator}, {ph.cone} cone, {ph.solver}, "
            f"solref {list(ph.solref)}, solimp {list(ph.solimp)}",
        ),
        ("control", f"every {c.control_period * 1e3:g} ms, episodes up to {c.time_limit:g} s"),
        ("success", f"depth {_mm(c.success.depth)}, axes within {_deg(c.success.angle)}"),
        (
            "random peg",
            f"offset {_range(rnd.peg_offset, _mm)}, height {_range(rnd.peg_height, _mm)}, "
            f"tilt {_range(rnd.peg_tilt, _deg)}, axial {_range(rnd.peg_axial, _deg)}, starts above the {start} hole",
        ),
        (
            "random hole",
            f"shift {_range(rnd.hole_shift, _mm)}"
            + (f" in x, {_range(rnd.hole_shift_y, _mm)} in y" if rnd.hole_shift_y != rnd.hole_shift else "")
            + f", yaw {_range(rnd.hole_yaw, _deg)}, "
            f"tilt {_range(rnd.hole_tilt, _deg)}; friction {_range(rnd.friction, lambda v: f'{v:g}')}",
        ),
    ]
    lines = [f"cell {c.name}: {c.doc}", *(f"  {label:<12}{text}" for label, text in rows)]
    return "\n".join(lines)


def _embodiment(arm: EmbodimentConfig) -> str:
    servo = f"servo {arm.servo_stiffness[0]:g} N/m"
    if arm.kind == "floating":
        return f"floating end effector, {arm.mass:g} kg, {servo}"
    base = ", ".join(_mm(v) for v in arm.base)
    text = f"UR5e arm, base at ({base}), Cartesian impedance every physics step, {servo}"
    if arm.holds_fixture:
        holder = ", ".join(_mm(v) for v in arm.holder_base)
        text += f"; a second UR5e at ({holder}) holds the fixture, k_p {arm.holder_stiffness[0]:g} N/m (001 eq. 15)"
        if arm.holder_has_hand:
            text += ", with a second hand that grasps the part's handle on its stand and lifts it"
    return text


def describe_cell(ref: str | Path, overrides: Mapping[str, Any] | None = None) -> str:
    """The text `pegbt cell show CELL` prints; raises `InputError` for a bad cell file."""
    return describe_config(load_cell_config(ref, overrides))
