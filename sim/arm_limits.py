"""What a jointed arm cannot do, checked once per control period: a joint at the end of its
range, a configuration near a singularity (the manipulability measure of Yoshikawa 1985,
w = sqrt(det(J J^T)), which for a square Jacobian is |det J|, below the cell's bound), or a
commanded target beyond the arm's reach. Each ends the episode with a reason that names the
joint or the limit (`sim.physics` turns it into the episode's fault)."""

from __future__ import annotations

import math

import numpy as np

from pegbt.sim import ur5e

LIMIT_MARGIN = math.radians(0.5)  # a joint this close to an end of its range is at its limit
# The wrist-2 centre lies at most this far from the shoulder (triangle inequality on the links
# in between): a target whose wrist-2 centre is farther is out of reach whatever the joints.
REACH = abs(ur5e.A[1]) + abs(ur5e.A[2]) + ur5e.D[3] + ur5e.D[4]


def joint_limit(
    q: np.ndarray, low: np.ndarray, high: np.ndarray, names: tuple[str, ...], arm: str = "arm"
) -> str | None:
    for name, angle, lo, hi in zip(names, q.tolist(), low.tolist(), high.tolist(), strict=True):
        if angle <= lo + LIMIT_MARGIN or angle >= hi - LIMIT_MARGIN:
            end = "lower" if angle <= lo + LIMIT_MARGIN else "upper"
            return (
                f"{arm}: joint {name} at its {end} limit ({math.degrees(angle):.1f} deg, "
                f"range {math.degrees(lo):.0f} to {math.degrees(hi):.0f} deg)"
            )
    return None


def singular_configuration(q: np.ndarray) -> str:
    """Which of the UR's three singularities the arm is nearest: the wrist (wrist_2 at 0 or
    180 deg: wrist_1 and wrist_3 aligned), the elbow (stretched or folded), else the shoulder
    (the wrist centre over the base axis)."""
    wrist, elbow = abs(math.sin(q[4])), abs(math.sin(q[2]))
    if wrist <= elbow and wrist < 0.2:
        return "wrist singularity (joint wrist_2 near 0 or 180 deg)"
    if elbow < 0.2:
        return "elbow singularity (joint elbow near 0 deg: arm stretched)"
    return "shoulder singularity (wrist centre over the base axis)"


def singularity(jac: np.ndarray, q: np.ndarray, bound: float, arm: str = "arm") -> str | None:
    w = abs(float(np.linalg.det(jac)))
    if w >= bound:
        return None
    return f"{arm}: {singular_configuration(q)}: manipulability {w:.2e} below {bound:.2e}"


def reach(wrist: np.ndarray, shoulder: np.ndarray, arm: str = "arm") -> str | None:
    """`wrist`: where the target puts the wrist-2 centre."""
    distance = float(np.linalg.norm(wrist - shoulder))
    if distance <= REACH:
        return None
    return (
        f"{arm}: reach limit: target's wrist centre {distance:.3f} m from the shoulder, beyond the {REACH:.3f} m reach"
    )
