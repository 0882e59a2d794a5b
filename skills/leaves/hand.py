"""The hand family: paper 001 section III's four hand tasks as leaves over the `hand`
capability, each one of the control laws of `pegbt.skills.controllers.hand`:

- `PreShape`, `Release`: shaping, Jacobian-transpose position control (eq. 12);
- `BlindGrasp`: the feed-forward grasping force of advanced blind grasping (eq. 1-6, 13);
- `InHandRotate`, `InHandReorient`: in-hand rotation, the tangential term added (eq. 7-11, 14);
- `SecureGrasp`: the grasping force with position regulation (eq. 15), held while the arm works.

A hand is torque controlled: its last command stays in force when a leaf finishes, so a grasp
outlasts the leaf that closed it (the arm's last command does not: docs/design.md, "Decisions").
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.skills.base import Skill
from pegbt.skills.capabilities import Hand
from pegbt.skills.controllers.hand import (
    FingerGains,
    blind_grasp_forces,
    joint_torques,
    lever_arms,
    object_turn,
    rotation_angle,
    rotation_forces,
    shaping_forces,
    within_friction,
)
from pegbt.skills.entries import SLOT_OFFSET
from pegbt.skills.geometry import estimated_axial_error
from pegbt.skills.registry import register

PALM_AXIS = np.array([0.0, 0.0, 1.0])  # z_c: the palm's z, the held peg's axis
FINGER_STIFFNESS = Field(
    float, "stiffness", default=300.0, range=(1.0, 1e5), doc="001 eq. 12 and 15 k_p at each fingertip"
)
HAND_SIDE = Field(
    str,
    default="right",
    choices=("right", "left"),
    doc="which hand: right holds the peg (capability hand), left the holding arm's (left_hand)",
)
HAND_CAPABILITY = {"right": "hand", "left": "left_hand"}
CARRIER_CAPABILITY = {"right": "arm", "left": "holding_arm"}  # the arm each hand is on: its tool frame is the grasp
GRASP_FORCE = Field(
    float, "force", default=20.0, range=(0.0, 200.0), doc="001 eq. 6 f_grasp: the fingertip forces' magnitudes summed"
)


class HandSkill(Skill):
    """A leaf commanding the hand's joint torques through one of 001's control laws. Every hand
    leaf takes `hand`: `right`, the hand that holds the peg (capability `hand`), or `left`, the
    holding arm's (capability `left_hand`, 001 Fig. 1)."""

    needs = frozenset({"hand"})
    paper = "001 sec. III.C, eq. 12-15"

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls.params = {**cls.params, "hand": HAND_SIDE}

    @classmethod
    def needed(cls, params: Mapping[str, Any]) -> frozenset[str]:
        if params.get("hand", HAND_SIDE.default) == "left":
            return cls.needs - {"hand"} | {"left_hand"}
        return cls.needs

    @property
    def hand(self) -> Hand:
        return self.capability(HAND_CAPABILITY[self.args.get("hand", HAND_SIDE.default)])

    def gains(self) -> FingerGains:
        return FingerGains(self.args.get("finger_stiffness", FINGER_STIFFNESS.default))

    def command(self, forces: np.ndarray) -> None:
        """tau = J^T f + tau_g + tau_f with these fingertip forces (palm frame)."""
        self.hand.command_joint_torques(joint_torques(self.hand, forces, self.gains()))

    def tip_speed(self) -> float:
        """The fastest fingertip's speed (m/s), from the joints through the Jacobians."""
        hand = self.hand
        per_finger = hand.joint_velocities().reshape(len(hand.fingertip_positions()), -1)
        return float(np.linalg.norm(np.einsum("fij,fj->fi", hand.fingertip_jacobians(), per_finger), axis=1).max())


@register
class PreShape(HandSkill):
    """Shape the open hand for a grasp: every fingertip to `opening` from the palm's axis,
    `reach` below the palm, by Jacobian-transpose position control (001 eq. 12)."""

    paper = "001 sec. III.C, eq. 12"
    params = {
        "opening": Field(float, "length", default=0.026, range=(0.0, 0.2), doc="fingertips' distance from the axis"),
        "reach": Field(float, "length", default=0.034, range=(0.0, 0.2), doc="fingertips' depth below the palm"),
        "finger_azimuths": Field(
            list,
            "angle",
            default=[math.pi / 4, 3 * math.pi / 4, -3 * math.pi / 4, -math.pi / 4],
            length=4,
            doc="each fingertip's direction round the palm's axis, from the palm's +x",
        ),
        "finger_stiffness": FINGER_STIFFNESS,
        "tolerance": Field(float, "length", default=0.002, range=(1e-5, 0.05), doc="fingertip position error to reach"),
    }

    def initialise(self) -> None:
        a = self.args
        self.targets = np.array(
            [[a["opening"] * math.cos(az), a["opening"] * math.sin(az), -a["reach"]] for az in a["finger_azimuths"]]
        )

    def update(self) -> Status:
        tips = self.hand.fingertip_positions()
        if float(np.linalg.norm(tips - self.targets, axis=1).max()) <= self.args["tolerance"]:
            return Status.SUCCESS
        self.command(shaping_forces(tips, self.targets, self.gains()))
        return Status.RUNNING


@register
class Release(PreShape):
    """Open the fingers off the held object by the shaping law (001 eq. 12): each fingertip
    straight out from the palm's axis to `opening`, at its present direction and height, so it
    leaves the object where it was put down (a `PreShape` after it takes the fingers home)."""

    params = {
        "opening": Field(float, "length", default=0.028, range=(0.0, 0.2), doc=PreShape.params["opening"].doc),
        "finger_stiffness": FINGER_STIFFNESS,
        "tolerance": PreShape.params["tolerance"],
    }

    def initialise(self) -> None:
        tips = self.hand.fingertip_positions()
        levers = lever_arms(tips, PALM_AXIS)
        outwards = levers / np.linalg.norm(levers, axis=1, keepdims=True)
        self.targets = tips - levers + self.args["opening"] * outwards


@register
class BlindGrasp(HandSkill):
    """Close the fingers on whatever lies between them by advanced blind grasping (001 eq. 1-6,
    feed-forward force control eq. 13) and succeed once the fingertips have come to rest on it;
    fail when they close on nothing."""

    paper = "001 sec. III.A, eq. 1-6, 13"
    params = {
        "grasp_force": GRASP_FORCE,
        "rest_speed": Field(
            float, "velocity", default=0.002, range=(1e-5, 1.0), doc="fingertip speed that means stopped"
        ),
        "settle": Field(float, "time", default=0.1, range=(0.0, 10.0), doc="at rest for this long"),
        "min_opening": Field(
            float, "length", default=0.01, range=(0.0, 0.2), doc="fingertips nearer the axis than this hold nothing"
        ),
    }

    def initialise(self) -> None:
        self.resting_since: float | None = None

    def update(self) -> Status:
        a = self.args
        tips = self.hand.fingertip_positions()
        self.command(blind_grasp_forces(tips, a["grasp_force"]))
        spread = float(np.linalg.norm(lever_arms(tips, PALM_AXIS), axis=1).mean())
        if spread < a["min_opening"]:
            return self.fail(f"the fingers closed on nothing ({spread * 1e3:.1f} mm from the axis)")
        if self.tip_speed() > a["rest_speed"]:
            self.resting_since = None
            return Status.RUNNING
        if self.resting_since is None:
            self.resting_since = self.now
        return Status.SUCCESS if self.now - self.resting_since >= a["settle"] else Status.RUNNING


@register
class InHandRotate(HandSkill):
    """Turn the grasped object about the palm's axis by `angle` with the fingers (001 eq. 7-11,
    control law eq. 14): the blind grasp's forces plus tangential ones that break the moment
    equilibrium and keep the force equilibrium. The angle is measured from the first fingertip's
    lever h_1 (eq. 11), scaled for the fingertips rolling on the object
    (`controllers.hand.object_turn`); the turn measured turns the tool frame of the arm the hand
    is on (`turn_tool`), so the grasp frame follows the object."""

    paper = "001 sec. III.B, eq. 7-11, 14"
    params = {
        "angle": Field(float, "angle", default=0.5236, range=(-math.pi, math.pi), doc="001 eq. 9 theta_d: the turn"),
        "grasp_force": GRASP_FORCE,
        "rotation_gain": Field(
            float, "stiffness", default=1500.0, range=(0.0, 1e5), doc="001 eq. 9 k_r: N per m of lever per rad"
        ),
        "max_tangential": Field(
            float,
            "dimensionless",
            default=0.7,
            range=(0.0, 5.0),
            doc="the tangential force's largest share of each fingertip's grasp force (inside the friction cone)",
        ),
        "angle_tolerance": Field(float, "angle", default=0.035, range=(1e-4, 0.5), doc="turn error to reach"),
        "min_opening": BlindGrasp.params["min_opening"],
    }

    def reset(self) -> None:
        self.reported = True  # nothing turned yet

    def desired_turn(self) -> float:
        return self.args["angle"]

    def initialise(self) -> None:
        self.start_lever = lever_arms(self.hand.fingertip_positions(), PALM_AXIS)[0]
        self.turned = 0.0
        self.goal = self.desired_turn()
        self.reported = False

    def update(self) -> Status:
        a = self.args
        tips = self.hand.fingertip_positions()
        levers = lever_arms(tips, PALM_AXIS)
        if float(np.linalg.norm(levers, axis=1).mean()) < a["min_opening"]:
            return self.fail("the object slipped out of the fingers")
        fingertips = rotation_angle(self.start_lever, levers[0], PALM_AXIS)
        self.turned = object_turn(fingertips, levers[0], self.hand.fingertip_radius)
        error = self.goal - self.turned
        if abs(error) <= a["angle_tolerance"]:
            return Status.SUCCESS
        grasp = blind_grasp_forces(tips, a["grasp_force"])
        turn = rotation_forces(tips, PALM_AXIS, error, a["rotation_gain"])
        self.command(grasp + within_friction(turn, grasp, a["max_tangential"]))
        return Status.RUNNING

    @classmethod
    def needed(cls, params: Mapping[str, Any]) -> frozenset[str]:
        """And the arm the hand is on, whose tool frame the turn is."""
        return super().needed(params) | {CARRIER_CAPABILITY[params.get("hand", HAND_SIDE.default)]}

    def terminate(self, new_status: Status) -> None:
        """The turn the fingers made, finished or not, is the tool frame's: the object turned by it."""
        if not self.reported:
            self.reported = True
            self.capability(CARRIER_CAPABILITY[self.args.get("hand", HAND_SIDE.default)]).turn_tool(self.turned)
        super().terminate(new_status)


@register
class InHandReorient(InHandRotate):
    """Turn the grasped peg in the hand towards the key slot: by the estimated axial error,
    at most `max_angle` either way (001 sec. II: one in-hand rotation's range is limited, so
    the reorientation repeats grasp, rotation and release)."""

    params = {
        "max_angle": Field(float, "angle", default=1.22, range=(0.0, math.pi), doc="the largest turn (70 deg)"),
        **{name: field for name, field in InHandRotate.params.items() if name != "angle"},
    }
    reads = (SLOT_OFFSET,)
    defaults = {SLOT_OFFSET.name: 0.0}
    needs = frozenset({"hand", "arm", "perception"})

    def desired_turn(self) -> float:
        error = estimated_axial_error(
            self.arm.tcp_pose(), self.perception.perceived_hole_pose(), self.read(SLOT_OFFSET.name)
        )
        limit = self.args["max_angle"]
        return max(-limit, min(limit, -error))


@register
class SecureGrasp(HandSkill):
    """Hold the grasp tightly against reaction forces while the arm works: the blind grasp's
    forces plus position regulation of every fingertip where it was when the leaf started
    (001 eq. 15). Runs until it is stopped (beside the arm's leaves in a parallel)."""

    paper = "001 sec. III.C, eq. 15"
    params = {
        "grasp_force": Field(float, "force", default=30.0, range=(0.0, 200.0), doc=GRASP_FORCE.doc),
        "finger_stiffness": Field(float, "stiffness", default=800.0, range=(1.0, 1e5), doc=FINGER_STIFFNESS.doc),
    }

    def initialise(self) -> None:
        self.hold = self.hand.fingertip_positions()

    def update(self) -> Status:
        tips = self.hand.fingertip_positions()
        self.command(blind_grasp_forces(tips, self.args["grasp_force"]) + shaping_forces(tips, self.hold, self.gains()))
        return Status.RUNNING
