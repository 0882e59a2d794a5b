"""Paper 001's Table I on its dual-arm cell (Fig. 1): `benchmarks.keyhole_hand`'s procedure and
measures, with the hand on a UR5e's flange under Cartesian impedance and the keyhole part in a
second UR5e's hand, which grasps it on its stand and lifts it, then holds it under 001 eq. 15's
medium-gain position control, which the perturbation wrenches push
(`trees/dual_arm_keyhole.yaml` on `sim/cells/keyhole_dual_arm.yaml`); the grasp slip of both
hands.

    python -m benchmarks.dual_arm_keyhole [--episodes 100] [--workers 2] [--seed 0]

Writes benchmarks/results/dual_arm_keyhole.json and benchmarks/results/history/dual_arm_keyhole_results.md.
"""

from __future__ import annotations

from benchmarks._common import HISTORY
from benchmarks.keyhole_hand import ROOT, TableI, main

DUAL_ARM_KEYHOLE = TableI(
    "dual_arm_keyhole",
    ROOT / "trees" / "dual_arm_keyhole.yaml",
    "keyhole_dual_arm",
    HISTORY / "dual_arm_keyhole_results.md",
    "the right hand on a UR5e, the keyhole part in a second UR5e's left hand, which grasps it on its stand "
    "and lifts it 60 mm, then holds it under 001 eq. 15 (k_p 1000 N/m)",
)

if __name__ == "__main__":
    raise SystemExit(main(bench=DUAL_ARM_KEYHOLE, doc=__doc__))
