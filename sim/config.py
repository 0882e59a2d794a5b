"""A cell's parameters as plain frozen dataclasses, SI units, no mujoco import.

`sim.cellfile` fills these from a YAML cell file; the builders in `sim` read only these.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class HoleConfig:
    """One hole in a fixture's top face, in the fixture frame (top face at z = 0)."""

    shape: str  # "round" | "square"
    size: float  # diameter (round) or side (square)
    depth: float
    x: float = 0.0
    y: float = 0.0
    key_width: float = 0.0  # a key slot along the hole's +x; 0 means none
    key_depth: float = 0.0  # how far the slot reaches beyond the bore, radially
    chamfer: float = 0.0  # 45 deg chamfer leg at the bore's entry (not along a key slot); 0: none


@dataclass(frozen=True)
class FixtureConfig:
    kind: str  # "round_hole" | "large_hole" | "keyhole" | "inclined_lock" | "cranfield"
    holes: tuple[HoleConfig, ...]  # the first is the one the peg goes into
    size_x: float  # plate extent
    size_y: float
    floor: float  # thickness below the deepest hole
    ring_boxes: int  # convex pieces around a round hole, one per side of its polygon (docs/design.md, "Cells": 32)
    position: tuple[float, float, float]  # top face centre in world
    tilt: float  # inclination of the hole axis from world z (004: up to 35 deg)
    tilt_direction: float  # azimuth towards which it leans: any mix of the two horizontal axes
    yaw: float
    mount: str  # "rigid" | "compliant"
    mount_stiffness: tuple[float, float]  # N/m, N m/rad (a second arm holding it: 001, 004)
    mount_damping: tuple[float, float]
    mass: float
    # a handle under the part, coaxial with the hole, for a hand to hold it by (001 Fig. 1's left
    # hand): its diameter (0: none) and length
    handle_size: float = 0.0
    handle_length: float = 0.0
    stand_drop: float = 0.0  # a hand-held part starts on its stand this far below its assembly pose


@dataclass(frozen=True)
class PegCompliance:
    """A soft sleeve over a rigid core (000's silicone peg): its contacts yield with the declared
    stiffness, modelled as a soft contact layer (solref as stiffness and damping, `sim.fixtures`)."""

    kind: str = "rigid"  # "rigid" | "sleeve"
    stiffness: tuple[float, float] = (0.0, 0.0)  # N/m: the sleeve's contact stiffness lies in [low, high]
    damping_ratio: float = 1.0
    thickness: float = 0.0  # m: how far a contact may press in before it reaches the core


@dataclass(frozen=True)
class PegConfig:
    shape: str  # "round" | "square"
    size: float  # diameter or side
    length: float
    chamfer: float  # 45 deg leg at the tip
    key_width: float  # a key tab on the peg's +x side; 0 means none
    key_length: float  # along the peg axis, from the tip
    key_height: float  # radial protrusion beyond the peg surface
    mass: float
    grasp_length: float  # from the tip up to the wrist flange
    compliance: PegCompliance = field(default_factory=PegCompliance)


@dataclass(frozen=True)
class EmbodimentConfig:
    kind: str  # "floating" | "ur5e" | "dual_ur5e" | "dual_arm_hands"
    mass: float  # effective moving mass of the arm at the flange
    inertia: float
    servo_stiffness: tuple[float, float]  # twist-mode tracking servo, linear and angular
    servo_damping: tuple[float, float]
    max_force: float  # actuator saturation, N (and N m for torques / 10)
    wrist_range: float = 6.283185307179586  # rad (360 deg): largest turn about the peg axis from the start
    base: tuple[float, float, float] = (0.0, 0.0, 0.0)  # ur5e: the arm's base (DH frame 0) in world
    base_yaw: float = 0.0  # and its turn about the vertical
    min_manipulability: float = 1e-3  # ur5e: |det J| below this ends the episode (a singularity), m^3
    holder_base: tuple[float, float, float] = (1.0, 0.0, 0.0)  # dual_ur5e: the holding arm's base in world
    holder_base_yaw: float = 0.0
    holder_stiffness: tuple[float, float] = (1000.0, 50.0)  # 001 eq. 15 k_p (N/m, 500-1000), and N m/rad
    holder_damping: tuple[float, float] = (150.0, 5.0)  # N s/m, N m s/rad
    holder_grip: str = "weld"  # "weld": welded at its flange | "hand": a second hand grasps the part's handle
    inertia_shaping: bool = True  # the peg arm renders `mass`, `inertia` at its tcp (`sim.inertia_shaping`)

    @property
    def holds_fixture(self) -> bool:
        """A second UR5e holds the fixture (`sim.holder`)."""
        return self.kind in ("dual_ur5e", "dual_arm_hands")

    @property
    def holder_has_hand(self) -> bool:
        """The holding arm carries a second hand, which grasps and lifts the part (001 Fig. 1)."""
        return self.holds_fixture and self.holder_grip == "hand"


@dataclass(frozen=True)
class ForceSensorConfig:
    bias: tuple[float, ...]  # 6: N, N m, in the sensor frame
    noise: tuple[float, float]  # std of force (N) and torque (N m) noise
    rate: float  # Hz
    filter: str  # "none" | "moving_mean" | "kalman"
    window: int  # moving-mean samples
    process_noise: float  # kalman: std of the wrench's random walk per sample
    compensate_bias: bool  # the sensor was zeroed at start (004 eq. 1-2, F_0, T_0)


@dataclass(frozen=True)
class PerceptionConfig:
    error_centre: float  # typical position error (std) at the workspace centre, m
    error_edge: float  # at the workspace edge
    error_max: float  # clip (003: up to 5 mm)
    workspace_centre: tuple[float, float]
    workspace_half: tuple[float, float]  # 003: 0.5 x 0.2 m area
    angle_error: float  # std of orientation error, rad
    bias: tuple[float, float, float]  # systematic position error (calibration offset), m
    follows_mount: bool  # the estimate moves with a compliant mount (a holding arm's kinematics)
    kind: str = "error_model"  # "error_model" | "camera": the estimate LocateHole reports (002 sec. 2)


@dataclass(frozen=True)
class CameraConfig:
    """An RGB-D camera (002 sec. 2: a RealSense D455), fixed in the world or on the wrist."""

    name: str
    mount: str  # "fixed": position and target in world | "wrist": in the `tcp` frame, moving with the peg
    position: tuple[float, float, float]
    target: tuple[float, float, float]  # the point the optical axis passes through
    width: int  # pixels
    height: int
    fovy: float  # vertical field of view, rad
    depth_range: tuple[float, float]  # m; depth outside it reads 0 (nothing seen)
    depth_noise: float  # std of the depth error, m
    rgb_noise: float  # std of the colour noise, in 0-255 levels


@dataclass(frozen=True)
class PhysicsConfig:
    timestep: float
    integrator: str
    cone: str
    impratio: float
    solver: str
    solref: tuple[float, float]
    solimp: tuple[float, float, float]
    margin: float
    penetration_limit: float  # an episode ends when any contact is deeper than this


@dataclass(frozen=True)
class Range:
    low: float
    high: float


@dataclass(frozen=True)
class RandomConfig:
    start_from: str  # "hole" | "perceived": what the start pose is relative to
    peg_offset: Range  # radial offset of the peg tip from the hole axis
    peg_height: Range  # tip height above the hole entry along the hole axis
    peg_tilt: Range  # 000: 20-50 deg initial tilt, any azimuth
    peg_axial: Range  # rotation about the peg axis (001: 0-180 deg)
    hole_shift: Range  # fixture position offset in x
    hole_shift_y: Range  # and in y (the file's hole_shift where it gives no hole_shift_y)
    hole_yaw: Range
    hole_tilt: Range  # added to the fixture's tilt
    hole_tilt_direction: Range  # added to its direction
    friction: Range


@dataclass(frozen=True)
class SuccessConfig:
    depth: float
    angle: float  # axes aligned within this


@dataclass(frozen=True)
class HandConfig:
    """A four-finger hand on the end effector's flange, holding a free peg by friction (001
    sec. III, V.A); `sim.hand` builds it."""

    base_radius: float  # the fingers' bases round the palm's axis
    palm_thickness: float
    palm_mass: float
    link_lengths: tuple[float, float, float]  # the three phalanges, base to tip
    link_radius: float
    tip_radius: float
    finger_mass: float  # each finger, links and tip
    tip_friction: float  # sliding; the fingertip geom's friction wins the contact (priority)
    tip_torsional_friction: float  # m
    tip_rolling_friction: float  # m
    abduction_range: tuple[float, float]  # rad
    flexion_range: tuple[float, float]
    joint_damping: float  # N m s/rad
    joint_friction: float  # Coulomb, N m (what eq. 12's tau_f compensates)
    armature: float  # kg m^2, the motor's reflected inertia
    max_torque: float  # N m per joint
    rest_flexion: tuple[float, float, float]  # each finger's flexions at the start (rad)
    peg_stand: tuple[float, float, float]  # where the peg's tip stands on the table at the start
    table_size: tuple[float, float]  # the table's top, centred under the peg stand


@dataclass(frozen=True)
class CellConfig:
    name: str
    doc: str
    fixture: FixtureConfig
    peg: PegConfig
    embodiment: EmbodimentConfig
    force_sensor: ForceSensorConfig
    perception: PerceptionConfig
    physics: PhysicsConfig
    random: RandomConfig
    success: SuccessConfig
    control_period: float
    time_limit: float
    source: str = field(default="", compare=False)  # the file it came from
    hand: HandConfig | None = None  # None: the peg is fixed to the flange (a rigid grasp)
    cameras: tuple[CameraConfig, ...] = ()  # sensors.cameras: at most one, the `camera` capability

    @property
    def target_hole(self) -> HoleConfig:
        return self.fixture.holes[0]
