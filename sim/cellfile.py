"""Cell files (`sim/cells/*.yaml`): the schema, loading with `path:line:col` errors like tree
files, and `--cell-param a.b=VALUE` overrides. Imports no mujoco: `pegbt validate` and
`pegbt cell show` use this alone."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError, did_you_mean
from pegbt.core.fields import REQUIRED, WRENCH, Field, Section, apply_override, check_mapping
from pegbt.core.yamlnodes import Node, load_file
from pegbt.sim.config import (
    CameraConfig,
    CellConfig,
    EmbodimentConfig,
    FixtureConfig,
    ForceSensorConfig,
    HandConfig,
    HoleConfig,
    PegCompliance,
    PegConfig,
    PerceptionConfig,
    PhysicsConfig,
    RandomConfig,
    Range,
    SuccessConfig,
)

CELLS_DIR = Path(__file__).parent / "cells"
HANDLE_REACH = 0.0345  # m: PreShape's fingertips 34 mm below the palm, which rests 0.5 mm under the handle
FORMAT = 1


def _length(default: Any, doc: str, low: float = 0.0, high: float = 10.0) -> Field:
    return Field(float, "length", default, (low, high), doc)


def _range(dimension: str | None, default: list[Any] | None, doc: str) -> Field:
    return Field(list, dimension, default, None, doc + " [low, high]", length=2)


HOLE = {
    "shape": Field(str, default="round", choices=("round", "square"), doc="bore section"),
    "size": _length(REQUIRED, "diameter (round) or side (square)", 1e-3, 1.0),
    "depth": _length(REQUIRED, "depth of the bore", 1e-3, 1.0),
    "x": _length(0.0, "position on the fixture's top face", -1.0, 1.0),
    "y": _length(0.0, "position on the fixture's top face", -1.0, 1.0),
    "key_width": _length(0.0, "width of a key slot along the hole's +x; 0: none"),
    "key_depth": _length(0.0, "radial reach of the key slot beyond the bore"),
    "chamfer": _length(0.0, "45 deg chamfer leg at the bore's entry (not along a key slot); 0: none", 0.0, 0.005),
}

CAMERA = {
    "name": Field(str, default="camera", doc="what the camera is called in reports"),
    "mount": Field(
        str,
        default="fixed",
        choices=("fixed", "wrist"),
        doc="fixed: position and target in world; wrist: in the frame of the body the tcp sits on "
        "(the peg, or the hand's carrier), moving with it",
    ),
    "position": Field(list, "length", REQUIRED, (-5.0, 5.0), "where the camera is", length=3),
    "target": Field(list, "length", REQUIRED, (-5.0, 5.0), "a point on its optical axis", length=3),
    "resolution": Field(list, None, [320, 240], (16, 4096), "width, height in pixels", length=2),
    "fovy": Field(float, "angle", 0.7, (0.05, 2.5), "vertical field of view (D455 depth: 58 deg)"),
    "depth_range": Field(list, "length", [0.1, 2.0], (0.001, 100.0), "depth seen [near, far]", length=2),
    "depth_noise": _length(0.0005, "Gaussian std of the depth (D455: about 1 % at 1 m)", 0.0, 0.1),
    "rgb_noise": Field(float, "dimensionless", 2.0, (0.0, 100.0), "Gaussian std of the colour, 0-255 levels"),
}

SCHEMA: dict[str, Field | Section] = {
    "pegcell": Field(int, default=FORMAT, range=(FORMAT, FORMAT), doc="cell-file format version"),
    "name": Field(str, doc="the cell's name"),
    "doc": Field(str, default="", doc="one line on what the cell is for"),
    "control_period": Field(
        float, "time", 0.008, (1e-3, 0.1), 'seconds per tick (docs/design.md, "The loop": 8 ms, UR5 rate)'
    ),
    "time_limit": Field(float, "time", 30.0, (0.01, 3600.0), "simulation time before an episode is cut off"),
    "fixture": Section(
        {
            "kind": Field(
                str, choices=("round_hole", "large_hole", "keyhole", "inclined_lock", "cranfield"), doc="what it is"
            ),
            "hole": Section(HOLE, "the hole the peg goes into", required=True),
            "other_holes": Field(object, default=[], doc="further holes on the plate (a list of hole mappings)"),
            "size": Field(list, "length", [0.08, 0.08], (0.005, 2.0), "plate extent x, y", length=2),
            "floor": _length(0.01, "material below the deepest hole", 1e-3, 1.0),
            "ring_boxes": Field(
                int, default=32, range=(8, 256), doc='convex pieces around a round bore (docs/design.md, "Cells")'
            ),
            "position": Field(list, "length", [0.5, 0.0, 0.1], (-5.0, 5.0), "top-face centre in world", length=3),
            "tilt": Field(float, "angle", 0.0, (-1.2, 1.2), "inclination of the hole axis from vertical"),
            "tilt_direction": Field(float, "angle", 0.0, (-7.0, 7.0), "azimuth towards which it leans"),
            "yaw": Field(float, "angle", 0.0, (-7.0, 7.0), "turn about the fixture's own axis"),
            "mount": Field(
                str,
                default="rigid",
                choices=("rigid", "compliant"),
                doc="compliant: held by a second arm (001, 004), which the hole estimate follows",
            ),
            "mount_stiffness": Field(float, "stiffness", 2.0e4, (1.0, 1e8), "linear spring of a compliant mount"),
            "mount_rot_stiffness": Field(
                float, "rotational_stiffness", 50.0, (0.01, 1e6), "angular spring of a compliant mount"
            ),
            "mount_damping": Field(float, "damping", 100.0, (0.0, 1e6), "linear damper of a compliant mount"),
            "mount_rot_damping": Field(
                float, "rotational_damping", 0.5, (0.0, 1e4), "angular damper of a compliant mount"
            ),
            "mass": Field(float, "mass", 0.5, (0.01, 100.0), "fixture mass (moves only when compliant)"),
            "handle": Section(
                {
                    "size": _length(
                        0.0, "diameter of a handle under the part, coaxial with the hole; 0: none", 0.0, 0.1
                    ),
                    "length": _length(0.045, "how far the handle reaches below the part", 0.005, 0.3),
                    "stand_drop": _length(
                        0.06, "a hand-held part starts on its stand this far below its assembly pose", 0.0, 1.0
                    ),
                },
                "what a holding arm's hand grasps (embodiment.holder_grip hand, 001 Fig. 1)",
            ),
        },
        "the part with the hole",
        required=True,
    ),
    "peg": Section(
        {
            "shape": Field(str, default="round", choices=("round", "square"), doc="peg section"),
            "size": _length(REQUIRED, "diameter (round) or side (square)", 1e-3, 1.0),
            "length": _length(0.07, "from tip to top", 1e-3, 1.0),
            "chamfer": _length(0.0005, "45 deg chamfer leg at the tip"),
            "key_width": _length(0.0, "width of a key tab on the peg's +x side; 0: none"),
            "key_length": _length(0.0, "length of the key tab up from the tip"),
            "key_height": _length(0.0, "how far the tab stands out of the peg"),
            "mass": Field(float, "mass", 0.09, (1e-3, 10.0), "payload mass the wrist sensor carries"),
            "grasp": _length(0.06, "from the tip up to the wrist flange (the sensor)", 1e-3, 1.0),
            "compliance": Section(
                {
                    "kind": Field(
                        str,
                        default="rigid",
                        choices=("rigid", "sleeve"),
                        doc="sleeve: a soft layer over a rigid core (000's silicone peg)",
                    ),
                    "stiffness": _range(
                        "stiffness", [1.0e4, 1.0e4], "the sleeve's contact stiffness (the model: their geometric mean)"
                    ),
                    "damping_ratio": Field(float, "dimensionless", 1.0, (0.05, 10.0), "of the sleeve's contacts"),
                    "thickness": _length(
                        0.002, "how far a contact may press into the sleeve before it reaches the core", 0.0, 0.02
                    ),
                },
                "how the peg yields in contact (000: aluminium, or silicone over a 3D-printed core)",
            ),
        },
        "the part the robot holds (rigid grasp)",
        required=True,
    ),
    "embodiment": Section(
        {
            "kind": Field(
                str,
                default="floating",
                choices=("floating", "ur5e", "dual_ur5e", "dual_arm_hands"),
                doc="floating: a compliant floating end effector; ur5e: a UR5e arm under Cartesian impedance; "
                "dual_ur5e: and a second UR5e holding the fixture (in place of fixture.mount); "
                "dual_arm_hands: dual_ur5e with the hand on the first arm (001 Fig. 1)",
            ),
            "mass": Field(float, "mass", 2.0, (0.01, 100.0), "effective arm mass at the flange"),
            "inertia": Field(float, "inertia", 0.01, (1e-6, 10.0), "effective arm inertia at the flange"),
            "servo_stiffness": Field(float, "stiffness", 2.0e4, (1.0, 1e8), "twist-mode tracking servo"),
            "servo_rot_stiffness": Field(
                float, "rotational_stiffness", 100.0, (0.01, 1e6), "twist-mode orientation servo"
            ),
            "servo_damping": Field(float, "damping", 400.0, (0.0, 1e6), "twist-mode servo damping"),
            "servo_rot_damping": Field(float, "rotational_damping", 2.0, (0.0, 1e4), "twist-mode orientation damping"),
            "max_force": Field(float, "force", 200.0, (1.0, 1e5), "actuator saturation (torques: a tenth, in N m)"),
            "wrist_range": Field(
                float, "angle", 6.283185307179586, (0.0, 20.0), "largest turn about the peg axis from the start"
            ),
            "base": Field(
                list, "length", [0.0, 0.0, 0.0], (-5.0, 5.0), "ur5e: the arm's base (DH frame 0) in world", length=3
            ),
            "base_yaw": Field(float, "angle", 0.0, (-7.0, 7.0), "ur5e: the base's turn about the vertical"),
            "min_manipulability": Field(
                float,
                "dimensionless",
                1e-3,
                (0.0, 1.0),
                "ur5e: |det J| (m^3) of the tcp's Jacobian below which the episode ends at a singularity",
            ),
            "holder_base": Field(
                list, "length", [1.0, 0.0, 0.0], (-5.0, 5.0), "dual_ur5e: the holding arm's base in world", length=3
            ),
            "holder_base_yaw": Field(float, "angle", 0.0, (-7.0, 7.0), "dual_ur5e: its turn about the vertical"),
            "holder_stiffness": Field(
                float, "stiffness", 1000.0, (500.0, 1000.0), "dual_ur5e: the holder's position gain k_p (001 eq. 15)"
            ),
            "holder_rot_stiffness": Field(
                float, "rotational_stiffness", 50.0, (0.1, 1e4), "dual_ur5e: the holder's orientation gain"
            ),
            "holder_damping": Field(float, "damping", 150.0, (0.0, 1e4), "dual_ur5e: the holder's damping"),
            "holder_rot_damping": Field(
                float, "rotational_damping", 5.0, (0.0, 1e3), "dual_ur5e: the holder's angular damping"
            ),
            "holder_grip": Field(
                str,
                default="weld",
                choices=("weld", "hand"),
                doc="dual_arm_hands: weld, the part welded to the holder's flange from the start; hand, a second "
                "hand on it grasps the part's handle on its stand and lifts it (001 Fig. 1)",
            ),
            "inertia_shaping": Field(
                bool,
                default=True,
                doc="ur5e and the dual kinds: the peg arm's tcp renders the floating effector's mass and inertia "
                "(mass, inertia above) from the wrist force/torque sensor; false: the arm's own",
            ),
        },
        "how the peg is moved",
    ),
    "hand": Section(
        {
            "kind": Field(
                str,
                default="none",
                choices=("none", "four_finger"),
                doc="none: the peg is fixed to the flange; four_finger: 001's hand holds a free peg by friction",
            ),
            "base_radius": _length(0.032, "the fingers' bases round the palm's axis", 0.005, 0.2),
            "palm_thickness": _length(0.012, "palm plate below the flange", 0.002, 0.1),
            "palm_mass": Field(float, "mass", 0.3, (0.01, 10.0), "palm (carried by the arm)"),
            "link_lengths": Field(
                list, "length", [0.014, 0.012, 0.01], (0.002, 0.2), "phalanges, base to tip", length=3
            ),
            "link_radius": _length(0.004, "phalanx capsule radius", 0.001, 0.05),
            "tip_radius": _length(0.006, "fingertip sphere radius", 0.001, 0.05),
            "finger_mass": Field(float, "mass", 0.06, (0.001, 5.0), "each finger, links and tip"),
            "tip_friction": Field(float, "dimensionless", 1.0, (0.0, 5.0), "fingertip sliding friction (rubber)"),
            "tip_torsional_friction": _length(0.005, "fingertip torsional friction", 0.0, 0.1),
            "tip_rolling_friction": _length(0.0001, "fingertip rolling friction", 0.0, 0.1),
            "abduction_range": Field(list, "angle", [-0.9, 0.9], (-3.2, 3.2), "abduction joint limits", length=2),
            "flexion_range": Field(list, "angle", [-0.8, 1.7], (-3.2, 3.2), "flexion joint limits", length=2),
            "rest_flexion": Field(
                list, "angle", [-0.5, 0.7, 1.4], (-3.2, 3.2), "each finger's flexions at the start", length=3
            ),
            "joint_damping": Field(float, "rotational_damping", 0.02, (0.0, 10.0), "viscous, per joint"),
            "joint_friction": Field(float, "torque", 0.003, (0.0, 10.0), "Coulomb, per joint (001 eq. 12 tau_f)"),
            "armature": Field(float, "inertia", 2e-4, (0.0, 1.0), "motor inertia reflected at each joint"),
            "max_torque": Field(float, "torque", 1.0, (0.001, 100.0), "per joint"),
            "peg_stand": Field(
                list, "length", [0.35, 0.0, 0.1], (-5.0, 5.0), "where the peg's tip stands on the table", length=3
            ),
            "table_size": Field(list, "length", [0.16, 0.16], (0.01, 5.0), "table top x, y", length=2),
        },
        "a dexterous hand on the flange (paper 001); the peg starts standing on the table under it",
    ),
    "sensors": Section(
        {
            "force_torque": Section(
                {
                    "bias": Field(list, WRENCH, [0.0] * 6, (-100.0, 100.0), "zero offset F_0, T_0 (N, N m)", length=6),
                    "force_noise": Field(float, "force", 0.06, (0.0, 100.0), "Gaussian std (ATI Mini45: ~0.06 N)"),
                    "torque_noise": Field(float, "torque", 0.0015, (0.0, 10.0), "Gaussian std (ATI Mini45: ~1.5 mN m)"),
                    "rate": Field(
                        float,
                        "frequency",
                        1000.0,
                        (1.0, 1e5),
                        "samples per second; read once per control period, so a rate above 1/control_period "
                        "gives one fresh sample per tick and a lower one holds the last sample",
                    ),
                    "filter": Field(
                        str, default="none", choices=("none", "moving_mean", "kalman"), doc="004 uses a moving mean"
                    ),
                    "window": Field(
                        int, default=5, range=(1, 1000), doc="moving-mean length in samples taken (at most one a tick)"
                    ),
                    "process_noise": Field(
                        float, "dimensionless", 0.3, (0.0, 100.0), "Kalman: random-walk std per sample, in noise stds"
                    ),
                    "zeroed": Field(bool, default=True, doc="the bias is known and removed (004 eq. 1-2)"),
                },
                "wrist force/torque sensor",
            ),
            "perception": Section(
                {
                    "error_centre": _length(0.001, "position error std at the workspace centre"),
                    "error_edge": _length(0.003, "position error std at the workspace edge"),
                    "error_max": _length(0.005, "largest position error (003: up to 5 mm)"),
                    "workspace_centre": Field(list, "length", [0.5, 0.0], (-5.0, 5.0), "x, y", length=2),
                    "workspace_half": Field(
                        list, "length", [0.25, 0.1], (1e-3, 5.0), "half extents (003: 0.5 x 0.2 m)", length=2
                    ),
                    "angle_error": Field(float, "angle", 0.005, (0.0, 1.0), "orientation error std"),
                    "bias": Field(
                        list,
                        "length",
                        [0.0, 0.0, 0.0],
                        (-1.0, 1.0),
                        "systematic position error x, y, z in the world (a calibration offset), added to "
                        "every estimate after the random error",
                        length=3,
                    ),
                    "follows_mount": Field(
                        bool,
                        default=False,
                        doc="on a compliant mount, the estimate moves with the part, its error fixed to it: the "
                        "part is held by a second arm whose kinematics report it (001); else one snapshot",
                    ),
                    "kind": Field(
                        str,
                        default="error_model",
                        choices=("error_model", "camera"),
                        doc="error_model: the true pose plus the errors above; camera: the pose LocateHole "
                        "finds in the cell's camera frame (002 sec. 2), none before it has run",
                    ),
                },
                "vision estimate of the hole pose",
            ),
            "cameras": Field(
                object,
                default=[],
                doc="RGB-D cameras (a list of camera mappings, at most one so far: the `camera` capability)",
            ),
        },
        "sensor models",
    ),
    "physics": Section(
        {
            "timestep": Field(float, "time", 0.001, (1e-5, 0.01), "MuJoCo timestep"),
            "integrator": Field(str, default="implicitfast", choices=("implicitfast", "implicit", "euler", "rk4")),
            "cone": Field(str, default="elliptic", choices=("elliptic", "pyramidal")),
            "impratio": Field(float, "dimensionless", 10.0, (1.0, 1000.0)),
            "solver": Field(str, default="newton", choices=("newton", "cg", "pgs")),
            "solref": Field(list, None, [0.004, 1.0], None, "contact time constant (s) and damping ratio", length=2),
            "solimp": Field(
                list, None, [0.95, 0.99, 0.0005], None, "contact impedance dmin, dmax, width (m)", length=3
            ),
            "margin": _length(0.0, "contact margin"),
            "penetration_limit": _length(0.001, "a contact deeper than this ends the episode"),
        },
        'MuJoCo options (docs/design.md, "Cells": measured for 25.0 mm in 25.3 mm)',
    ),
    "random": Section(
        {
            "start_from": Field(
                str,
                default="hole",
                choices=("hole", "perceived"),
                doc="the peg starts above the true or the perceived hole",
            ),
            "peg_offset": _range("length", [0.0, 0.0], "radial offset of the peg tip from the hole axis"),
            "peg_height": _range("length", [0.005, 0.005], "tip height above the hole entry"),
            "peg_tilt": _range("angle", [0.0, 0.0], "peg axis tilt at any azimuth (000: 20-50 deg)"),
            "peg_axial": _range("angle", [0.0, 0.0], "turn about the peg axis (001: 0-180 deg)"),
            "hole_shift": _range("length", [0.0, 0.0], "fixture shift in x, and in y unless hole_shift_y is given"),
            "hole_shift_y": _range("length", None, "fixture shift in y where it differs from x's (003: 0.5 x 0.2 m)"),
            "hole_yaw": _range("angle", [0.0, 0.0], "fixture yaw"),
            "hole_tilt": _range("angle", [0.0, 0.0], "added to fixture.tilt"),
            "hole_tilt_direction": _range("angle", [0.0, 0.0], "added to fixture.tilt_direction"),
            "friction": _range("dimensionless", [0.3, 0.3], "sliding friction of every contact"),
        },
        "per-episode draws, uniform in each range, from the episode seed",
    ),
    "success": Section(
        {
            "depth": _length(REQUIRED, "insertion depth that counts as inserted", 0.0, 1.0),
            "angle": Field(float, "angle", 0.05, (0.0, 1.6), "peg and hole axes aligned within this"),
        },
        "the `inserted` predicate",
        required=True,
    ),
}


def cell_names() -> list[str]:
    return sorted(p.stem for p in CELLS_DIR.glob("*.yaml"))


def resolve(ref: str | Path) -> Path:
    """A bare name (`round_hole`) is a shipped cell; anything else is a path."""
    text = str(ref)
    if not text.endswith((".yaml", ".yml")) and "/" not in text:
        path = CELLS_DIR / f"{text}.yaml"
        if not path.exists():
            names = cell_names()
            raise InputError(
                [
                    Diagnostic(
                        text, 0, 0, f"no cell named '{text}'{did_you_mean(text, names)}; shipped: {', '.join(names)}"
                    )
                ]
            )
        return path
    return Path(text)


def _pair(values: list[float]) -> Range:
    return Range(values[0], values[1])


def _check_geometry(v: dict[str, Any], node: Node, diags: list[Diagnostic]) -> None:
    """What the schema alone cannot see: the peg must fit the hole, ranges must be ordered."""
    fixture = node.value.get("fixture")
    peg = node.value.get("peg")
    if fixture is None or peg is None or "hole" not in fixture.value:
        return
    hole, p = v["fixture"]["hole"], v["peg"]
    if {"size", "shape"} <= hole.keys() and {"size", "shape"} <= p.keys():
        if hole["shape"] != p["shape"]:
            diags.append(peg.value.get("shape", peg).diag(f"a {p['shape']} peg cannot go into a {hole['shape']} hole"))
        elif p["size"] >= hole["size"]:
            diags.append(
                peg.value.get("size", peg).diag(
                    f"peg size {p['size'] * 1e3:g} mm does not fit the {hole['size'] * 1e3:g} mm hole"
                )
            )
    if p.get("key_width", 0) > hole.get("key_width", 0) or p.get("key_height", 0) > hole.get("key_depth", 0):
        diags.append(peg.value.get("key_width", peg).diag("the peg's key tab does not fit the hole's key slot"))
    random = node.value.get("random")
    for name, values in v.get("random", {}).items():
        if isinstance(values, list) and values[0] > values[1] and random is not None and name in random.value:
            diags.append(random.value[name].diag(f"{name}: low {values[0]:g} is above high {values[1]:g}"))
    _check_fit(v, node, diags)


def _written(node: Node, dotted: str) -> Node:
    """The node of `a.b.c` where the file wrote it, else of its nearest written section: where a
    diagnostic about that value points."""
    for part in dotted.split("."):
        child = node.value.get(part) if node.is_mapping else None
        if child is None:
            return node
        node = child
    return node


def _check_fit(v: dict[str, Any], node: Node, diags: list[Diagnostic]) -> None:
    """Values each valid alone that cannot work together, reported at the value that breaks it:
    the physics would step a different control period, or the parts could not be built."""

    def refuse(dotted: str, message: str) -> None:
        diags.append(_written(node, dotted).diag(message))

    period, step = v["control_period"], v["physics"]["timestep"]
    steps = period / step
    if abs(steps - round(steps)) > 1e-6 * steps:  # sim.physics steps round(period / timestep) times a tick
        where = "control_period" if "control_period" in node.value else "physics.timestep"
        refuse(where, f"control_period {period * 1e3:g} ms is not a whole number of {step * 1e3:g} ms timesteps")
    peg, hole = v["peg"], v["fixture"]["hole"]
    if peg["chamfer"] >= peg["size"] / 2:
        refuse("peg.chamfer", f"chamfer {peg['chamfer'] * 1e3:g} mm does not fit the {peg['size'] * 1e3:g} mm peg")
    if peg["grasp"] > peg["length"] and v["hand"]["kind"] == "none":  # a hand's flange is above the peg
        refuse("peg.grasp", f"grasp {peg['grasp'] * 1e3:g} mm is beyond the {peg['length'] * 1e3:g} mm peg")
    hand = v["hand"]
    if hand["kind"] != "none" and peg["grasp"] < peg["length"] + hand["palm_thickness"]:
        room = (peg["length"] + hand["palm_thickness"]) * 1e3
        refuse(
            "peg.grasp", f"grasp {peg['grasp'] * 1e3:g} mm puts the palm into the peg: a hand needs {room:g} mm or more"
        )
    if hand["kind"] != "none" and max(abs(t) for t in v["random"]["peg_tilt"]) > 0:
        refuse("random.peg_tilt", "a hand cell's peg stands upright on the table: peg_tilt must be 0")
    if hand["kind"] != "none" and v["embodiment"]["kind"] == "dual_ur5e":
        refuse("embodiment.kind", "a hand on a dual-arm cell is embodiment dual_arm_hands, not dual_ur5e")
    if hand["kind"] == "none" and v["embodiment"]["kind"] == "dual_arm_hands":
        refuse("embodiment.kind", "embodiment dual_arm_hands needs a hand: hand.kind four_finger")
    if v["embodiment"]["holder_grip"] == "hand":
        _check_handle(v, refuse)
    if v["success"]["depth"] > hole["depth"]:
        depth, bore = v["success"]["depth"] * 1e3, hole["depth"] * 1e3
        refuse("success.depth", f"success depth {depth:g} mm is deeper than the {bore:g} mm hole")
    if v["random"]["friction"][0] < 0:
        refuse("random.friction", f"friction: {v['random']['friction'][0]:g} is negative")
    sleeve = peg["compliance"]
    if sleeve["kind"] == "sleeve":
        low, high = sleeve["stiffness"]
        if not 0 < low <= high:
            message = f"stiffness: [{low:g}, {high:g}] N/m is not an ordered range of positive values"
            refuse("peg.compliance.stiffness", message)
        if 2 * sleeve["thickness"] >= peg["size"]:
            refuse("peg.compliance.thickness", f"a {sleeve['thickness'] * 1e3:g} mm sleeve leaves the peg no core")
        if v["hand"]["kind"] != "none":  # both set geom priority 1: MuJoCo would mix the two contacts
            refuse(
                "peg.compliance.kind", "a sleeved peg in a hand: the fingertips' and the sleeve's contacts would mix"
            )
    for name in ("peg_tilt", "hole_tilt"):
        if max(abs(t) for t in v["random"][name]) > math.pi:
            refuse(f"random.{name}", f"{name}: a tilt lies within 180 deg")
    if v["embodiment"]["kind"] != "floating" and v["physics"]["integrator"] == "rk4":
        # sim.physics steps a jointed arm as mj_step1, its torques, mj_step2: MuJoCo has no such split for RK4
        where = "physics.integrator" if "integrator" in node.value.get("physics", node).value else "embodiment.kind"
        refuse(where, f"embodiment {v['embodiment']['kind']} computes torques every step: not with the rk4 integrator")


def _check_handle(v: dict[str, Any], refuse: Callable[[str, str], None]) -> None:
    """A holding hand needs the hand cell, and a handle its fingers reach round below the part
    (they close `PreShape`'s default 34 mm below the palm, which rests on the handle's end)."""
    if v["embodiment"]["kind"] != "dual_arm_hands":
        refuse("embodiment.holder_grip", f"holder_grip hand is for dual_arm_hands, not {v['embodiment']['kind']}")
        return
    handle, hand = v["fixture"]["handle"], v["hand"]
    if handle["size"] <= 0:
        refuse("fixture.handle.size", "holder_grip hand: the part needs a handle for the hand (fixture.handle.size)")
    elif handle["length"] < HANDLE_REACH + hand["tip_radius"]:
        room = (HANDLE_REACH + hand["tip_radius"]) * 1e3
        refuse(
            "fixture.handle.length",
            f"a {handle['length'] * 1e3:g} mm handle is too short for the fingers: {room:g} mm or more",
        )


MAX_BORE_PIECES = 1024
"""The most convex pieces the bores of one plate may take, holes x `ring_boxes` (docs/guide/
cells.md): MuJoCo's compile time and every step's collision work grow with them (a plate of 300
holes took 43 s and 1.5 GB for one episode), so a cell beyond it is refused before it compiles.
The shipped cells use at most 6 x 32 = 192."""


def _holes(v: dict[str, Any], node: Node, diags: list[Diagnostic]) -> tuple[HoleConfig, ...]:
    holes = [v["fixture"]["hole"]]
    fixture, fixture_values = node.value["fixture"], v["fixture"]
    nodes = [fixture.value["hole"]]
    others = fixture.value.get("other_holes")
    ring = fixture_values["ring_boxes"]
    if others is not None and others.is_sequence and (1 + len(others.value)) * ring > MAX_BORE_PIECES:
        count = 1 + len(others.value)
        message = (
            f"{count} holes x {ring} ring_boxes = {count * ring:,} convex pieces, more than the limit of "
            f"{MAX_BORE_PIECES:,}: fewer holes, or fewer ring_boxes"
        )
        diags.append(others.diag(message))
    elif others is not None:
        if not others.is_sequence:
            diags.append(others.diag("other_holes: expected a list of hole mappings"))
        else:
            holes += [check_mapping(item, HOLE, diags, owner="fixture.other_holes") for item in others.value]
            nodes += others.value
    half_x, half_y = fixture_values["size"][0] / 2, fixture_values["size"][1] / 2
    plate = f"{fixture_values['size'][0] * 1e3:g} x {fixture_values['size'][1] * 1e3:g} mm"
    for hole, where in zip(holes, nodes, strict=True):
        if hole.get("chamfer", 0.0) >= hole.get("depth", 1.0):
            chamfer, depth = hole["chamfer"] * 1e3, hole["depth"] * 1e3
            diags.append(where.value["chamfer"].diag(f"chamfer {chamfer:g} mm does not fit the {depth:g} mm deep hole"))
        if len(hole) == len(HOLE):  # the hole's edge, chamfer and key slot stay inside the plate
            reach = hole["size"] / 2 + hole["chamfer"]
            if abs(hole["x"]) + reach + hole["key_depth"] >= half_x or abs(hole["y"]) + reach >= half_y:
                diags.append(_written(where, "size").diag(f"the hole does not fit inside the {plate} plate"))
    return tuple(HoleConfig(**h) for h in holes if len(h) == len(HOLE))


def _cameras(v: dict[str, Any], node: Node, diags: list[Diagnostic]) -> tuple[CameraConfig, ...]:
    """`sensors.cameras`, each mapping checked against CAMERA where the file wrote it."""
    sensors = node.value.get("sensors")
    written = sensors.value.get("cameras") if sensors is not None and sensors.is_mapping else None
    if written is None:
        if v["sensors"]["perception"]["kind"] == "camera":
            diags.append(_written(node, "sensors.perception.kind").diag("perception kind camera needs a camera"))
        return ()
    if not written.is_sequence:
        diags.append(written.diag("cameras: expected a list of camera mappings"))
        return ()
    if len(written.value) > 1:
        diags.append(written.value[1].diag("cameras: one camera per cell so far (the `camera` capability)"))
    cameras = []
    for item in written.value[:1]:
        c = check_mapping(item, CAMERA, diags, owner="sensors.cameras")
        if len(c) != len(CAMERA):
            continue
        near, far = c["depth_range"]
        if near >= far:
            diags.append(item.value["depth_range"].diag(f"depth_range: near {near:g} m is not below far {far:g} m"))
        if max(abs(p - t) for p, t in zip(c["position"], c["target"], strict=True)) < 1e-6:
            diags.append(item.value["target"].diag("target: the camera cannot look at its own position"))
        width, height = c["resolution"]
        if width != int(width) or height != int(height):
            diags.append(item.value["resolution"].diag("resolution: whole pixels"))
        cameras.append(
            CameraConfig(
                name=c["name"],
                mount=c["mount"],
                position=tuple(c["position"]),
                target=tuple(c["target"]),
                width=int(width),
                height=int(height),
                fovy=c["fovy"],
                depth_range=(near, far),
                depth_noise=c["depth_noise"],
                rgb_noise=c["rgb_noise"],
            )
        )
    if v["sensors"]["perception"]["kind"] == "camera":
        if not written.value:  # a camera written wrongly has its own diagnostics
            diags.append(_written(node, "sensors.perception.kind").diag("perception kind camera needs a camera"))
        if v["random"]["start_from"] == "perceived":
            diags.append(
                _written(node, "random.start_from").diag(
                    "start_from perceived: with perception kind camera there is no estimate before LocateHole"
                )
            )
    return tuple(cameras)


def _config(
    v: dict[str, Any], holes: tuple[HoleConfig, ...], cameras: tuple[CameraConfig, ...], source: str
) -> CellConfig:
    fx, peg, arm = v["fixture"], v["peg"], v["embodiment"]
    ft, per, phys, rnd = v["sensors"]["force_torque"], v["sensors"]["perception"], v["physics"], v["random"]
    shift_y = rnd["hole_shift_y"] if rnd["hole_shift_y"] is not None else rnd["hole_shift"]
    return CellConfig(
        name=v["name"],
        doc=v["doc"],
        fixture=FixtureConfig(
            kind=fx["kind"],
            holes=holes,
            size_x=fx["size"][0],
            size_y=fx["size"][1],
            floor=fx["floor"],
            ring_boxes=fx["ring_boxes"],
            position=tuple(fx["position"]),
            tilt=fx["tilt"],
            tilt_direction=fx["tilt_direction"],
            yaw=fx["yaw"],
            mount=fx["mount"],
            mount_stiffness=(fx["mount_stiffness"], fx["mount_rot_stiffness"]),
            mount_damping=(fx["mount_damping"], fx["mount_rot_damping"]),
            mass=fx["mass"],
            handle_size=fx["handle"]["size"],
            handle_length=fx["handle"]["length"],
            stand_drop=fx["handle"]["stand_drop"],
        ),
        peg=PegConfig(
            shape=peg["shape"],
            size=peg["size"],
            length=peg["length"],
            chamfer=peg["chamfer"],
            key_width=peg["key_width"],
            key_length=peg["key_length"],
            key_height=peg["key_height"],
            mass=peg["mass"],
            grasp_length=peg["grasp"],
            compliance=PegCompliance(
                kind=peg["compliance"]["kind"],
                stiffness=tuple(peg["compliance"]["stiffness"]),
                damping_ratio=peg["compliance"]["damping_ratio"],
                thickness=peg["compliance"]["thickness"],
            ),
        ),
        embodiment=EmbodimentConfig(
            kind=arm["kind"],
            mass=arm["mass"],
            inertia=arm["inertia"],
            servo_stiffness=(arm["servo_stiffness"], arm["servo_rot_stiffness"]),
            servo_damping=(arm["servo_damping"], arm["servo_rot_damping"]),
            max_force=arm["max_force"],
            wrist_range=arm["wrist_range"],
            base=tuple(arm["base"]),
            base_yaw=arm["base_yaw"],
            min_manipulability=arm["min_manipulability"],
            holder_base=tuple(arm["holder_base"]),
            holder_base_yaw=arm["holder_base_yaw"],
            holder_stiffness=(arm["holder_stiffness"], arm["holder_rot_stiffness"]),
            holder_damping=(arm["holder_damping"], arm["holder_rot_damping"]),
            holder_grip=arm["holder_grip"],
            inertia_shaping=arm["inertia_shaping"],
        ),
        force_sensor=ForceSensorConfig(
            bias=tuple(ft["bias"]),
            noise=(ft["force_noise"], ft["torque_noise"]),
            rate=ft["rate"],
            filter=ft["filter"],
            window=ft["window"],
            process_noise=ft["process_noise"],
            compensate_bias=ft["zeroed"],
        ),
        perception=PerceptionConfig(
            error_centre=per["error_centre"],
            error_edge=per["error_edge"],
            error_max=per["error_max"],
            workspace_centre=tuple(per["workspace_centre"]),
            workspace_half=tuple(per["workspace_half"]),
            angle_error=per["angle_error"],
            bias=tuple(per["bias"]),
            follows_mount=per["follows_mount"],
            kind=per["kind"],
        ),
        physics=PhysicsConfig(
            timestep=phys["timestep"],
            integrator=phys["integrator"],
            cone=phys["cone"],
            impratio=phys["impratio"],
            solver=phys["solver"],
            solref=tuple(phys["solref"]),
            solimp=tuple(phys["solimp"]),
            margin=phys["margin"],
            penetration_limit=phys["penetration_limit"],
        ),
        random=RandomConfig(
            start_from=rnd.pop("start_from"),
            **{name: _pair(values) for name, values in {**rnd, "hole_shift_y": shift_y}.items()},
        ),
        success=SuccessConfig(depth=v["success"]["depth"], angle=v["success"]["angle"]),
        control_period=v["control_period"],
        time_limit=v["time_limit"],
        source=source,
        hand=_hand(v["hand"]),
        cameras=cameras,
    )


def _hand(h: dict[str, Any]) -> HandConfig | None:
    if h["kind"] == "none":
        return None
    return HandConfig(
        base_radius=h["base_radius"],
        palm_thickness=h["palm_thickness"],
        palm_mass=h["palm_mass"],
        link_lengths=tuple(h["link_lengths"]),
        link_radius=h["link_radius"],
        tip_radius=h["tip_radius"],
        finger_mass=h["finger_mass"],
        tip_friction=h["tip_friction"],
        tip_torsional_friction=h["tip_torsional_friction"],
        tip_rolling_friction=h["tip_rolling_friction"],
        abduction_range=tuple(h["abduction_range"]),
        flexion_range=tuple(h["flexion_range"]),
        rest_flexion=tuple(h["rest_flexion"]),
        joint_damping=h["joint_damping"],
        joint_friction=h["joint_friction"],
        armature=h["armature"],
        max_torque=h["max_torque"],
        peg_stand=tuple(h["peg_stand"]),
        table_size=tuple(h["table_size"]),
    )


def _checked(
    ref: str | Path, overrides: Mapping[str, Any] | None
) -> tuple[Path, dict[str, Any], tuple[HoleConfig, ...], tuple[CameraConfig, ...]]:
    """The file, its checked values (SI, nested as SCHEMA), its holes and cameras; every problem
    raised."""
    path = resolve(ref)
    root = load_file(path)
    if not root.is_mapping:
        raise InputError([root.diag("a cell file is a mapping")])
    for dotted, value in (overrides or {}).items():
        apply_override(root, dotted, value, "--cell-param")
    diags: list[Diagnostic] = []
    values = check_mapping(root, SCHEMA, diags)
    if not diags:
        _check_geometry(values, root, diags)
    holes = _holes(values, root, diags) if not diags else ()
    cameras = _cameras(values, root, diags) if not diags else ()
    if diags:
        raise InputError(diags)
    return path, values, holes, cameras


def load_cell_values(ref: str | Path, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Every parameter's value (SI, nested as SCHEMA) after the file and `overrides`: what
    `pegbt cell params CELL` shows. Raises `InputError` as `load_cell_config` does."""
    return _checked(ref, overrides)[1]


def load_cell_config(ref: str | Path, overrides: Mapping[str, Any] | None = None) -> CellConfig:
    """Load and check a cell file; raises `InputError` with every problem found. `overrides`
    map dotted paths (`fixture.tilt`) to values as written on the command line (`"20 deg"`)."""
    path, values, holes, cameras = _checked(ref, overrides)
    return _config(values, holes, cameras, str(path))
