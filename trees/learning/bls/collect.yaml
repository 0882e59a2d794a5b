pegbt: 1
name: bls_collect
doc: >-
  One of 002's data collection points (sec. 4.2.1, Fig. 9): move to the start pose (OA, OB, alpha)
  above the hole and press once; the first-contact wrench stays on the blackboard.
params:
  oa: "4.5 mm"
  ob: "20 mm"
  alpha: "0 deg"
root:
  sequence:
    - skill: AdjustmentStart
      with: {oa: "${oa}", ob: "${ob}", alpha: "${alpha}", tolerance: "0.2 mm", angle_tolerance: "0.3 deg"}
      timeout: "3 s"
    - skill: AdjustByContact
      with: {max_adjustments: 0}
