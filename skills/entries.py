"""The blackboard entries the shipped leaves share, each declared once: what it holds, in which
unit and frame (core.entries.Entry). Leaves name these in `reads`/`writes`; an entry only one
leaf family uses is declared beside the type it holds (`INTERRUPTED_REPLAY` in
skills/leaves/demonstration.py). A leaf of another package that writes an entry of one of these
names with another meaning (the world z where `contact_height` is the perceived hole's) is
refused by `pegbt validate` at the leaf that reads it."""

from __future__ import annotations

import numpy as np

from pegbt.core.entries import Entry
from pegbt.core.fields import WRENCH
from pegbt.core.pose import Pose
from pegbt.skills.contact_state.window import WrenchWindow
from pegbt.skills.dmp.demonstration import Demonstration

HOLE = "perceived hole"  # the frame of the hole pose perception reports: +z out of the plate

CONTACT_HEIGHT = Entry("contact_height", float, "length", HOLE, "the tip's height at first contact with the surface")
LOWEST_HEIGHT = Entry("lowest_height", float, "length", HOLE, "the lowest the tip went in a sweep")
SLOT_OFFSET = Entry("slot_offset", float, "angle", HOLE, "the key slot's turn about z from the hole's +x")
CONTACT_WRENCH = Entry("contact_wrench", np.ndarray, WRENCH, HOLE, "the wrench averaged at the last first contact")
CONTACT_POINT = Entry(
    "contact_point", np.ndarray, "length", "world", "the tcp's position where the state's contact began"
)
EXCEPTION_OFFSET = Entry(
    "exception_offset", np.ndarray, "length", "world", "the sum of the offsets the exception strategies found"
)
CONTACT_TILT = Entry("contact_tilt", float, "angle", HOLE, "the peg's tilt from the hole axis at contact")
HOLE_ESTIMATE = Entry("hole_estimate", Pose, None, "world", "the located hole frame")
HOLE_CONFIDENCE = Entry("hole_confidence", float, "dimensionless", doc="the location's confidence in [0, 1]")
HOLE_DIAMETER = Entry("hole_diameter", float, "length", doc="the located hole's measured diameter")
FT_WINDOW = Entry("ft_window", WrenchWindow, doc="the F/T readings the contact-state classifier sees")
ALIGN_TRIES = Entry("align_tries", int, "dimensionless", doc="Align's tries since the last contact")
RUNAWAY = Entry("runaway", bool, doc="whether the last alignment ran away (the back-off turns upright)")
ADJUSTMENTS = Entry("adjustments", int, "dimensionless", doc="the adjustments made in the episode")
PHASE = Entry("phase", float, "dimensionless", doc="the replayed primitive's phase x")
WRENCH_ERROR = Entry("wrench_error", float, "force", doc="the RMS combined F/T error over a replay (003 eq. 16)")
DEMONSTRATION_USED = Entry("demonstration_used", int, "dimensionless", doc="the index of the demonstration learnt")
ADAPTED_DEMONSTRATION = Entry("adapted_demonstration", Demonstration, doc="the replay as ILC's next demonstration")
