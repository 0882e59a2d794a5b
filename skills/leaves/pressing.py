"""The pressing family: leaves that press the peg onto a surface under the hybrid
velocity/force law of 003 (eq. 19-23, pegbt.skills.controllers.force_velocity) while moving over
it, in the perceived hole frame (its x-y plane is the plate's surface, +z out of the plate).
They are 003's exception strategies (section 4, Fig. 4-5) and the blind spiral search:

- ForceApproach: z under force control until the plate pushes back with F_d (003 "Approaching");
- SweepForLowest: a line +-d along x or y under a constant contact force, then back to where the
  tip was lowest (003 "Verification", Fig. 4);
- PenetrationFound: the verification verdict, the lowest point is below the surface;
- StochasticSearch: straight moves by random increments drawn within a circle (003 eq. 18, Fig. 5),
  or (pegbt's variant) to random points within that circle around the perceived hole;
- SpiralSearch: an Archimedean spiral in the surface plane until the peg drops into the hole.
"""

from __future__ import annotations

import math

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import DAMPING, STIFFNESS, Field
from pegbt.core.pose import Pose
from pegbt.core.vectors import clip_norm, norm, rotate6
from pegbt.skills.base import Condition, Skill
from pegbt.skills.capabilities import CartesianArm, WristSensor
from pegbt.skills.controllers.force_velocity import HybridForceVelocity
from pegbt.skills.controllers.spiral import ArchimedeanSpiral
from pegbt.skills.entries import CONTACT_HEIGHT, LOWEST_HEIGHT
from pegbt.skills.registry import register
from pegbt.skills.timing import HeldFor

WALKS = ("increments", "points")  # StochasticSearch: 003 eq. 18's random walk, or pegbt's points in the circle


class SurfaceContact:
    """The hybrid law bound to an arm, a wrist sensor and a task frame. Each tick it reads F_m and
    the tip in that frame, computes v_r (003 eq. 19), integrates it into the reference pose y
    (eq. 20) and has the arm track y with a Cartesian impedance, as the paper's compliant arm does
    (the lead of y over the tip presses with F_d in z; a bounded lead keeps a blocked move from
    building up force). Shared by every leaf of this family."""

    def __init__(
        self,
        arm: CartesianArm,
        wrist: WristSensor,
        frame: Pose,
        law: HybridForceVelocity,
        stiffness: np.ndarray,
        damping: np.ndarray,
        max_lead: float,
    ) -> None:
        self.arm, self.wrist, self.frame, self.law = arm, wrist, frame, law
        self.stiffness, self.damping, self.max_lead = stiffness, damping, max_lead
        tcp = arm.tcp_pose()
        self.reference = tcp.relative_to(frame).position  # y of eq. 20, in the task frame
        self.orientation = tcp.quaternion

    def wrench(self) -> np.ndarray:
        """F_m in the task frame (the sensor gives it in tcp, about the tip)."""
        return rotate6(self.frame.rotation.T @ self.arm.tcp_pose().rotation, self.wrist.wrench())

    def tip(self) -> np.ndarray:
        """The peg tip in the task frame: [x, y] on the surface plane and z the height."""
        return self.arm.tcp_pose().relative_to(self.frame).position

    def command(self, lateral_velocity: np.ndarray, law: HybridForceVelocity | None = None) -> None:
        v_v = np.zeros(6)
        v_v[:2] = lateral_velocity
        v_r = (law or self.law).velocity(v_v, self.wrench())
        reference = HybridForceVelocity.integrate(self.reference, v_r[:3], self.arm.control_period)
        tip = self.tip()
        self.reference = tip + clip_norm(reference - tip, self.max_lead)
        target = Pose(self.frame.transform_point(self.reference), self.orientation)
        self.arm.command_wrench(np.zeros(6), target, self.stiffness, self.damping, self.frame)


def _towards(current: np.ndarray, goal: np.ndarray, speed: float, gain: float = 10.0) -> np.ndarray:
    """Lateral v_v of a straight move to `goal`: proportional near it, `speed` further away."""
    return clip_norm(gain * (goal - current), speed)


class PressingSkill(Skill):
    """Base of the leaves that press onto the plate with the hybrid law (003 eq. 19-22) while
    moving over it. When the tip starts to sink (`dip` below the surface) the lateral motion
    stops while it keeps sinking (by `dip` per `dwell`): x and y switch from velocity to force
    control towards zero force (the selection matrix of eq. 21 changes), so that the hole walls,
    not the path, place the peg while it drops in instead of it being dragged over the rim."""

    params = {
        "push_force": Field(
            float, "force", default=10.0, range=(0.1, 100.0), doc="F_d: contact force along -z of the hole"
        ),
        "force_damping": Field(
            float, "damping", default=200.0, range=(10.0, 1e6), doc="1/k_F (003 eq. 22): force error per z speed"
        ),
        "lateral_damping": Field(
            float, "damping", default=200.0, range=(10.0, 1e6), doc="force error per lateral speed while centring"
        ),
        "max_speed": Field(float, "velocity", default=0.02, range=(1e-4, 0.2), doc="cap of the force-controlled speed"),
        "stiffness": Field(
            list,
            STIFFNESS,
            default=[2000.0, 2000.0, 2000.0, 20.0, 20.0, 20.0],
            length=6,
            doc="impedance tracking y, in the hole frame (the rotational part holds the tilt)",
        ),
        "damping": Field(
            list,
            DAMPING,
            default=[100.0, 100.0, 400.0, 1.0, 1.0, 1.0],
            length=6,
            doc="impedance damping in the hole frame (along z it slows the drop)",
        ),
        "max_lead": Field(float, "length", default=0.006, range=(1e-4, 0.05), doc="largest lead of y over the tip"),
        "dip": Field(float, "length", default=0.0002, range=(1e-6, 0.05), doc="sinking that stops the lateral motion"),
        "dwell": Field(float, "time", default=0.2, range=(0.0, 5.0), doc="how long to let the peg drop in"),
    }
    needs = frozenset({"arm", "wrist", "perception"})
    paper = "003 sec. 4, eq. 18-23"

    def initialise(self) -> None:
        a = self.args
        # the rotations stay velocity-controlled at zero: the impedance's rotational stiffness lets the peg tilt
        law = HybridForceVelocity.pressing(a["push_force"], 1.0 / a["force_damping"], max_force_speed=a["max_speed"])
        self.centring = HybridForceVelocity(
            selection=np.array([0.0, 0.0, 0.0, *law.selection[3:]]),
            force_gain=np.array([1.0 / a["lateral_damping"]] * 2 + list(law.force_gain[2:])),
            desired_wrench=law.desired_wrench,
            max_force_speed=a["max_speed"],
        )
        self.contact = SurfaceContact(
            self.arm,
            self.wrist,
            self.perception.perceived_hole_pose(),
            law,
            stiffness=np.array(a["stiffness"]),
            damping=np.array(a["damping"]),
            max_lead=a["max_lead"],
        )
        self.started = self.now
        self.sinking: tuple[float, float] | None = None  # since when, from what depth

    def move(self, lateral_velocity: np.ndarray, sunk: float) -> None:
        """One command: `lateral_velocity` on the surface, or centring while the tip sinks
        (each further sinking of `dip` restarts the `dwell`)."""
        if sunk < self.args["dip"]:
            self.sinking = None
        elif self.sinking is None or sunk >= self.sinking[1] + self.args["dip"]:
            if self.sinking is None:  # let go of the path: no lead pulling the peg over the rim
                self.contact.reference[:2] = self.contact.tip()[:2]
            self.sinking = (self.now, sunk)
        if self.sinking is not None and self.now - self.sinking[0] < self.args["dwell"]:
            self.contact.command(np.zeros(2), self.centring)
        else:
            self.contact.command(lateral_velocity)


@register
class ForceApproach(PressingSkill):
    """Move down z of the perceived hole under force control until the contact force settles
    at F_d (003 section 4, "Approaching"); records the surface height as `contact_height`."""

    params = {
        **PressingSkill.params,
        "force_tolerance": Field(
            float, "force", default=1.0, range=(0.01, 50.0), doc="|F_z - F_d| that counts as settled"
        ),
        "settle": Field(float, "time", default=0.1, range=(0.0, 5.0), doc="how long the force must stay settled"),
        "max_travel": Field(float, "length", default=0.03, range=(1e-4, 1.0), doc="fail without a surface after this"),
    }
    writes = (CONTACT_HEIGHT,)

    def initialise(self) -> None:
        super().initialise()
        self.start_height = self.contact.tip()[2]
        self.settled = HeldFor()

    def update(self) -> Status:
        a = self.args
        height = self.contact.tip()[2]
        if self.start_height - height > a["max_travel"]:
            return self.fail(f"no surface within {a['max_travel'] * 1e3:g} mm")
        settled = abs(self.contact.wrench()[2] - a["push_force"]) <= a["force_tolerance"]
        if self.settled.update(settled, self.now) >= a["settle"] and settled:
            self.write("contact_height", float(height))
            return Status.SUCCESS
        self.contact.command(np.zeros(2))
        return Status.RUNNING


@register
class SweepForLowest(PressingSkill):
    """Under a constant contact force, move `distance` one way along `axis` of the perceived
    hole, then `distance` the other way from the start, then back to where the tip was lowest
    (003 Fig. 4, one of its two sweeps). Stops early once the tip is `drop` below
    `contact_height`: that is the penetration the sweep looks for. Writes `lowest_height`."""

    params = {
        **PressingSkill.params,
        "axis": Field(str, default="x", choices=("x", "y"), doc="sweep direction in the hole frame"),
        "distance": Field(float, "length", default=0.004, range=(1e-4, 0.05), doc="d_x or d_y: reach either side"),
        "speed": Field(float, "velocity", default=0.005, range=(1e-4, 0.1), doc="sweep speed"),
        "drop": Field(float, "length", default=0.001, range=(1e-5, 0.05), doc="depth below the surface that ends it"),
        "tolerance": Field(float, "length", default=0.0002, range=(1e-6, 0.01), doc="reach of each waypoint"),
    }
    reads = (CONTACT_HEIGHT,)
    writes = (LOWEST_HEIGHT,)

    def initialise(self) -> None:
        super().initialise()
        a = self.args
        self.surface = float(self.read("contact_height"))
        start = self.contact.tip()[:2]
        step = np.zeros(2)
        step["xy".index(a["axis"])] = a["distance"]
        self.waypoints = [start + step, start - step]
        self.lowest = (self.contact.tip()[2], start)

    def update(self) -> Status:
        a = self.args
        tip = self.contact.tip()
        if tip[2] < self.lowest[0]:
            self.lowest = (float(tip[2]), tip[:2].copy())
        if self.surface - tip[2] >= a["drop"]:
            return self._done()
        if self.waypoints and norm(self.waypoints[0] - tip[:2]) <= a["tolerance"]:
            self.waypoints.pop(0)
        if self.waypoints:
            goal = self.waypoints[0]
        else:  # both sides swept: back to the lowest point
            goal = self.lowest[1]
            if norm(goal - tip[:2]) <= a["tolerance"]:
                return self._done()
        self.move(_towards(tip[:2], goal, a["speed"]), self.surface - tip[2])
        return Status.RUNNING

    def _done(self) -> Status:
        self.write("lowest_height", float(self.lowest[0]))
        return Status.SUCCESS


@register
class PenetrationFound(Condition):
    """The verification verdict (003 section 4): the tip rests at least `drop` below the
    surface found by ForceApproach, i.e. the sweeps found a penetration into the hole."""

    params = {
        "drop": Field(float, "length", default=0.001, range=(1e-5, 0.05), doc="below the surface that means a hole")
    }
    reads = (CONTACT_HEIGHT,)
    needs = frozenset({"arm", "perception"})
    paper = "003 sec. 4 (verification)"

    def check(self) -> bool | str:
        hole = self.perception.perceived_hole_pose()
        below = float(self.read("contact_height") - self.arm.tcp_pose().relative_to(hole).position[2])
        drop = self.args["drop"]
        return below >= drop or (
            f"no penetration: the lowest point is {below * 1e3:.2f} mm below the surface (needs {drop * 1e3:g} mm)"
        )


@register
class StochasticSearch(PressingSkill):
    """Straight moves under a constant contact force until the tip drops `drop` below
    `contact_height`, or `max_time` has passed. `walk`:

    - "increments" (003 eq. 18, Fig. 5, the default): each move adds a random increment epsilon,
      drawn uniformly in a circle of `diameter`, to where the tip is: a random walk from the
      verification's end, with no bound of its own;
    - "points" (pegbt's variant): each move goes to a random point drawn uniformly in the circle
      of `diameter` around the perceived hole, so the search never leaves it.

    003 reports 25 s as the *mean* extra time its exception strategies took; `max_time` is a bound
    pegbt adds (003 gives none): past it the search fails and the tree's next fallback decides."""

    params = {
        **PressingSkill.params,
        "diameter": Field(float, "length", default=0.015, range=(1e-4, 0.2), doc="search circle (003: 1.5 cm)"),
        "speed": Field(float, "velocity", default=0.02, range=(1e-4, 0.2), doc="speed of the moves"),
        "drop": Field(float, "length", default=0.001, range=(1e-5, 0.05), doc="fall below the surface that ends it"),
        "walk": Field(str, default="increments", choices=WALKS, doc="003's increments, or points in the circle"),
        "max_time": Field(float, "time", default=20.0, range=(0.1, 600.0), doc="give up after this (pegbt's)"),
        "seed": Field(int, default=0, range=(0, 2**31), doc="of the increments, mixed with the episode seed"),
    }
    reads = (CONTACT_HEIGHT,)

    def initialise(self) -> None:
        super().initialise()
        self.surface = float(self.read("contact_height"))
        # each episode draws its own points, and the same episode the same points again
        self.rng = np.random.default_rng([self.ctx.seed, self.args["seed"]])
        self.goal = self.contact.tip()[:2]
        self.deadline = self.now

    def increment(self) -> np.ndarray:
        """epsilon (003 eq. 18): uniform over the circle of the search diameter (the "points"
        variant draws its points from the same circle, centred on the perceived hole)."""
        radius = 0.5 * self.args["diameter"] * math.sqrt(self.rng.uniform())
        angle = self.rng.uniform(0.0, 2.0 * math.pi)
        return np.array([radius * math.cos(angle), radius * math.sin(angle)])

    def update(self) -> Status:
        a = self.args
        tip = self.contact.tip()
        sunk = self.surface - tip[2]
        if sunk >= a["drop"]:
            return Status.SUCCESS
        if self.now - self.started >= a["max_time"]:
            where = "by increments within" if a["walk"] == "increments" else "within"
            return self.fail(f"no hole {where} the {a['diameter'] * 1e3:g} mm search circle after {a['max_time']:g} s")
        if norm(self.goal - tip[:2]) <= 2e-4 or self.now > self.deadline:  # reached, or held up
            self.goal = self.increment() + (tip[:2] if a["walk"] == "increments" else 0.0)
            self.deadline = self.now + 1.5 * norm(self.goal - tip[:2]) / a["speed"] + 0.5
        self.move(_towards(tip[:2], self.goal, a["speed"]), sunk)
        return Status.RUNNING


@register
class SpiralSearch(PressingSkill):
    """Spiral on the surface under a constant push until the tip drops `drop` below the contact
    (the conventional blind search 000 sec. 1 and 004's references name)."""

    paper = "003 eq. 19-22 (law); 000 sec. 1 (search)"
    params = {
        **PressingSkill.params,
        "search_pitch": Field(float, "length", default=0.0008, range=(1e-5, 0.05), doc="distance between turns"),
        "search_speed": Field(float, "velocity", default=0.01, range=(1e-4, 0.2), doc="speed along the spiral"),
        "search_radius": Field(float, "length", default=0.006, range=(1e-4, 0.1), doc="give up beyond this radius"),
        "drop": Field(float, "length", default=0.001, range=(1e-5, 0.05), doc="fall below the contact height"),
        "tracking_gain": Field(float, "frequency", default=10.0, range=(0.0, 1e3), doc="pull back onto the path"),
    }
    reads = (CONTACT_HEIGHT,)

    def initialise(self) -> None:
        super().initialise()
        a = self.args
        self.spiral = ArchimedeanSpiral(a["search_pitch"], a["search_speed"], a["search_radius"])
        self.surface = float(self.read("contact_height"))
        self.centre = self.contact.tip()[:2]

    def update(self) -> Status:
        tip = self.contact.tip()
        if self.surface - tip[2] >= self.args["drop"]:
            return Status.SUCCESS
        t = self.now - self.started
        if self.spiral.exhausted(t):
            return self.fail(f"no hole within {self.args['search_radius'] * 1e3:g} mm of the perceived one")
        # v_v of 003 eq. 19 in x, y: the path's own velocity plus a pull back onto it
        dt = self.arm.control_period
        ahead = self.centre + self.spiral.offset(t + dt)
        self.move(self.spiral.velocity(t, dt) + self.args["tracking_gain"] * (ahead - tip[:2]), self.surface - tip[2])
        return Status.RUNNING
