"""The admittance family: the six states of 004's lock insertion (Fig. 4) as leaves. S1
Approach is position control (pegbt.skills.leaves.servo.ApproachHole); S2 Contact to S6
Complete run the one velocity admittance controller (004 eq. 9) with their own M_d, B_d, F_d
(004 Table 3) and exit on C2-C5. Align, Fit and Insertion take the torque set-points t_dx, t_dy
from the contact-state classifier each tick (004 Table 4). The tree file holds the tables as
parameter values; the defaults here are the same. Insertion's depth (C5) is measured against
the perceived hole.

Heights: the contact point is where C2 held; the drop dh is how far the tip has since moved
along the peg's own axis (004 Fig. 9's p_z^c), which is the hole axis once the peg is aligned."""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from py_trees.common import Status

from pegbt.core.entries import Entry
from pegbt.core.fields import DAMPING, INERTIA, WRENCH, Field
from pegbt.core.pose import Pose
from pegbt.core.units import UnitError
from pegbt.core.vectors import clip_norm, norm, rotate6
from pegbt.skills.archive import ArchiveError
from pegbt.skills.base import Skill
from pegbt.skills.contact_state.classifier import DEFAULT_MODEL, ROLE, load, resolve
from pegbt.skills.contact_state.labels import TABLE4_TORQUES
from pegbt.skills.contact_state.window import INPUTS, WrenchWindow
from pegbt.skills.controllers.admittance import Admittance
from pegbt.skills.controllers.spiral import ArchimedeanSpiral
from pegbt.skills.entries import ALIGN_TRIES, CONTACT_POINT, FT_WINDOW, RUNAWAY
from pegbt.skills.geometry import axial_error, insertion_depth, tilt, upright
from pegbt.skills.registry import register
from pegbt.skills.timing import HeldFor

# 004 Table 3: M_d, B_d and F_d per state (SI: kg, kg m^2; N s/m, N m s/rad; N, N m)
TABLE3: dict[str, dict[str, list[float]]] = {
    "S2": {
        "inertia": [50, 50, 80, 0.5, 0.5, 0.5],
        "damping": [1e3, 1e3, 1e3, 10, 10, 10],
        "wrench": [0, 0, 10, 0, 0, 0],
    },
    "S3": {
        "inertia": [50, 50, 50, 0.08, 0.08, 0.5],
        "damping": [1e3, 1e3, 1e3, 1.6, 1.6, 10],
        "wrench": [0, 0, 10, 0, 0, 0],
    },
    "S4": {"inertia": [50, 50, 50, 0.1, 0.1, 0.5], "damping": [1e3, 1e3, 1e3, 2, 2, 10], "wrench": [0, 0, 12, 0, 0, 0]},
    "S5": {
        "inertia": [50, 50, 50, 0.5, 0.5, 0.5],
        "damping": [1e3, 1e3, 1e3, 10, 10, 10],
        "wrench": [0, 0, 20, 0, 0, 0],
    },
    "S6": {
        "inertia": [50, 50, 50, 0.5, 0.5, 0.5],
        "damping": [1e3, 1e3, 1e3, 10, 10, 10],
        "wrench": [0, 0, 0, 0, 0, 0],
    },
}


def sliding(velocity: np.ndarray, axis: np.ndarray, slide_speed: float) -> bool:
    """C3's test for a slide across the part: the tip moves sideways faster than `slide_speed`
    and faster than along the peg axis. Sliding down a plate inclined by less than 45 deg to the
    peg moves the tip more across than along its axis; dropping into the bore the other way."""
    along = float(velocity @ axis)
    sideways = norm(velocity - along * axis)
    return sideways > slide_speed and sideways > abs(along)


def tilt_from_vertical(tcp: Pose) -> float:
    """Angle (rad) of the peg axis from vertical, the orientation S1 leaves the peg in."""
    return float(np.arccos(np.clip(tcp.z_axis[2], -1.0, 1.0)))


def _gains(state: str) -> dict[str, Field]:
    row = TABLE3[state]
    return {
        "inertia": Field(list, INERTIA, default=row["inertia"], length=6, doc="M_d (004 Table 3): kg, kg m^2"),
        "damping": Field(list, DAMPING, default=row["damping"], length=6, doc="B_d (004 Table 3): N s/m, N m s/rad"),
        "wrench": Field(list, WRENCH, default=row["wrench"], length=6, doc="F_d (004 Table 3) in tcp: N, N m"),
    }


LOST = {
    "lost_force": Field(float, "force", default=1.0, range=(0.0, 100.0), doc="axial force below which contact is lost"),
    "lost_time": Field(float, "time", default=0.15, range=(0.0, 10.0), doc="how long before contact counts as lost"),
    "lost_travel": Field(
        float,
        "length",
        default=0.001,
        range=(0.0, 0.1),
        doc="unless the tip went this much deeper meanwhile: a peg running free down the bore is going in",
    ),
}

KEY_YAW = {
    "key_yaw_gain": Field(
        float,
        "frequency",
        default=0.0,
        range=(0.0, 50.0),
        doc="V_d about the peg axis (eq. 9): this rate times the key's turn from the perceived slot, "
        "measured as if the peg were tilted onto the perceived hole axis. Turns about changing axes "
        "(S1 to vertical, then Table 4's torques) add several degrees of key yaw, and the slot leaves "
        "about 1.3 deg; 0: none",
    ),
}


def _classifier(name: str) -> str:
    """The `model` field's parser: the model loads here, numpy only, so that a bad file is a
    load-time error at the parameter naming it; `load` keeps it for the state's first tick."""
    try:
        load(name)
    except ArchiveError as exc:
        raise UnitError(str(exc)) from None
    return name


CLASSIFIED = {
    "model": Field(
        str,
        default=DEFAULT_MODEL,
        doc="contact-state model (.npz): a path or a file in skills/models",
        parse=_classifier,
        file=resolve,
    ),
    "tdx": Field(list, "torque", default=list(TABLE4_TORQUES[:, 0]), length=12, doc="t_dx per class (004 Table 4)"),
    "tdy": Field(list, "torque", default=list(TABLE4_TORQUES[:, 1]), length=12, doc="t_dy per class (004 Table 4)"),
}


def reading_window() -> WrenchWindow:
    """The classifier's window of F/T and tcp twist: each model takes the channels of its input."""
    return WrenchWindow(channels=INPUTS["ft_twist"])


class AdmittanceState(Skill):
    """One state of 004 Fig. 4 under velocity admittance in the tcp frame. Subclasses name their
    exit condition (`done`) and may set the torques (`torque_setpoint`) or a desired velocity."""

    base_params: ClassVar[dict[str, Field]] = {}
    # every state but S2 goes on from S2's contact point and F/T window
    reads: ClassVar[tuple[Entry | str, ...]] = (CONTACT_POINT, FT_WINDOW)
    needs = frozenset({"arm", "wrist"})
    paper = "004 Fig. 4, eq. 9, Table 3"

    def initialise(self) -> None:
        a = self.args
        self.controller = Admittance(np.array(a["inertia"]), np.array(a["damping"]), self.arm.control_period)
        # start from the current motion, in tcp: states switch without a jolt
        self.controller.reset(self.twist_in_tcp())
        self.started = self.now
        self.low = HeldFor()
        self.touched = False
        self.window: WrenchWindow = self.start_window()
        self.contact_point = self.read("contact_point", None)

    def start_window(self) -> WrenchWindow:
        """The F/T window this state classifies from: S2's, carried on the blackboard."""
        return self.read("ft_window", None) or reading_window()

    def twist_in_tcp(self) -> np.ndarray:
        tcp = self.arm.tcp_pose()
        return rotate6(tcp.rotation.T, self.arm.tcp_twist())

    def drop(self) -> float:
        """dh: travel of the tip along the peg axis since the contact point (004 Fig. 9, p_z^c)."""
        if self.contact_point is None:
            return 0.0
        tcp = self.arm.tcp_pose()
        return float((np.asarray(self.contact_point) - tcp.position) @ tcp.z_axis)

    def done(self, wrench: np.ndarray) -> bool:
        raise NotImplementedError

    def torque_setpoint(self) -> np.ndarray | None:
        return None

    def desired_velocity(self) -> np.ndarray | None:
        return None

    def key_yaw_rate(self) -> float:
        """Angular V_d about the tcp z axis that turns the key tab onto the perceived slot. A turn
        about the peg's own axis changes the axial error of the peg tilted onto the hole axis by
        exactly that turn, so the error can be taken out at any tilt."""
        tcp, hole = self.arm.tcp_pose(), self.perception.perceived_hole_pose()
        return -self.args["key_yaw_gain"] * axial_error(Pose(tcp.position, upright(tcp, hole)), hole)

    def contact_lost(self, wrench: np.ndarray) -> bool:
        """Axial force below `lost_force` for `lost_time` while the tip did not go `lost_travel`
        deeper: the peg has lifted off or slipped away, not dropped into the bore."""
        if "lost_force" not in self.args:
            return False
        if wrench[2] >= self.args["lost_force"]:
            self.low.reset()
            self.touched = True
            return False
        if not self.touched:
            return False  # after a back-off the state first has to come down onto the part again
        tcp = self.arm.tcp_pose()
        if self.low.since is None:
            self.tip_when_low = tcp.position.copy()
        elif (self.tip_when_low - tcp.position) @ tcp.z_axis >= self.args["lost_travel"]:
            self.low.reset()  # moving freely deeper into the bore
            return False
        return self.low.update(True, self.now) > self.args["lost_time"]

    def update(self) -> Status:
        wrench = self.wrist.wrench()
        self.window.push(np.concatenate([wrench, self.twist_in_tcp()]))  # every input a model may take
        if self.done(wrench):
            return Status.SUCCESS
        if self.contact_lost(wrench):
            return self.fail(f"contact lost (axial force {wrench[2]:.1f} N)")
        desired = np.array(self.args["wrench"], float)
        torques = self.torque_setpoint()
        if torques is not None:
            desired[3:5] = torques
        desired_velocity = self.desired_velocity()
        if self.args.get("key_yaw_gain", 0.0) > 0:
            desired_velocity = np.zeros(6) if desired_velocity is None else desired_velocity
            desired_velocity[5] += self.key_yaw_rate()
        velocity = self.controller.step(wrench, desired, desired_velocity)
        self.arm.command_twist(velocity, "tcp")
        return Status.RUNNING


class ClassifiedState(AdmittanceState):
    """A state whose t_dx, t_dy come from the contact-state classifier every tick (004 sec. 3.5)."""

    def initialise(self) -> None:
        super().initialise()
        # a data generator gives an oracle in place of the learnt model (Context.models)
        self.classifier = self.ctx.models.get(ROLE) or load(self.args["model"])
        self.table = np.stack([self.args["tdx"], self.args["tdy"]], axis=1)
        self.state_class: int | None = None

    def torque_setpoint(self) -> np.ndarray | None:
        if not self.window.full:
            return np.zeros(2)
        self.state_class = self.classifier.predict(self.window.array())
        return self.table[self.state_class]


@register
class Contact(AdmittanceState):
    """S2: move along the peg axis under admittance until the contact force is steady (C2)."""

    params = {
        **_gains("S2"),
        **KEY_YAW,
        "force_tolerance": Field(float, "force", default=1.5, range=(0.0, 50.0), doc="C2: |F_z - F_dz| within this"),
        "settle": Field(float, "time", default=0.1, range=(0.0, 5.0), doc="C2: for this long"),
    }
    reads = ()
    writes = (CONTACT_POINT, FT_WINDOW, ALIGN_TRIES)
    needs = frozenset({"arm", "wrist", "perception"})
    paper = "004 Fig. 4, S2"

    def start_window(self) -> WrenchWindow:
        return reading_window()  # S2 starts the window the later states go on with

    def initialise(self) -> None:
        super().initialise()
        self.steady = HeldFor()

    def done(self, wrench: np.ndarray) -> bool:
        steady = abs(wrench[2] - self.args["wrench"][2]) <= self.args["force_tolerance"]
        if not steady or self.steady.update(steady, self.now) < self.args["settle"]:
            return False
        self.write("contact_point", self.arm.tcp_pose().position.copy())
        self.write("ft_window", self.window)
        self.write("align_tries", 0)  # Align's retries after this contact start counting again
        return True


@register
class Align(ClassifiedState):
    """S3: turn the peg by the classified torques while a slow spiral in V_d finds the bore,
    until the tip drops into it (C3)."""

    params = {
        **_gains("S3"),
        **CLASSIFIED,
        **LOST,
        **KEY_YAW,
        "drop_to_fit": Field(float, "length", default=0.002, range=(0.0, 0.1), doc="C3: dh that starts Fit"),
        "search_pitch": Field(float, "length", default=0.0005, range=(1e-5, 0.01), doc="spiral pitch of V_d"),
        "search_speed": Field(float, "velocity", default=0.005, range=(0.0, 0.1), doc="spiral speed; 0: none"),
        "search_radius": Field(float, "length", default=0.004, range=(1e-4, 0.05), doc="spiral stops growing here"),
        "retry_radius": Field(
            float,
            "length",
            default=0.0,
            range=(0.0, 0.05),
            doc="the tries from `outer_try` on after a contact start their spiral this far out instead "
            "of at the centre, so that they reach the perception's error beyond what one try covers "
            "in `align_time` (pi r^2 = pitch x speed x time); 0: every try from the centre",
        ),
        "outer_try": Field(
            int,
            default=3,
            range=(1, 100),
            doc="the first try after a contact that starts `retry_radius` out: the earlier ones search "
            "near the centre first",
        ),
        "centring_gain": Field(
            float,
            "frequency",
            default=2.0,
            range=(0.0, 50.0),
            doc="V_d also pulls the tip at this rate towards the spiral's point around the perceived hole "
            "position, so that the search stays centred there when the tip slid off it in S2; 0: none",
        ),
        "slide_speed": Field(
            float,
            "velocity",
            default=0.002,
            range=(0.0, 0.1),
            doc="C3: while the tip slides sideways faster than this (and than along the peg axis) the "
            "contact point moves with it, so that C3 counts the drop into the bore and not the slide "
            "down the inclined plate",
        ),
        "max_drop_tilt": Field(
            float,
            "angle",
            default=math.pi,
            range=(0.0, math.pi),
            doc="C3 counts no drop while the peg axis is further than this from the perceived hole "
            "axis: tilted 24-33 deg, the tip's edge dips 2 mm into the bore's mouth (case 2, seeds "
            "0-29: 10 of 30 episodes), and from there Fit times out or Insertion jams; pi: any tilt",
        ),
        "max_tilt": Field(
            float,
            "angle",
            default=math.radians(40.0),
            range=(0.0, math.pi),
            doc="runaway tilt: Align fails at once when the peg axis is further than this from vertical, "
            "beyond the lock's inclination range (004 sec. 4; the cell: up to 35 deg), while it is also "
            "further from the perceived hole axis than when Align started (a peg started tilted, as "
            "004's Fig. 3 data are, and turning onto the axis is no runaway), so that its back-off "
            "starts before a false C3 lets Fit and Insertion push the key across the base",
        ),
        "max_axis_tilt": Field(
            float,
            "angle",
            default=math.radians(50.0),
            range=(0.0, math.pi),
            doc="runaway tilt against the perceived hole axis: Align fails when the peg axis is further "
            "than this from it. Above the steepest start (S1 leaves the peg vertical, up to 35 deg off "
            "the axis) plus a turn across it",
        ),
    }
    reads = (CONTACT_POINT, FT_WINDOW, ALIGN_TRIES)
    writes = (CONTACT_POINT, ALIGN_TRIES, RUNAWAY)
    needs = frozenset({"arm", "wrist", "perception"})
    paper = "004 Fig. 4, S3"

    def initialise(self) -> None:
        super().initialise()
        a = self.args
        self.spiral = ArchimedeanSpiral(a["search_pitch"], max(a["search_speed"], 1e-9), a["search_radius"])
        self.start_from_axis: float | None = None  # the peg's tilt from the perceived axis at the first tick
        self.landed = False
        self.write("runaway", False)  # read by the back-off: turn upright only after a runaway
        tries = int(self.read("align_tries", 0) or 0)
        self.write("align_tries", tries + 1)
        # the spiral's clock starts where its radius is retry_radius: r(t)^2 = pitch speed t / pi
        outer = tries + 1 >= a["outer_try"] and a["retry_radius"] > 0
        self.spiral_t0 = math.pi * a["retry_radius"] ** 2 / (a["search_pitch"] * max(a["search_speed"], 1e-9))
        self.spiral_t0 = self.spiral_t0 if outer else 0.0
        if self.contact_point is not None:
            self.contact_point = np.array(self.contact_point, float)

    def update(self) -> Status:
        tcp = self.arm.tcp_pose()
        from_vertical = tilt_from_vertical(tcp)
        from_axis = tilt(tcp, self.perception.perceived_hole_pose())
        if self.start_from_axis is None:
            self.start_from_axis = from_axis
        away = from_vertical > self.args["max_tilt"] and from_axis > self.start_from_axis
        if away or from_axis > self.args["max_axis_tilt"]:
            self.write("runaway", True)
            return self.fail(
                f"runaway tilt: peg axis {math.degrees(from_vertical):.1f} deg from vertical, "
                f"{math.degrees(from_axis):.1f} deg from the perceived hole axis (limits "
                f"{math.degrees(self.args['max_tilt']):.0f}, {math.degrees(self.args['max_axis_tilt']):.0f} deg)"
            )
        self.follow_slide(from_axis)
        return super().update()

    def follow_slide(self, from_axis: float) -> None:
        """Move the contact point with the tip while the tip slides across the plate, or while
        the peg is still too far off the perceived hole axis for a drop to be into the bore."""
        if self.contact_point is None:
            return
        tcp = self.arm.tcp_pose()
        steep = from_axis > self.args["max_drop_tilt"]
        if steep or sliding(self.arm.tcp_twist()[:3], tcp.z_axis, self.args["slide_speed"]):
            self.contact_point = tcp.position.copy()

    def desired_velocity(self) -> np.ndarray | None:
        """V_d of eq. 9: the lateral velocity of an Archimedean spiral in the tcp x-y plane around
        the perceived hole position, no faster than `search_speed` in all."""
        a = self.args
        if a["search_speed"] <= 0:
            return None
        t, dt = self.now - self.started + self.spiral_t0, self.arm.control_period
        if self.spiral.exhausted(t + dt):
            return None
        velocity = np.zeros(6)
        velocity[:2] = self.spiral.velocity(t, dt)
        if a["centring_gain"] > 0:
            tcp = self.arm.tcp_pose()
            centre = tcp.rotation.T @ (self.perception.perceived_hole_pose().position - tcp.position)
            velocity[:2] += a["centring_gain"] * (centre[:2] + self.spiral.offset(t + dt))
            velocity[:2] = clip_norm(velocity[:2], a["search_speed"])
        return velocity

    def done(self, wrench: np.ndarray) -> bool:
        if not self.landed:
            if wrench[2] < self.args["lost_force"]:
                return False
            # C3 counts from where this try first presses on the part: after a back-off the tip
            # comes down elsewhere on the inclined plate, often below the point C2 found
            self.landed = True
            self.contact_point = self.arm.tcp_pose().position.copy()
        if self.drop() < self.args["drop_to_fit"]:
            return False
        self.write("contact_point", self.contact_point)
        return True


@register
class Fit(ClassifiedState):
    """S4: slower turning (more torque damping), 12 N down, until the tip is in deeper (C4)."""

    params = {
        **_gains("S4"),
        **CLASSIFIED,
        **LOST,
        **KEY_YAW,
        "drop_to_insert": Field(float, "length", default=0.007, range=(0.0, 0.1), doc="C4: dh that starts Insertion"),
    }
    needs = frozenset({"arm", "wrist", "perception"})
    paper = "004 Fig. 4, S4"

    def done(self, wrench: np.ndarray) -> bool:
        return self.drop() >= self.args["drop_to_insert"]


@register
class Insertion(ClassifiedState):
    """S5: stiff turning, 20 N down, until the insertion depth is reached (C5)."""

    params = {
        **_gains("S5"),
        **CLASSIFIED,
        **LOST,
        **KEY_YAW,
        "depth": Field(
            float, "length", default=0.022, range=(0.0, 0.5), doc="C5: tip depth below the perceived hole entry"
        ),
    }
    needs = frozenset({"arm", "wrist", "perception"})
    paper = "004 Fig. 4, S5"

    def done(self, wrench: np.ndarray) -> bool:
        return insertion_depth(self.arm.tcp_pose(), self.perception.perceived_hole_pose()) >= self.args["depth"]


@register
class Complete(AdmittanceState):
    """S6: F_d = 0, the peg comes to rest in the bore; SUCCESS after `hold`."""

    params = {**_gains("S6"), "hold": Field(float, "time", default=0.2, range=(0.0, 10.0), doc="rest this long")}
    # S6 may follow a state stood in: it then rests from where it starts, with a window of its own
    defaults = {"contact_point": None, "ft_window": None}
    paper = "004 Fig. 4, S6"

    def done(self, wrench: np.ndarray) -> bool:
        return self.now - self.started >= self.args["hold"]


@register
class BackOff(AdmittanceState):
    """Retreat along the peg axis (V_d of eq. 9, F_d = 0) by `distance`: Align's recovery. After
    Align failed on a runaway tilt it can also turn the peg back to vertical, S1's orientation, so
    that the retry does not start where Align ran away and fail again at once."""

    params = {
        **_gains("S6"),
        "distance": Field(float, "length", default=0.003, range=(0.0, 0.1), doc="how far to retreat"),
        "speed": Field(float, "velocity", default=0.01, range=(1e-4, 0.1), doc="retreat speed"),
        "upright_after_runaway": Field(
            bool,
            default=False,
            doc="after Align failed on a runaway tilt (its `runaway` key), also turn the peg back to "
            "vertical; only then: turning upright with the key already in an inclined bore wedges it",
        ),
        "upright_gain": Field(
            float, "frequency", default=5.0, range=(0.0, 50.0), doc="angular V_d: this rate times the tilt"
        ),
        "upright_within": Field(
            float, "angle", default=math.radians(1.0), range=(0.0, 0.5), doc="done turning within this"
        ),
    }
    # optional keys: with Align stood in, or before any Align, there was no runaway
    reads = (*AdmittanceState.reads, RUNAWAY)
    defaults = {"contact_point": None, "ft_window": None, "runaway": False}
    paper = "004 (recovery from S3)"

    def initialise(self) -> None:
        super().initialise()
        tcp = self.arm.tcp_pose()
        self.origin = tcp.position.copy()
        self.upright = self.args["upright_after_runaway"] and bool(self.read("runaway"))

    def desired_velocity(self) -> np.ndarray | None:
        velocity = np.array([0.0, 0.0, self.args["speed"], 0.0, 0.0, 0.0])
        if self.upright:
            tcp = self.arm.tcp_pose()
            axis = np.cross(tcp.z_axis, [0.0, 0.0, 1.0])  # turning about it takes the peg axis to vertical
            if norm(axis) > 1e-9:
                turn = tilt_from_vertical(tcp) * axis / norm(axis)
                velocity[3:] = self.args["upright_gain"] * (tcp.rotation.T @ turn)
        return velocity

    def done(self, wrench: np.ndarray) -> bool:
        tcp = self.arm.tcp_pose()
        if self.upright and tilt_from_vertical(tcp) > self.args["upright_within"]:
            return False
        return float((tcp.position - self.origin) @ tcp.z_axis) >= self.args["distance"]
